#!/usr/bin/env bash
# Build the library, the CLI and every test with AddressSanitizer and UndefinedBehaviorSanitizer
# in build-asan/ (clang if installed, else gcc) and run the ctest suite there (all but the
# test labelled "slow", below). Any sanitizer report aborts the test that triggers it
# (halt_on_error), so the exit status is ctest's.
# Usage: tools/dev/sanitize.sh [extra ctest args, e.g. -R bad_input]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."

tools/deps.sh
cxx=${CXX:-$(command -v clang++ || command -v g++)}
san="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
# The flags also go to the environment: the consumer_package test configures a separate CMake
# project against the installed (instrumented) library, and CMake seeds its flags from them.
# Line tables are all a sanitizer stack trace needs (file:line per frame); full debug info
# (-g) makes the build and its links slower for nothing the reports print.
case "$($cxx --version)" in *clang*) dbg=-gline-tables-only ;; *) dbg=-g1 ;; esac
export CXXFLAGS="$san $dbg -O1"
export LDFLAGS="-fsanitize=address,undefined"
# Left out here because the Release stage (tools/test.sh) covers them: the validation harness
# (Simbody), the benchmark programs, the allocation check (it interposes malloc, which
# AddressSanitizer owns), and the MPI sweep: OpenMPI's own start-up allocations (in MCA
# components it dlopens and closes again) are reported by LeakSanitizer as leaks from
# "<unknown module>" frames that no suppression can name (study_test then fails on such leaks,
# none of them in flextrack's code). The sweep's rank-independent code (plan, shards,
# merge) still runs here, in study_test's other cases.
# The test programs' own sources are built without UBSan (FLEXTRACK_TEST_COMPILE_OPTIONS,
# tests/CMakeLists.txt): it is a quarter of their build time; the library, tests/common and the
# CLI keep both sanitizers, the test sources keep ASan.
# No unity build here (FLEXTRACK_UNITY_BUILD=OFF): the Release stage (tools/build.sh) compiles
# the library 8 sources to a unit, this one every source alone, so that a source that compiles
# only beside the others in its unit (a missing include) fails the CI.
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
  -DFLEXTRACK_UNITY_BUILD=OFF \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 $dbg" -DFLEXTRACK_BUILD_VALIDATION=OFF \
  -DFLEXTRACK_BUILD_BENCHMARKS=OFF -DFLEXTRACK_NOMALLOC_TEST=OFF -DFLEXTRACK_WITH_MPI=OFF \
  -DFLEXTRACK_TEST_COMPILE_OPTIONS=-fno-sanitize=undefined
cmake --build build-asan -j2
# detect_leaks: LeakSanitizer needs ptrace, which some containers forbid; keep it on where it works.
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_stack_use_after_return=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# Instrumented code runs 2-5x slower: give each test 5x the default ctest timeout.
# -LE slow: extreme_bdf_test (msbdf on the 1e4/1e5 stiff vehicles and 150 modes, 1 min 46 s in
# Release, several times that here) is left out; the same integrator code runs under the
# sanitizers on the 1e2 and 1e3 scenes of extreme_stiff_test.
ctest --test-dir build-asan --output-on-failure -j2 --timeout 7500 -LE slow "$@"
