# Validation harness: independent references (Simbody full-order Lagrange-multiplier models,
# GSL analytic series) for the reduced-order results. See docs/validation/.
find_package(Simbody QUIET)
find_package(Boost REQUIRED COMPONENTS unit_test_framework)

# Analytic and semi-analytic series (GSL only).
file(GLOB VAL_SERIES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/series/*.cpp)
if(VAL_SERIES_SOURCES)
  add_library(flextrack_series STATIC ${VAL_SERIES_SOURCES})
  target_include_directories(flextrack_series PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(flextrack_series PUBLIC Eigen3::Eigen GSL::gsl)
endif()

# Full-order Simbody models. Simbody's exported flags force -std=c++11: set the standard after.
file(GLOB VAL_SIMBODY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/simbody/*.cpp)
if(VAL_SIMBODY_SOURCES AND Simbody_FOUND)
  add_library(flextrack_simbody STATIC ${VAL_SIMBODY_SOURCES})
  target_include_directories(flextrack_simbody PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${Simbody_INCLUDE_DIR})
  target_link_libraries(flextrack_simbody PUBLIC flextrack ${Simbody_LIBRARIES})
  # Simbody 3.7's index types give ambiguous operator== under C++20's rewritten comparisons
  # (GCC 12 errors): its translation units (validation/simbody/*.cpp) are C++17; the public
  # headers there do not include Simbody, so consumers stay C++20.
  set_target_properties(flextrack_simbody PROPERTIES CXX_STANDARD 17)
  target_compile_options(flextrack_simbody INTERFACE -std=c++20)
endif()

set(VAL_LIBS flextrack GSL::gsl)
if(TARGET flextrack_series)
  list(APPEND VAL_LIBS flextrack_series)
endif()
if(TARGET flextrack_simbody)
  list(APPEND VAL_LIBS flextrack_simbody)
endif()

# Harness programs.
file(GLOB VAL_TOOLS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.cpp)
foreach(src ${VAL_TOOLS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ${VAL_LIBS})
endforeach()

# Harness tests (run by ctest with the rest).
file(GLOB VAL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.cpp)
foreach(src ${VAL_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ${VAL_LIBS} Boost::unit_test_framework)
  target_compile_definitions(${name} PRIVATE BOOST_TEST_DYN_LINK FLEXTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # tests/common's header-only helpers (run_columns.hpp), shared with the unit tests.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name})
endforeach()
