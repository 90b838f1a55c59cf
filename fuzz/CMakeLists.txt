# libFuzzer targets (clang only), built with -DFLEXTRACK_FUZZ=ON:
#   fuzz_scene          parseScene() on arbitrary text (JSON syntax, keys, values, models)
#   fuzz_matrix_market  readMatrixMarket() on arbitrary file contents
# The library sources are compiled again here with the fuzzer and sanitizer instrumentation,
# so the normal library target is untouched. Run: fuzz/run.sh (see docs/stability.md).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FLEXTRACK_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++; "
                      "found ${CMAKE_CXX_COMPILER_ID}")
endif()
set(FT_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g -O1)
add_library(flextrack_fuzzlib STATIC ${FLEXTRACK_SOURCES})
target_include_directories(flextrack_fuzzlib PUBLIC ${PROJECT_SOURCE_DIR}/lib/include PRIVATE ${PROJECT_SOURCE_DIR}/lib/src ${SPECTRA_INCLUDE_DIR})
target_link_libraries(flextrack_fuzzlib PUBLIC Eigen3::Eigen GSL::gsl nlohmann_json::nlohmann_json)
target_compile_options(flextrack_fuzzlib PRIVATE ${FT_FUZZ_FLAGS})
foreach(name fuzz_scene fuzz_matrix_market)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE ${FT_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE flextrack_fuzzlib)
endforeach()
