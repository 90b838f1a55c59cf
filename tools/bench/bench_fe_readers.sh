#!/usr/bin/env bash
# The FE-code readers at size (docs/benchmarks.md, "FE-code readers"): for each size, the
# bench_large space-frame deck (Matrix Market + mesh, generated if absent), written as DMIG punch,
# Abaqus MATRIX INPUT and ANSYS HBMAT by bench_fe_readers, then each reader timed in its own
# process (its own peak RSS), the Matrix Market reader of the same deck first. Ratios against it:
# "MB/s ratio" the parse rate (bytes over the time without the checks), "time ratio" the parse
# time of the same deck (the formats spend more or fewer bytes per nonzero). Big files: put
# WORK_DIR under /tmp.
# Usage: tools/bench/bench_fe_readers.sh BUILD_DIR WORK_DIR [DOFS...]   (default 100000);
# FORMATS="mm dmig" to time only some (mm first: the ratios are against the first), REPEAT=1 for
# one run of each.
set -euo pipefail
build=${1:?build dir}; work=${2:?work dir}; shift 2
sizes=("$@"); [[ ${#sizes[@]} -gt 0 ]] || sizes=(100000)
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
echo "machine: $(getconf _NPROCESSORS_ONLN) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) at start, $(date -u +%FT%TZ)"
"$build/bench_fe_readers" header | sed 's/$/  MB\/s ratio  time ratio/'
for n in "${sizes[@]}"; do
  dir="$work/deck_$n"
  [[ -f "$dir/K.mtx" ]] || "$build/bench_large" generate --dofs "$n" --out "$dir" >&2
  [[ -f "$dir/deck.mac" ]] || "$build/bench_fe_readers" write "$dir" >&2
  base=""; base_t=""
  for f in ${FORMATS:-mm dmig abaqus hbmat}; do
    # The faster of REPEAT runs (2; CPU time, the machine is shared).
    line=$(for r in $(seq "${REPEAT:-2}"); do "$build/bench_fe_readers" time "$dir" "$f"; done | sort -g -k4 | head -1)
    rate=$(awk '{print $6}' <<<"$line")
    parse=$(awk '{print $4 - $5}' <<<"$line")
    [[ -n "$base" ]] || { base=$rate; base_t=$parse; }
    echo "$line  $(awk -v r="$rate" -v b="$base" -v p="$parse" -v q="$base_t" 'BEGIN {printf "%11.2f %11.2f", r / b, p / q}')"
  done
done
echo "load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
