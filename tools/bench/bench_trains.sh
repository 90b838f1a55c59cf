#!/usr/bin/env bash
# Moving-force trains (docs/benchmarks.md, "Trains of moving forces"): the 25-case HSLM-A1 speed
# sweep of reference_models/studies/train_speed_sweep.json (50 axles as moving forces, 4 modes,
# the 15 m bridge, 40-100 m/s) and the 1000-case example-1 grid of bench_sweep.sh, each timed
# with a BASELINE flextrack executable (e.g. a build of an older commit) and with this build's,
# in this one script, so that the ratios do not depend on the load of the machine:
#   1. the study with generalized-alpha (dt = 0.5 ms), `sweep --jobs 1`, baseline and new;
#   2. the study with "integrator": {"type": "modal_exact"}, baseline and new: its maxima and
#      minima case by case against the baseline's (to round-off) and against 1.;
#   3. the HSLM-A1..A10 family at 40..120 m/s by 1 m/s (810 cases) with modal_exact on the 15 m
#      bridge (train_bridge.json) and on the 20 + 25 + 20 m viaduct of the railway check
#      (hslm_viaduct.json, its section forces and deck envelope), `sweep --jobs 2`, baseline and
#      new, their maxima compared;
#   4. the 1000-case grid, `sweep --jobs 2`, baseline and new (tables compared).
# Each timing is the median of REPEATS runs (default 3; VIADUCT_REPEATS, default REPEATS, for
# the viaduct family, some minutes of CPU a run): wall time and the CPU time (user + sys) of the
# process and its children, which a loaded machine inflates less than the wall time.
#
# usage: tools/bench/bench_trains.sh BASELINE_CLI NEW_CLI WORK_DIR [REPEATS [VIADUCT_REPEATS]]
set -euo pipefail
base=${1:?usage: bench_trains.sh BASELINE_CLI NEW_CLI WORK_DIR [REPEATS]}
new=${2:?usage: bench_trains.sh BASELINE_CLI NEW_CLI WORK_DIR [REPEATS]}
work=${3:?usage: bench_trains.sh BASELINE_CLI NEW_CLI WORK_DIR [REPEATS]}
repeats=${4:-3}
viaduct_repeats=${5:-$repeats}
root=$(cd "$(dirname "$0")/../.." && pwd)
for c in "$base" "$new"; do [[ -x "$c" ]] || { echo "bench_trains.sh: no executable $c" >&2; exit 2; }; done
rm -rf "$work"; mkdir -p "$work"

python3 - "$root" "$work" <<'PY'
import json, sys
root, work = sys.argv[1], sys.argv[2]
scene = json.load(open(root + "/reference_models/studies/train_bridge.json"))
axes = json.load(open(root + "/reference_models/studies/train_speed_sweep.json"))["axes"]
exact = {"type": "modal_exact", "dt": 0.001}
for name, integrator in (("galpha", scene["integrator"]), ("exact", exact)):
    s = json.loads(json.dumps(scene))
    s["integrator"] = integrator
    json.dump({"description": "bench_trains.sh: HSLM-A1 sweep, " + name, "scene": s, "axes": axes},
              open("%s/study_%s.json" % (work, name), "w"), indent=1)
# The HSLM-A family, every train at 40, 41, ..., 120 m/s, on both structures (the viaduct's
# finite-element files by absolute path: the scene is written into the study).
trains = ["HSLM-A%d" % i for i in range(1, 11)]
for name, path in (("bridge", "train_bridge.json"), ("viaduct", "hslm_viaduct.json")):
    s = json.load(open(root + "/reference_models/studies/" + path))
    s["integrator"] = exact
    for key in ("punch", "bulk"):
        if key in s["structure"]:
            s["structure"][key] = root + "/reference_models/studies/" + s["structure"][key]
    json.dump({"description": "bench_trains.sh: HSLM-A1..A10 at 40..120 m/s, " + name, "scene": s,
               "axes": [{"key": "vehicle.name", "values": trains},
                        {"key": "motion.speed", "from": 40.0, "to": 120.0, "step": 1.0}], "combine": "grid"},
              open("%s/family_%s.json" % (work, name), "w"), indent=1)
PY
# The example-1 grid of bench_sweep.sh (the same scene and axes).
mkdir -p "$work/grid"
python3 - "$work/grid" <<'PY'
import json, sys
scene = {
    "structure": {"type": "beam", "dim": 2, "length": 20.0, "elements": 40, "E": 2.1e11,
                  "A": 0.1, "I": 0.01, "mass_per_length": 1000.0, "mass": "consistent",
                  "ends": "pinned-pinned", "modes": 12},
    "nondimensional": {"alpha": 0.25, "mu": 0.2, "gamma": 0.0},
    "vehicle": {"type": "wheels", "count": 1}, "rails": [{"along": "beam"}],
    "motion": {"type": "constant_speed", "s0": 0.0}, "loads": {"gravity": [0.0, -9.81]},
    "initial": {"type": "static"},
    "integrator": {"type": "generalized_alpha", "steps": 4000, "rho_inf": 0.9},
    "time": {"start": 0.0, "end": "exit"},
    "output": {"samples": 400, "probes": [{"label": "midspan", "rail": 0, "fraction": 0.5}],
               "wheel_forces": True, "energy": False},
}
study = {"description": "bench_trains.sh: 40 x 25 alpha x mu grid of example 1", "scene": scene,
         "axes": [{"key": "nondimensional.alpha", "values": [round(0.025 * (i + 1), 6) for i in range(40)]},
                  {"key": "nondimensional.mu", "values": [round(0.04 * (j + 1), 6) for j in range(25)]}],
         "combine": "grid"}
json.dump(study, open(sys.argv[1] + "/study.json", "w"), indent=1)
PY

# median wall and CPU (user + sys) time [s] of `CLI sweep STUDY --out DIR --jobs J` over the
# repeats, as "WALL CPU"
timed() {
  python3 - "${TIMED_REPEATS:-$repeats}" "$3" "$@" <<'PY'
import os, resource, shutil, statistics, subprocess, sys, time
repeats, out, cli, study, _, jobs = int(sys.argv[1]), sys.argv[2], *sys.argv[3:7]
walls, cpus = [], []
for _ in range(repeats):
    shutil.rmtree(out, ignore_errors=True)
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([cli, "sweep", study, "--out", out, "--jobs", jobs, "--quiet", "--no-plots"],
                   check=True, stdout=subprocess.DEVNULL)
    walls.append(time.perf_counter() - t0)
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpus.append(r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
print(statistics.median(walls), statistics.median(cpus))
PY
}

tb=$(timed "$base" "$work/study_galpha.json" "$work/base_galpha" 1)
tn=$(timed "$new" "$work/study_galpha.json" "$work/new_galpha" 1)
te=$(timed "$new" "$work/study_exact.json" "$work/new_exact" 1)
teb=$(timed "$base" "$work/study_exact.json" "$work/base_exact" 1)
fbb=$(timed "$base" "$work/family_bridge.json" "$work/base_fam_bridge" 2)
fbn=$(timed "$new" "$work/family_bridge.json" "$work/new_fam_bridge" 2)
fvb=$(TIMED_REPEATS=$viaduct_repeats timed "$base" "$work/family_viaduct.json" "$work/base_fam_viaduct" 2)
fvn=$(TIMED_REPEATS=$viaduct_repeats timed "$new" "$work/family_viaduct.json" "$work/new_fam_viaduct" 2)
gb=$(timed "$base" "$work/grid/study.json" "$work/base_grid" 2)
gn=$(timed "$new" "$work/grid/study.json" "$work/new_grid" 2)

python3 - "$work" "$tb" "$tn" "$te" "$gb" "$gn" "$repeats" "$(nproc)" "$(cut -d' ' -f1-3 /proc/loadavg)" \
  "$teb" "$fbb" "$fbn" "$fvb" "$fvn" "$viaduct_repeats" <<'PY'
import csv, json, sys
work = sys.argv[1]
(tb, cb), (tn, cn), (te, ce), (gb, gcb), (gn, gcn) = (map(float, a.split()) for a in sys.argv[2:7])
repeats, cores, load = sys.argv[7], sys.argv[8], sys.argv[9]
(teb, ceb), (fbb, cfbb), (fbn, cfbn), (fvb, cfvb), (fvn, cfvn) = (map(float, a.split()) for a in sys.argv[10:15])
def table(d):
    return list(csv.DictReader(open(work + "/" + d + "/cases.csv")))
def counters(d):
    s = json.load(open(work + "/" + d + "/cases/0000/summary.json"))
    return "%d steps, %d evaluations, %s load evaluations, %d factorizations" % (
        s["steps"], s["evaluations"], s.get("load_evaluations", "-"), s["factorizations"])
n = 25
print("bench_trains: medians of %s runs (the viaduct family: %s), %s cores, load %s" % (repeats, sys.argv[15], cores, load))
print("HSLM-A1 study (25 cases, 50 axles, 4 modes), sweep --jobs 1 (wall; CPU):")
print("  baseline generalized-alpha   %7.2f s  %8.2f ms/case; CPU %8.2f ms/case   case 0: %s" % (tb, 1e3 * tb / n, 1e3 * cb / n, counters("base_galpha")))
print("  new generalized-alpha        %7.2f s  %8.2f ms/case; CPU %8.2f ms/case   case 0: %s" % (tn, 1e3 * tn / n, 1e3 * cn / n, counters("new_galpha")))
print("  baseline modal_exact         %7.2f s  %8.2f ms/case; CPU %8.2f ms/case   case 0: %s" % (teb, 1e3 * teb / n, 1e3 * ceb / n, counters("base_exact")))
print("  new modal_exact              %7.2f s  %8.2f ms/case; CPU %8.2f ms/case   case 0: %s" % (te, 1e3 * te / n, 1e3 * ce / n, counters("new_exact")))
print("  ratios: baseline / new generalized-alpha %.1fx (CPU %.1fx);  baseline / new modal_exact %.1fx (CPU %.1fx)"
      % (tb / tn, cb / cn, teb / te, ceb / ce))

def extremes(d1, d2):
    """The largest difference of the probes' maxima and minima (the "... max" and "... min"
    columns) between two tables, case by case, relative to the column's largest |value|; and
    whether every case is ok in both."""
    a, b = table(d1), table(d2)
    worst, where = 0.0, "-"
    ok = len(a) == len(b) and all(x["status"] == y["status"] == "ok" for x, y in zip(a, b))
    for col in a[0]:
        if not (col.endswith(" max") or col.endswith(" min")) or col not in b[0]:
            continue
        try:
            scale = max(abs(float(x[col])) for x in a)
        except ValueError:
            continue
        for x, y in zip(a, b):
            d = abs(float(x[col]) - float(y[col])) / scale if scale > 0 else 0.0
            if d > worst:
                worst, where = d, col
    return worst, where, ok

# Round-off: the closed form of a mode is summed from its particular and free parts, each up
# to about 100 times the response on these scenes (2 m p2 / k against the static deflection for
# mode 1 with 0.5 m elements at 100 m/s), so 1e-16 x 100 x the few hundred operations of a
# row is a few 1e-12 of the peak; 1e-10 is far above that and far below a change of method.
def same(d1, d2):
    w, col, ok = extremes(d1, d2)
    verdict = "round-off" if w <= 1e-10 and ok else "DIFFERENT"
    return "max |new - baseline| / max|value| %.3g (%s; %s), every case ok: %s" % (w, col, verdict, ok)
print("  modal_exact maxima and minima, new against baseline: " + same("base_exact", "new_exact"))
a, b, c = table("base_galpha"), table("new_galpha"), table("new_exact")
for col in ("midspan [m] min", "midspan acc [m/s^2] max"):
    d_new = max(abs(float(x[col]) - float(y[col])) for x, y in zip(a, b))
    d_ex = max(abs(float(x[col]) - float(y[col])) / abs(float(x[col])) for x, y in zip(a, c))
    print("  %-24s max |new - baseline| %.3g;  max |modal_exact - generalized-alpha| / |value| %.3g"
          % (col, d_new, d_ex))
for name, (wb, cpb, wn, cpn) in (("15 m bridge (train_bridge.json)", (fbb, cfbb, fbn, cfbn)),
                                 ("3-span viaduct (hslm_viaduct.json)", (fvb, cfvb, fvn, cfvn))):
    d = "bridge" if "bridge" in name else "viaduct"
    rows = len(table("new_fam_" + d))
    print("HSLM-A1..A10 x 40..120 m/s by 1 (%d cases), modal_exact, %s, sweep --jobs 2:" % (rows, name))
    print("  baseline %7.2f s (CPU %7.2f s, %6.2f ms/case)   new %7.2f s (CPU %7.2f s, %6.2f ms/case)   ratio %.2fx (CPU %.2fx)"
          % (wb, cpb, 1e3 * cpb / rows, wn, cpn, 1e3 * cpn / rows, wb / wn, cpb / cpn))
    print("  maxima and minima: " + same("base_fam_" + d, "new_fam_" + d))
print("example-1 grid (1000 cases, moving masses, 12 modes, 4000 steps), sweep --jobs 2:")
print("  baseline %7.2f s (CPU %7.2f s)   new %7.2f s (CPU %7.2f s)   ratio %.2fx (CPU %.2fx)"
      % (gb, gcb, gn, gcn, gb / gn, gcb / gcn))
same = open(work + "/base_grid/cases.csv").read() == open(work + "/new_grid/cases.csv").read()
print("  cases.csv of baseline and new: %s" % ("identical" if same else "DIFFERENT"))
PY
