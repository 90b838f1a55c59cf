# cmake -P script run by the consumer_package test (tests/cmake/consumer.cmake).
# Inputs: BINARY_DIR (the built flextrack tree), SOURCE_DIR (tests/consumer), WORK_DIR,
# CXX_COMPILER, BUILD_TYPE.
foreach(var BINARY_DIR SOURCE_DIR WORK_DIR CXX_COMPILER BUILD_TYPE)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_consumer.cmake: -D${var}=... is required")
  endif()
endforeach()

function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

# A clean prefix and consumer build every time: nothing left from an earlier run may satisfy
# find_package.
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
set(build ${WORK_DIR}/build)

run_step("install into ${prefix}"
  ${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${prefix} --config ${BUILD_TYPE})
if(NOT EXISTS ${prefix}/include/flextrack/simulation/simulation.hpp)
  message(FATAL_ERROR "the install put no headers into ${prefix}/include/flextrack")
endif()

run_step("configure the consumer"
  ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${build}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
    -DCMAKE_BUILD_TYPE=${BUILD_TYPE})
# The package must come from the prefix, not from the build tree or a system copy.
file(STRINGS ${build}/CMakeCache.txt dir_line REGEX "^flextrack_DIR:")
string(FIND "${dir_line}" "${prefix}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "find_package(flextrack) did not use the install prefix: ${dir_line}")
endif()

run_step("build the consumer" ${CMAKE_COMMAND} --build ${build} --config ${BUILD_TYPE})
run_step("run the consumer" ${build}/consumer)
message(STATUS "consumer: ${step_output}")

# The README example: two 10 t wheels 3 m apart on a 20 m pinned-pinned beam,
# EI = 210e9 * 0.01 N m^2, at 20 m/s (alpha = pi v / (omega_1 l) ~ 0.08). The largest static
# midspan deflection of two equal loads P at a and l - a, with a = (l - b)/2 (the midspan
# influence line is concave, so the symmetric position is the worst) is
#   2 P a (3 l^2 - 4 a^2) / (48 EI)   (a <= l/2)   = 15.07 mm.
# At this speed the dynamic peak stays close to it: accept 0.95 .. 1.5 times the static value
# (a missing gravity load, a wrong sign of the probe, a factor 2 in the loads all fall outside).
if(NOT step_output MATCHES "peak midspan deflection under the vehicle: ([0-9.]+) mm")
  message(FATAL_ERROR "the consumer printed no peak deflection: ${step_output}")
endif()
set(peak_mm ${CMAKE_MATCH_1})
# cmake's math is integer-only: compare in micrometres. P = 98100 N, a = 8.5 m,
# 3 l^2 - 4 a^2 = 911 m^2, 48 EI = 1.008e11 N m^2:
#   2 * 98100 * 8.5 * 911 / 1.008e11 m = (2 * 98100 * 85 * 911) / 1008000 um = 15072 um.
math(EXPR static_um "2 * 98100 * 85 * 911 / 1008000")
string(REPLACE "." ";" parts "${peak_mm}")
list(GET parts 0 whole)
list(LENGTH parts n)
set(frac "000")
if(n GREATER 1)
  list(GET parts 1 frac)
  string(SUBSTRING "${frac}000" 0 3 frac)
endif()
math(EXPR peak_um "${whole} * 1000 + 1${frac} - 1000")
math(EXPR lo "${static_um} * 95 / 100")
math(EXPR hi "${static_um} * 150 / 100")
if(peak_um LESS lo OR peak_um GREATER hi)
  message(FATAL_ERROR "peak midspan deflection ${peak_mm} mm is outside [${lo}, ${hi}] um "
                      "(0.95 .. 1.5 times the static ${static_um} um)")
endif()
message(STATUS "consumer peak ${peak_um} um, static ${static_um} um: ok")
