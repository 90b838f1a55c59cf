# bad_input_test (tests/cli/bad_input_test.cpp) drives every bad input of its table through the
# flextrack CLI too: give it the executable and build it first.
if(TARGET bad_input_test AND TARGET flextrack_cli)
  add_dependencies(bad_input_test flextrack_cli)
  set_tests_properties(bad_input_test PROPERTIES
    ENVIRONMENT "FLEXTRACK_CLI=$<TARGET_FILE:flextrack_cli>" TIMEOUT 300)
endif()
