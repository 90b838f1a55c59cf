cmake_minimum_required(VERSION 3.20)
project(flextrack VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FLEXTRACK_BUILD_TESTS "Build the unit tests" ON)
option(FLEXTRACK_BUILD_VALIDATION "Build the validation harness (needs Simbody)" ON)
option(FLEXTRACK_BUILD_BENCHMARKS "Build the benchmark programs of tools/bench" ON)
option(FLEXTRACK_WITH_MPI "flextrack sweep over MPI ranks (mpirun), when CMake finds MPI" ON)
option(FLEXTRACK_NO_MALLOC_CHECK "Compile EIGEN_RUNTIME_NO_MALLOC into the library (debug allocation checks)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_path(SPECTRA_INCLUDE_DIR Spectra/SymGEigsShiftSolver.h REQUIRED)
find_package(Threads REQUIRED)
# MPI is optional: without it the sweep runs on threads and shards (docs/studies.md).
if(FLEXTRACK_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
endif()

# CHOLMOD (SuiteSparse, optional): the supernodal sparse Cholesky of the body-1 eigen-solve
# (sparse_cholesky.hpp). Debian 12's libsuitesparse-dev ships no CMake config, so the header
# and library are found directly. OFF, or not found: Eigen's SimplicialLLT (same results to
# round-off, slower and more memory on large models). flextrack_use_cholmod gives the settings
# to the library target.
option(FLEXTRACK_USE_CHOLMOD "Use CHOLMOD (libsuitesparse-dev) for sparse Cholesky if found" ON)
set(FLEXTRACK_CHOLMOD_LINK "")
if(FLEXTRACK_USE_CHOLMOD)
  find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
  find_library(CHOLMOD_LIBRARY cholmod)
  if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY)
    message(STATUS "flextrack: sparse Cholesky with CHOLMOD (${CHOLMOD_LIBRARY})")
    set(FLEXTRACK_CHOLMOD_LINK ${CHOLMOD_LIBRARY})
  else()
    message(STATUS "flextrack: CHOLMOD not found, sparse Cholesky with Eigen SimplicialLLT")
  endif()
else()
  message(STATUS "flextrack: FLEXTRACK_USE_CHOLMOD=OFF, sparse Cholesky with Eigen SimplicialLLT")
endif()
# Only sparse_cholesky.cpp sees CHOLMOD (so the two configurations share every other object in
# ccache).
function(flextrack_use_cholmod target)
  if(FLEXTRACK_CHOLMOD_LINK)
    set_source_files_properties(${PROJECT_SOURCE_DIR}/lib/src/linalg/sparse_cholesky.cpp
      DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
      PROPERTIES COMPILE_DEFINITIONS FLEXTRACK_HAVE_CHOLMOD INCLUDE_DIRECTORIES ${CHOLMOD_INCLUDE_DIR})
    target_link_libraries(${target} PRIVATE ${FLEXTRACK_CHOLMOD_LINK})
  endif()
endfunction()

include(GNUInstallDirs)

# ---- the library ---------------------------------------------------------------
# ---- sources begin
# The library's sources by folder, in layer order: a folder includes only headers of the
# folders before it (docs/architecture.md).
set(FLEXTRACK_SOURCE_FOLDERS common linalg integrators fe railway io reduction track model algorithm simulation scene report study)
set(FLEXTRACK_SOURCES_common
  json_value.cpp
  progress.cpp
  suggest.cpp)
set(FLEXTRACK_SOURCES_linalg
  block_lanczos.cpp
  exact_energy.cpp
  sparse_cholesky.cpp)
set(FLEXTRACK_SOURCES_integrators
  collocation.cpp
  collocation_tableau.cpp
  collocation_accuracy.cpp
  generalized_alpha.cpp
  modal_exact.cpp
  gsl_integrator.cpp
  integrator.cpp)
set(FLEXTRACK_SOURCES_fe
  element_rigidity.cpp
  fe_deck.cpp
  fe_elements.cpp
  fe_model.cpp
  fe_truss.cpp
  rigid_body.cpp)
set(FLEXTRACK_SOURCES_railway
  coach.cpp
  coach_3d.cpp
  en1991_damping.cpp
  hertz_contact.cpp
  hslm.cpp
  suspension.cpp
  train_file.cpp)
set(FLEXTRACK_SOURCES_io
  fe_labelled.cpp
  fe_model_io.cpp
  fortran_format.cpp
  matrix_market.cpp
  nastran_cards.cpp
  nastran_coords.cpp
  read_abaqus_mtx.cpp
  read_ansys_hbmat.cpp
  read_ansys_nodes.cpp
  read_dmig.cpp
  unit_systems.cpp)
set(FLEXTRACK_SOURCES_reduction
  mechanism_check.cpp
  modal.cpp
  mode_check.cpp
  mode_kinds.cpp
  section_rotation.cpp)
set(FLEXTRACK_SOURCES_track
  contact.cpp
  contact_offset.cpp
  irregularity.cpp
  motion.cpp)
set(FLEXTRACK_SOURCES_model
  free_rotation.cpp
  reduced_model.cpp)
set(FLEXTRACK_SOURCES_algorithm
  acceleration_cutoff.cpp
  arrow_solve.cpp
  evaluate.cpp
  evaluate_low_rank.cpp
  free_mode_adequacy.cpp
  section_forces.cpp
  static_response.cpp)
set(FLEXTRACK_SOURCES_simulation
  case_envelope.cpp
  deck_envelope.cpp
  energy_balance.cpp
  lift_off.cpp
  momentum.cpp
  moving_force_energy.cpp
  moving_force_exact.cpp
  moving_force_peaks.cpp
  observers.cpp
  profile_resolution.cpp
  reduced_system_structured.cpp
  rigid_motion.cpp
  run_observers.cpp
  run_setup.cpp
  simulation.cpp
  stepper.cpp
  switch_points.cpp
  window_recorder.cpp)
set(FLEXTRACK_SOURCES_scene
  frame_payload.cpp
  frame_vehicle.cpp
  read_contact.cpp
  read_frame_payload.cpp
  read_initial.cpp
  read_loads.cpp
  read_motion.cpp
  read_nondimensional.cpp
  read_output.cpp
  read_rail_vehicle.cpp
  read_rails.cpp
  read_structure.cpp
  read_time.cpp
  read_track.cpp
  read_train.cpp
  rail_paths.cpp
  read_vehicle.cpp
  scene.cpp
  scene_exit.cpp
  scene_import.cpp
  scene_integrator.cpp
  scene_irregularity.cpp
  scene_modal.cpp
  scene_notes.cpp
  scene_rail_beams.cpp
  scene_rail_offset.cpp
  scene_track_normal.cpp
  scene_readers.cpp
  scene_wheel_constraints.cpp
  structure_body.cpp
  structure_cache.cpp)
set(FLEXTRACK_SOURCES_report
  envelope_output.cpp
  free_mode_report.cpp
  output.cpp
  plausibility.cpp
  plausibility_step.cpp
  plausibility_units.cpp
  rail_vehicle_checks.cpp
  momentum_notes.cpp
  railway_dynamic_factor.cpp
  run_report.cpp
  section_report.cpp
  window_metrics.cpp)
set(FLEXTRACK_SOURCES_study
  study.cpp
  study_case.cpp
  study_envelope.cpp
  study_plan.cpp
  study_report.cpp
  study_sweep.cpp
  study_table.cpp)
set(FLEXTRACK_SOURCES "")
foreach(folder ${FLEXTRACK_SOURCE_FOLDERS})
  foreach(src ${FLEXTRACK_SOURCES_${folder}})
    list(APPEND FLEXTRACK_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/lib/src/${folder}/${src})
  endforeach()
endforeach()
# ---- sources end
add_library(flextrack ${FLEXTRACK_SOURCES})
add_library(flextrack::flextrack ALIAS flextrack)
target_include_directories(flextrack PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/lib/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Sources include their private headers by folder ("simulation/stepper.hpp") from lib/src.
target_include_directories(flextrack PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/lib/src ${SPECTRA_INCLUDE_DIR})
# (An installed static flextrack links libcholmod by its path.)
flextrack_use_cholmod(flextrack)
target_link_libraries(flextrack PUBLIC Eigen3::Eigen Threads::Threads PRIVATE GSL::gsl nlohmann_json::nlohmann_json)
set_target_properties(flextrack PROPERTIES POSITION_INDEPENDENT_CODE ON)
# flextrack::internal: the library plus its private headers (lib/src), for the tests and
# benchmarks that check a private piece (the Lanczos, the dense kernels, the FE-code readers'
# helpers) directly. Not installed.
add_library(flextrack_internal INTERFACE)
add_library(flextrack::internal ALIAS flextrack_internal)
target_link_libraries(flextrack_internal INTERFACE flextrack)
target_include_directories(flextrack_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/lib/src ${SPECTRA_INCLUDE_DIR})
target_compile_options(flextrack PRIVATE -Wall -Wextra)
# Unity build: the library's translation units each parse Eigen, nlohmann-json and Spectra and
# instantiate the same templates; compiled 8 to a unit they build in about half the CPU time.
# Off by default (CMake leaves CMAKE_UNITY_BUILD to the developer, and a developer wants one
# edited file recompiled alone); tools/build.sh turns it on. The sanitizer stage of the CI
# (tools/dev/sanitize.sh) builds without it, so every source is also compiled on its own.
option(FLEXTRACK_UNITY_BUILD "Compile the library's sources 8 to a translation unit" OFF)
if(FLEXTRACK_UNITY_BUILD)
  set_target_properties(flextrack PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()
if(FLEXTRACK_NO_MALLOC_CHECK)
  target_compile_definitions(flextrack PUBLIC EIGEN_RUNTIME_NO_MALLOC)
endif()

# ---- the command-line tool -----------------------------------------------------
file(GLOB FLEXTRACK_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/flextrack/*.cpp)
if(FLEXTRACK_TOOL_SOURCES)
  add_executable(flextrack_cli ${FLEXTRACK_TOOL_SOURCES})
  set_target_properties(flextrack_cli PROPERTIES OUTPUT_NAME flextrack)
  target_link_libraries(flextrack_cli PRIVATE flextrack nlohmann_json::nlohmann_json)
  if(FLEXTRACK_WITH_MPI AND MPI_CXX_FOUND)
    target_link_libraries(flextrack_cli PRIVATE MPI::MPI_CXX)
    target_compile_definitions(flextrack_cli PRIVATE FLEXTRACK_WITH_MPI)
    message(STATUS "flextrack sweep: MPI found (${MPI_CXX_LIBRARIES}), mpirun supported")
  else()
    message(STATUS "flextrack sweep: built without MPI (threads and shards only)")
  endif()
  install(TARGETS flextrack_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# ---- benchmarks (not tests) ----------------------------------------------------
file(GLOB FLEXTRACK_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/bench/*.cpp)
if(NOT FLEXTRACK_BUILD_BENCHMARKS)
  set(FLEXTRACK_BENCH_SOURCES "")
endif()
foreach(src ${FLEXTRACK_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE flextrack::internal)
endforeach()

# ---- install and package config ------------------------------------------------
include(CMakePackageConfigHelpers)
install(TARGETS flextrack EXPORT flextrackTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY lib/include/flextrack DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT flextrackTargets NAMESPACE flextrack:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flextrack)
configure_package_config_file(cmake/flextrackConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/flextrackConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flextrack)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/flextrackConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flextrackConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/flextrackConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flextrack)

# ---- the Python module (python/, optional) -----------------------------------------
# On when pybind11 is found; off in a sanitizer build (a module built with -fsanitize cannot be
# loaded by a Python that was not). The library and the CLI build without Python.
include(python/FindFlextrackPython.cmake)

# ---- tests -----------------------------------------------------------------------
if(FLEXTRACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FLEXTRACK_PYTHON)
  add_subdirectory(python)
endif()
if(FLEXTRACK_BUILD_VALIDATION AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/validation/CMakeLists.txt)
  add_subdirectory(validation)
endif()
option(FLEXTRACK_FUZZ "Build the libFuzzer targets of fuzz/ (clang; see fuzz/run.sh)" OFF)
if(FLEXTRACK_FUZZ)
  add_subdirectory(fuzz)
endif()
