# extreme_bdf_test runs GSL's msbdf on the slow stiff scenes (7, 51 and 44 s in Release):
# labelled "slow", with room for its run time. One ctest test per case, so that `ctest -j2`
# runs the two long ones side by side (as one 102 s test it is the Release stage's last to finish).
if(TARGET extreme_bdf_test)
  foreach(case stiff_vehicle_bdf_1e4_handled stiff_vehicle_bdf_1e5_handled many_modes_bdf_handled)
    add_test(NAME extreme_bdf_test/${case} COMMAND extreme_bdf_test --run_test=${case})
    set_tests_properties(extreme_bdf_test/${case} PROPERTIES LABELS slow TIMEOUT 1800)
  endforeach()
endif()
# mechanism_check_test's 100,000-element beam (about 20 s in Release; disabled in the default
# run of that program, which --run_test runs explicitly).
if(TARGET mechanism_check_test)
  add_test(NAME mechanism_check_test/a_100000_element_pinned_3d_beam_is_no_mechanism
           COMMAND mechanism_check_test --run_test=a_100000_element_pinned_3d_beam_is_no_mechanism)
  set_tests_properties(mechanism_check_test/a_100000_element_pinned_3d_beam_is_no_mechanism PROPERTIES LABELS slow
                       TIMEOUT 600)
endif()
