#!/usr/bin/env bash
# Build the libFuzzer targets in build-fuzz (clang) and run each for SECONDS (default 180) on a
# copy of its seed corpus (fuzz/corpus/*; new inputs go to build-fuzz/corpus-*, the repository
# corpus is not modified). Crashes are written to build-fuzz/findings/. Exit status: non-zero if
# a target found something.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds=${1:-180}
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DFLEXTRACK_FUZZ=ON -DFLEXTRACK_BUILD_TESTS=OFF -DFLEXTRACK_BUILD_VALIDATION=OFF > /dev/null
cmake --build build-fuzz -j2 --target fuzz_scene fuzz_matrix_market
mkdir -p build-fuzz/findings
status=0
for t in scene matrix_market; do
  mkdir -p build-fuzz/corpus-$t
  cp -n fuzz/corpus/$t/* build-fuzz/corpus-$t/ 2>/dev/null || true
  echo "== fuzz_$t for $seconds s"
  # -timeout: a scene with a huge model may legitimately take long; 20 s per input is a finding.
  build-fuzz/fuzz/fuzz_$t build-fuzz/corpus-$t -max_total_time="$seconds" -max_len=8192 \
    -timeout=20 -rss_limit_mb=2048 -artifact_prefix=build-fuzz/findings/$t- -print_final_stats=1 \
    ${FUZZ_DICT_ARGS:-} || status=1
done
exit $status
