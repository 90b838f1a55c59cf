#!/usr/bin/env bash
# Collocation cost (docs/benchmarks.md, "Collocation: the step end's acceleration and the stage
# checks"): example 1 (reference_models/example1.json) with 40 structure modes under Radau IIA
# and Gauss (3 stages, the scene's 4000 steps), run with a BASELINE flextrack executable (e.g. a
# build of an older commit) and with this build's, in this one script, so that the ratios do
# not depend on the load of the machine. For each: the median CPU time (user + sys) of REPEATS
# runs, the integrator's evaluations and factorizations from summary.json, and with
# CALLGRIND=1 the instructions callgrind counts in flextrack::simulate (repeatable).
#
# usage: [CALLGRIND=1] tools/bench/bench_collocation.sh BASELINE_CLI NEW_CLI WORK_DIR [REPEATS]
set -euo pipefail
base=${1:?usage: bench_collocation.sh BASELINE_CLI NEW_CLI WORK_DIR [REPEATS]}
new=${2:?usage: bench_collocation.sh BASELINE_CLI NEW_CLI WORK_DIR [REPEATS]}
work=${3:?usage: bench_collocation.sh BASELINE_CLI NEW_CLI WORK_DIR [REPEATS]}
repeats=${4:-3}
root=$(cd "$(dirname "$0")/../.." && pwd)
for c in "$base" "$new"; do [[ -x "$c" ]] || { echo "bench_collocation.sh: no executable $c" >&2; exit 2; }; done
rm -rf "$work"; mkdir -p "$work"

python3 - "$root" "$work" <<'PY'
import json, sys
root, work = sys.argv[1], sys.argv[2]
scene = json.load(open(root + "/reference_models/example1.json"))
scene["structure"]["modes"] = 40
for kind in ("radau", "gauss"):
    s = json.loads(json.dumps(scene))
    s["integrator"] = {"type": kind, "stages": 3, "steps": scene["integrator"]["steps"]}
    json.dump(s, open(f"{work}/{kind}.json", "w"), indent=1)
PY

cpu() {  # $1 cli, $2 scene, $3 out dir: CPU seconds (user + sys) of one run
  python3 - "$1" "$2" "$3" <<'PY'
import os, subprocess, sys
cli, scene, out = sys.argv[1:]
subprocess.run([cli, "run", scene, "--out", out], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
t = os.times()
print(f"{t.children_user + t.children_system:.4f}")
PY
}

printf '%-6s %-9s %9s %12s %15s %16s\n' method build "CPU [s]" evaluations factorizations instructions
for kind in radau gauss; do
  for which in base new; do
    cli=$base; [[ $which == new ]] && cli=$new
    out="$work/$kind-$which"
    times=()
    for ((r = 0; r < repeats; ++r)); do times+=("$(cpu "$cli" "$work/$kind.json" "$out")"); done
    median=$(printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}')
    stats=$(python3 -c 'import json, sys; s = json.load(open(sys.argv[1]))
def find(x, k):
    if isinstance(x, dict):
        if k in x: return x[k]
        for v in x.values():
            r = find(v, k)
            if r is not None: return r
    return None
print(find(s, "evaluations"), find(s, "factorizations"))' "$out/summary.json")
    ir=-
    if [[ ${CALLGRIND:-0} == 1 ]]; then
      valgrind --tool=callgrind --callgrind-out-file="$work/cg.$kind.$which" --toggle-collect='flextrack::simulate*' \
        "$cli" run "$work/$kind.json" --out "$out.cg" >/dev/null 2>"$work/cg.$kind.$which.log"
      ir=$(sed -n 's/^summary: *//p' "$work/cg.$kind.$which")
    fi
    printf '%-6s %-9s %9s %12s %15s %16s\n' "$kind" "$which" "$median" $stats "$ir"
  done
done
