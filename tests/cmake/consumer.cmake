# Packaging tests (included by tests/CMakeLists.txt; the -P scripts live in tests/consumer/,
# since every tests/cmake/*.cmake is include()d):
#  - consumer_package: install the built project into a temporary prefix, build
#    tests/consumer (the README example) against it with find_package(flextrack), run it and
#    check its peak deflection against the static value of the same loads.
#  - readme_example_matches_consumer: the README's C++ block is tests/consumer/main.cpp,
#    byte for byte, so the documented program is the tested one.
add_test(NAME consumer_package
  COMMAND ${CMAKE_COMMAND}
    -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/tests/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_package
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DBUILD_TYPE=$<IF:$<BOOL:$<CONFIG>>,$<CONFIG>,Release>
    -P ${PROJECT_SOURCE_DIR}/tests/consumer/run_consumer.cmake)
set_tests_properties(consumer_package PROPERTIES TIMEOUT 600)

add_test(NAME readme_example_matches_consumer
  COMMAND ${CMAKE_COMMAND}
    -DREADME=${PROJECT_SOURCE_DIR}/README.md
    -DPROGRAM=${PROJECT_SOURCE_DIR}/tests/consumer/main.cpp
    -P ${PROJECT_SOURCE_DIR}/tests/consumer/check_readme_example.cmake)
