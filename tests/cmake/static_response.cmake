# static_response_test (tests/static_response_test.cpp) checks the summary of `flextrack run`:
# give it the executable and build it first.
if(TARGET static_response_test AND TARGET flextrack_cli)
  add_dependencies(static_response_test flextrack_cli)
  set_tests_properties(static_response_test PROPERTIES
    ENVIRONMENT "FLEXTRACK_CLI=$<TARGET_FILE:flextrack_cli>" TIMEOUT 300)
endif()
