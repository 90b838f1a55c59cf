# extreme_bdf_test runs GSL's msbdf on the slow stiff scenes (7, 51 and 44 s in Release):
# labelled "slow", with room for its run time. One ctest test per case, so that `ctest -j2`
# runs the two long ones side by side (as one 102 s test it is the Release stage's last to finish).
if(TARGET extreme_bdf_test)
  foreach(case stiff_vehicle_bdf_1e4_handled stiff_vehicle_bdf_1e5_handled many_modes_bdf_handled)
    add_test(NAME extreme_bdf_test/${case} COMMAND extreme_bdf_test --run_test=${case})
    set_tests_properties(extreme_bdf_test/${case} PROPERTIES LABELS slow TIMEOUT 1800)
  endforeach()
endif()
