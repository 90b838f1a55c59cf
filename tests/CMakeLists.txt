find_package(Boost REQUIRED COMPONENTS unit_test_framework)

# Shared fixtures (a beam, a truss, a vehicle), like Drake's test_utilities.
file(GLOB FLEXTRACK_TEST_COMMON CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp)
list(REMOVE_ITEM FLEXTRACK_TEST_COMMON ${CMAKE_CURRENT_SOURCE_DIR}/common/test_main.cpp)
if(FLEXTRACK_TEST_COMMON)
  add_library(flextrack_test_common STATIC ${FLEXTRACK_TEST_COMMON})
  target_link_libraries(flextrack_test_common PUBLIC flextrack)
  target_include_directories(flextrack_test_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
endif()

# Every tests/<folder>/*_test.cpp is one Boost.Test executable and one ctest test named after
# the file (tests/<folder>/ is the folder of lib/ whose code the test checks; tests/cli the
# end-to-end runs of the command line).
# FLEXTRACK_TEST_COMPILE_OPTIONS: extra flags for those test programs' own sources (not the
# library, not tests/common). The sanitizer stage (tools/dev/sanitize.sh) gives them
# -fno-sanitize=undefined: the library and tests/common keep ASan and UBSan, the test sources
# keep ASan; UBSan's checks cost a quarter of a test source's build (clang 14 -O1: 34.4 s with
# both, 26.2 s with ASan only, scene_test.cpp). (-O0 would build a source in 15 s, but the test
# programs' unoptimised copies of the Eigen templates they share with the library are the ones
# the linker keeps: the sanitizer tests run about 3 times as long, 570 s against 175.)
set(FLEXTRACK_TEST_COMPILE_OPTIONS "" CACHE STRING "Extra compile options of the tests/<folder>/*_test.cpp programs")

# One main() for every test program (tests/common/test_main.cpp, Boost.Test's module entry),
# compiled once, so that the test sources do not define BOOST_TEST_MODULE and can share one
# precompiled header.
add_library(flextrack_test_main OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/common/test_main.cpp)
target_link_libraries(flextrack_test_main PRIVATE Boost::unit_test_framework)
target_compile_definitions(flextrack_test_main PRIVATE BOOST_TEST_DYN_LINK)

# FLEXTRACK_TEST_PCH: the headers every test program parses (Boost.Test, Eigen, the JSON
# library, the standard headers they use most), precompiled once (3.2 s, clang 14 with the
# sanitizer stage's flags) and reused by all of them. CPU seconds of one test source, without
# and with it: gcc 12 -O3 contact_test 7.7 / 7.1, moving_force_exact_test 6.8 / 5.3,
# plausibility_test 8.1 / 6.7, scene_test 16.8 / 15.3; clang 14 -O1 with AddressSanitizer
# contact_test 7.8 / 6.7, moving_force_exact_test 7.1 / 5.2, plausibility_test 9.2 / 7.1. About
# 1.5 s of each of the ~100 test sources, which CI compiles twice (Release and the sanitizer
# stage). A header a test source forgets to include is supplied by the precompiled one: the
# option OFF builds each source on its own.
option(FLEXTRACK_TEST_PCH "Precompile the headers shared by the test programs" ON)
set(FLEXTRACK_TEST_PCH_HEADERS <boost/test/unit_test.hpp> <Eigen/Dense> <nlohmann/json.hpp> <algorithm>
    <cmath> <filesystem> <fstream> <limits> <numbers> <sstream> <stdexcept> <string> <vector>)

file(GLOB_RECURSE FLEXTRACK_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${FLEXTRACK_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} $<TARGET_OBJECTS:flextrack_test_main>)
  target_compile_options(${name} PRIVATE ${FLEXTRACK_TEST_COMPILE_OPTIONS})
  target_link_libraries(${name} PRIVATE flextrack::internal Boost::unit_test_framework GSL::gsl nlohmann_json::nlohmann_json)
  if(TARGET flextrack_test_common)
    target_link_libraries(${name} PRIVATE flextrack_test_common)
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${SPECTRA_INCLUDE_DIR})
  target_compile_definitions(${name} PRIVATE BOOST_TEST_DYN_LINK
    FLEXTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FLEXTRACK_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(FLEXTRACK_TEST_PCH)
    if(NOT DEFINED _flextrack_pch_owner)  # the first test precompiles, the others reuse it
      set(_flextrack_pch_owner ${name})
      target_precompile_headers(${name} PRIVATE ${FLEXTRACK_TEST_PCH_HEADERS})
    else()
      target_precompile_headers(${name} REUSE_FROM ${_flextrack_pch_owner})
    endif()
  endif()
  if(NOT name STREQUAL "extreme_bdf_test")  # one ctest test per case: cmake/slow.cmake
    add_test(NAME ${name} COMMAND ${name})
  endif()
endforeach()

# Extra test scripts (CLI, consumer build) live in tests/cmake/*.cmake and are included here.
file(GLOB FLEXTRACK_TEST_SCRIPTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/*.cmake)
foreach(script ${FLEXTRACK_TEST_SCRIPTS})
  include(${script})
endforeach()

# Allocation check of the per-step path (Pinocchio's unittest/crba.cpp pattern, with a
# counting allocator instead of Eigen's EIGEN_RUNTIME_NO_MALLOC): the executable interposes
# malloc and operator new and links the library as built. Not under AddressSanitizer, which
# owns malloc itself (tools/dev/sanitize.sh sets FLEXTRACK_NOMALLOC_TEST=OFF; the Release stage
# runs it).
set(_flextrack_nomalloc_default ON)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(_flextrack_nomalloc_default OFF)
endif()
option(FLEXTRACK_NOMALLOC_TEST "Build and run the per-step allocation check (glibc)" ${_flextrack_nomalloc_default})
if(FLEXTRACK_NOMALLOC_TEST)
  add_executable(nomalloc_check ${CMAKE_CURRENT_SOURCE_DIR}/nomalloc/nomalloc_check.cpp
                 ${CMAKE_CURRENT_SOURCE_DIR}/common/fixtures.cpp)
  target_include_directories(nomalloc_check PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(nomalloc_check PRIVATE flextrack Boost::unit_test_framework ${CMAKE_DL_LIBS})
  target_compile_definitions(nomalloc_check PRIVATE BOOST_TEST_DYN_LINK)
  add_test(NAME nomalloc_check COMMAND nomalloc_check)
endif()
