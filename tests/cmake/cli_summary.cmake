# Tests that check what `flextrack run` / `flextrack modes` print and write
# (tests/common/cli_run.hpp): give them the executable and build it first.
foreach(t static_response_test warning_test input_warning_test docs_examples_test envelope_cli_test run_output_test orbit_reference_test)
  if(TARGET ${t} AND TARGET flextrack_cli)
    add_dependencies(${t} flextrack_cli)
    set_tests_properties(${t} PROPERTIES
      ENVIRONMENT "FLEXTRACK_CLI=$<TARGET_FILE:flextrack_cli>" TIMEOUT 300)
  endif()
endforeach()
