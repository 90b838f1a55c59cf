#!/usr/bin/env bash
# The 1000-case sweep benchmark (docs/benchmarks.md): an alpha x mu grid of example 1 (paper's
# beam, 40 elements, 12 modes, 4000 generalized-alpha steps a case, envelopes only), timed as
#   1. `flextrack sweep --jobs 1`,
#   2. `flextrack sweep --jobs 2` (the table must be identical to 1's: cmp),
#   3. the same cases as separate `flextrack run` calls (one process per case, as a shell loop
#      over the CLI does it), on RUNS of the cases (default all 1000) and scaled to 1000,
# in this one script, and prints the wall times and their ratios.
#
# usage: tools/bench/bench_sweep.sh BUILD_DIR WORK_DIR [ALPHAS] [MUS] [RUNS]
#   ALPHAS x MUS cases (default 40 x 25 = 1000); RUNS how many of them go through `flextrack run`
set -euo pipefail
build=${1:?usage: bench_sweep.sh BUILD_DIR WORK_DIR [ALPHAS] [MUS] [RUNS]}
work=${2:?usage: bench_sweep.sh BUILD_DIR WORK_DIR [ALPHAS] [MUS] [RUNS]}
alphas=${3:-40}
mus=${4:-25}
runs=${5:-$((alphas * mus))}
cli="$build/flextrack"
[[ -x "$cli" ]] || { echo "bench_sweep.sh: no flextrack executable at $cli" >&2; exit 2; }
rm -rf "$work"; mkdir -p "$work/scenes"

python3 - "$work" "$alphas" "$mus" "$runs" <<'PY'
import json, sys
work, na, nm, runs = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
scene = {
    "structure": {"type": "beam", "dim": 2, "length": 20.0, "elements": 40, "E": 2.1e11,
                  "A": 0.1, "I": 0.01, "mass_per_length": 1000.0, "mass": "consistent",
                  "ends": "pinned-pinned", "modes": 12},
    "nondimensional": {"alpha": 0.25, "mu": 0.2, "gamma": 0.0},
    "vehicle": {"type": "wheels", "count": 1},
    "rails": [{"along": "beam"}],
    "motion": {"type": "constant_speed", "s0": 0.0},
    "loads": {"gravity": [0.0, -9.81]},
    "initial": {"type": "static"},
    "integrator": {"type": "generalized_alpha", "steps": 4000, "rho_inf": 0.9},
    "time": {"start": 0.0, "end": "exit"},
    "output": {"samples": 400, "probes": [{"label": "midspan", "rail": 0, "fraction": 0.5}],
               "wheel_forces": True, "energy": False},
}
# alpha from 0.025 by 0.025; mu from 0.04 by 0.04 (every case a moving mass, no mu = 0 force)
alpha = [round(0.025 * (i + 1), 6) for i in range(na)]
mu = [round(0.04 * (j + 1), 6) for j in range(nm)]
study = {"description": "bench_sweep.sh: %d x %d alpha x mu grid of example 1" % (na, nm),
         "scene": scene,
         "axes": [{"key": "nondimensional.alpha", "values": alpha},
                  {"key": "nondimensional.mu", "values": mu}],
         "combine": "grid"}
json.dump(study, open(work + "/study.json", "w"), indent=1)
k = 0
for a in alpha:
    for m in mu:
        if k >= runs:
            break
        s = json.loads(json.dumps(scene))
        s["nondimensional"]["alpha"] = a
        s["nondimensional"]["mu"] = m
        json.dump(s, open("%s/scenes/%04d.json" % (work, k), "w"))
        k += 1
PY

now() { date +%s.%N; }
t0=$(now); "$cli" sweep "$work/study.json" --out "$work/j1" --jobs 1 --quiet --no-plots
t1=$(now); "$cli" sweep "$work/study.json" --out "$work/j2" --jobs 2 --quiet --no-plots
t2=$(now)
for f in "$work"/scenes/*.json; do
  "$cli" run "$f" --out "$work/runs/$(basename "$f" .json)" > /dev/null
done
t3=$(now)

if cmp -s "$work/j1/cases.csv" "$work/j2/cases.csv"; then same=identical; else same=DIFFERENT; fi
n=$((alphas * mus))
python3 - "$n" "$runs" "$t0" "$t1" "$t2" "$t3" "$same" "$(nproc)" "$(cut -d' ' -f1-3 /proc/loadavg)" <<'PY'
import sys
n, runs = int(sys.argv[1]), int(sys.argv[2])
t0, t1, t2, t3 = map(float, sys.argv[3:7])
same, cores, load = sys.argv[7], sys.argv[8], sys.argv[9]
j1, j2, r = t1 - t0, t2 - t1, (t3 - t2) * n / runs
print("bench_sweep: %d cases (example 1, 40 elements, 12 modes, 4000 steps), %s cores, load %s"
      % (n, cores, load))
print("  flextrack sweep --jobs 1        %8.2f s  %7.2f ms/case" % (j1, 1e3 * j1 / n))
print("  flextrack sweep --jobs 2        %8.2f s  %7.2f ms/case   speed-up over --jobs 1: %.2fx"
      % (j2, 1e3 * j2 / n, j1 / j2))
print("  %4d x flextrack run (scaled)   %8.2f s  %7.2f ms/case   (%d runs timed: %.2f s)"
      % (n, r, 1e3 * r / n, runs, t3 - t2))
print("  separate runs / sweep --jobs 2: %.1fx;  / sweep --jobs 1: %.1fx" % (r / j2, r / j1))
print("  cases.csv of --jobs 1 and --jobs 2: %s" % same)
PY
[[ "$same" == identical ]]
