#!/usr/bin/env bash
# Reduction at scale (docs/benchmarks.md, "Large models"): for each size, generate the deck as
# Matrix Market + mesh (not committed), then one `bench_large measure` process per m1 (so each
# peak RSS is its own). Usage: tools/bench/bench_large.sh BUILD_DIR WORK_DIR [DOFS...]
# (default sizes 1e4 1e5; add 1000000 for the 1e6 run). M1S="20 50 100" to change the m1 list.
# MODES_TAG=name writes each run's modes to WORK_DIR/modes_<DOFs>_<m1>_<name>.txt, for
# tools/bench/compare_modes.py (e.g. FLEXTRACK_EIGENSOLVER=spectra MODES_TAG=spectra, then
# MODES_TAG=block: the single-vector baseline and the block Lanczos on the same deck).
set -euo pipefail
build=${1:?build dir}; work=${2:?work dir}; shift 2
sizes=("$@"); [[ ${#sizes[@]} -gt 0 ]] || sizes=(10000 100000)
m1s=${M1S:-"20 50 100"}
bin="$build/bench_large"
# CHOLMOD brings OpenMP (libgomp): on a shared, oversubscribed machine its threads made the
# 1e4 build 7x and the steps 10x slower (docs/benchmarks.md); one thread unless told.
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
echo "OMP_NUM_THREADS=$OMP_NUM_THREADS FLEXTRACK_EIGENSOLVER=${FLEXTRACK_EIGENSOLVER:-} FLEXTRACK_LANCZOS_BLOCK=${FLEXTRACK_LANCZOS_BLOCK:-}; machine: $(getconf _NPROCESSORS_ONLN) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) at start, $(date -u +%FT%TZ)"
"$bin" header
for n in "${sizes[@]}"; do
  dir="$work/deck_$n"
  [[ -f "$dir/K.mtx" ]] || "$bin" generate --dofs "$n" --out "$dir" >&2
  for m in $m1s; do
    extra=(); [[ -n "${MODES_TAG:-}" ]] && extra=(--modes-out "$work/modes_${n}_${m}_${MODES_TAG}.txt")
    "$bin" measure "$dir" --m1 "$m" "${extra[@]}"
  done
done
echo "load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
