# extreme_bdf_test runs GSL's msbdf on the slow stiff scenes (8-60 s each in Release):
# labelled "slow", with room for its run time.
if(TEST extreme_bdf_test)
  set_tests_properties(extreme_bdf_test PROPERTIES LABELS slow TIMEOUT 1800)
endif()
