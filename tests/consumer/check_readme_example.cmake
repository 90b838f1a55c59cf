# cmake -P script run by the readme_example_matches_consumer test: the first ```cpp block of
# README (-DREADME=...) must be identical to PROGRAM (-DPROGRAM=..., tests/consumer/main.cpp).
foreach(var README PROGRAM)
  if(NOT EXISTS "${${var}}")
    message(FATAL_ERROR "check_readme_example.cmake: ${var}='${${var}}' does not exist")
  endif()
endforeach()

file(READ "${README}" readme)
file(READ "${PROGRAM}" program)
string(FIND "${readme}" "\n```cpp\n" open_at)
if(open_at EQUAL -1)
  message(FATAL_ERROR "${README}: no ```cpp code block")
endif()
math(EXPR body_at "${open_at} + 8")
string(SUBSTRING "${readme}" ${body_at} -1 rest)
string(FIND "${rest}" "\n```" close_at)
if(close_at EQUAL -1)
  message(FATAL_ERROR "${README}: the ```cpp code block is not closed")
endif()
math(EXPR body_len "${close_at} + 1")  # keep the last line's newline
string(SUBSTRING "${rest}" 0 ${body_len} block)

if(NOT block STREQUAL program)
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/readme_block.cpp" "${block}")
  message(FATAL_ERROR "the README's C++ example differs from ${PROGRAM}; the README block is in "
                      "${CMAKE_CURRENT_BINARY_DIR}/readme_block.cpp (diff them), update one from the other")
endif()
message(STATUS "README example == ${PROGRAM}")
