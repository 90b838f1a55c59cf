#!/usr/bin/env python3
"""Writes the extreme-case scenes of this directory (run from anywhere; python3 only).

Each scene's "description" states the case and the behaviour expected;
tests/simulation/extreme_*_test.cpp checks it and docs/stability.md lists the figures. Base: the paper's example 1 beam
(l = 20 m, rho l = 20 t, EI = 2.1e9 N m^2, 40 elements, omega_1 = 35.756 rad/s)."""
import copy, json, math, os

HERE = os.path.dirname(os.path.abspath(__file__))
OMEGA1 = math.pi**2 / 20.0**2 * math.sqrt(2.1e9 / 1000.0)  # pinned-pinned, rad/s

BEAM = {"type": "beam", "dim": 2, "length": 20.0, "elements": 40, "E": 2.1e11, "A": 0.1,
        "I": 0.01, "mass_per_length": 1000.0, "mass": "consistent", "ends": "pinned-pinned",
        "modes": 12, "damping": {"modal_ratio": 0.01}}
PROBES = [{"label": "midspan", "rail": 0, "fraction": 0.5},
          {"label": "quarter", "rail": 0, "fraction": 0.25}]


def scene(desc, **kw):
    s = {"description": desc, "structure": copy.deepcopy(BEAM),
         "nondimensional": {"alpha": 0.25, "mu": 0.2, "gamma": 0.0},
         "vehicle": {"type": "wheels", "count": 1}, "rails": [{"along": "beam"}],
         "motion": {"type": "constant_speed", "s0": 0.0}, "loads": {"gravity": [0.0, -9.81]},
         "initial": {"type": "static"},
         "integrator": {"type": "generalized_alpha", "steps": 4000, "rho_inf": 0.9},
         "time": {"start": 0.0, "end": "exit"},
         "output": {"samples": 400, "probes": copy.deepcopy(PROBES), "wheel_forces": True, "energy": True}}
    for k, v in kw.items():
        if v is None:
            del s[k]
        else:
            s[k] = v
    return s


def write(name, s):
    with open(os.path.join(HERE, name + ".json"), "w") as f:
        json.dump(s, f, indent=2)
        f.write("\n")


def write_mtx(name, n, entries, comment):
    with open(os.path.join(HERE, name), "w") as f:
        f.write("%%MatrixMarket matrix coordinate real symmetric\n% " + comment + "\n")
        f.write("%d %d %d\n" % (n, n, len(entries)))
        for i, j, v in entries:
            f.write("%d %d %.17g\n" % (i, j, v))


# ---- supercritical and quasi-static speeds -------------------------------------------------
for alpha in (2, 5, 10):
    write("supercritical_alpha%d" % alpha, scene(
        "Supercritical speed alpha = %d (v = %.4g m/s), one moving mass mu = 0.2. Expected: "
        "generalized-alpha stable at 4000 steps over the crossing, the response converged in the "
        "step (error against 4x the steps below 1%%), energy balance residual small; the peak "
        "deflection comes after the mass has left (free vibration)." % (alpha, alpha * OMEGA1 * 20 / math.pi),
        nondimensional={"alpha": float(alpha), "mu": 0.2, "gamma": 0.0},
        time={"start": 0.0, "end": "exit", "after": 0.5 * 2 * math.pi / OMEGA1}))
write("quasistatic_alpha0.001", scene(
    "Quasi-static crossing alpha = 0.001 (v = 0.2276 m/s, 88 s), one mass mu = 0.2, from static "
    "equilibrium. Expected: the midspan deflection follows the static deflection of the parked "
    "vehicle at each position s(t) (full FE stiffness) to within the modal truncation plus the "
    "free vibration started by the entry over the sloped support (bound 4.3e-6 m, 1.4e-3 of the "
    "vehicle's static deflection, derived in tests/simulation/extreme_speed_test.cpp).",
    nondimensional={"alpha": 0.001, "mu": 0.2, "gamma": 0.0},
    integrator={"type": "generalized_alpha", "dt": 0.005, "rho_inf": 0.9},
    output={"samples": 200, "probes": copy.deepcopy(PROBES), "wheel_forces": True, "energy": True}))

# ---- heavy vehicles ------------------------------------------------------------------------
for mu in (1, 2, 5, 10):
    write("heavy_mu%d" % mu, scene(
        "Heavy vehicle mu = %d (a %d t mass on a 20 t beam), alpha = 0.25. Expected: stable, the "
        "response converged in the step (error against 4x the steps below 1%%), energy balance "
        "residual small." % (mu, 20 * mu),
        nondimensional={"alpha": 0.25, "mu": float(mu), "gamma": 0.0}))

# ---- stiff vehicles: two wheels and a body on springs, internal frequency r omega_1 -------
# Body mass 2 t on springs k to each wheel in x and y: fixed-interface frequency sqrt(2k/m_b).
write_mtx("sprung_M.mtx", 6, [(1, 1, 100.0), (2, 2, 100.0), (3, 3, 100.0), (4, 4, 100.0),
                              (5, 5, 2000.0), (6, 6, 2000.0)],
          "wheels 100 kg at nodes 0, 1; body 2000 kg at node 2; DOFs Ux Uy of nodes 0, 1, 2")
with open(os.path.join(HERE, "sprung_mesh.json"), "w") as f:
    json.dump({"name": "sprung two-wheel vehicle", "dim": 2,
               "nodes": [[0.0, 0.0], [-2.0, 0.0], [-1.0, 0.5]],
               "dofs": [[0, "Ux", 0], [0, "Uy", 1], [1, "Ux", 2], [1, "Uy", 3], [2, "Ux", 4], [2, "Uy", 5]]},
              f, indent=1)
    f.write("\n")
for r in (100, 1000, 10000, 100000):
    k = 2000.0 * (r * OMEGA1) ** 2 / 2
    tag = "1e%d" % round(math.log10(r))
    write_mtx("sprung_K_%s.mtx" % tag, 6,
              [(1, 1, k), (3, 3, k), (5, 5, 2 * k), (5, 1, -k), (5, 3, -k),
               (2, 2, k), (4, 4, k), (6, 6, 2 * k), (6, 2, -k), (6, 4, -k)],
              "springs k = %.6g N/m body-wheel in x and y: omega_body = %g omega_1" % (k, r))
    for integ, opts in (("galpha", {"type": "generalized_alpha", "dt": 2e-4, "rho_inf": 0.9}),
                        ("bdf", {"type": "bdf", "dt": 1e-4, "rtol": 1e-6, "atol": 1e-9}),
                        ("rk45", {"type": "rk45", "dt": 1e-4, "rtol": 1e-6, "atol": 1e-9, "max_steps": 100000})):
        expect = {"galpha": "stable at dt = 2e-4 s (chosen for the low modes: omega_1 dt = 0.007), the "
                            "stiff body mode damped numerically",
                  "bdf": "stable, the step set by the low modes, not by the stiff one",
                  "rk45": "an explicit method: refused up front or stopped, naming the stable step"}[integ]
        write("stiff_vehicle_%s_%s" % (tag, integ), scene(
            "Stiff vehicle: body internal frequency %s omega_1 (springs k = %.3g N/m), two wheels 2 m "
            "apart, alpha = 0.25 (v = %.4g m/s). Integrator %s. Expected: %s." % (tag, k, 0.25 * OMEGA1 * 20 / math.pi, integ, expect),
            nondimensional={"alpha": 0.25},
            vehicle={"type": "matrix_market", "mass": "sprung_M.mtx", "stiffness": "sprung_K_%s.mtx" % tag,
                     "mesh": "sprung_mesh.json", "wheels": [{"node": 0}, {"node": 1}], "modes": 2},
            integrator=opts,
            output={"samples": 200, "probes": copy.deepcopy(PROBES) + [
                {"label": "body_uy", "body": "vehicle", "node": 2, "component": "Uy"}],
                "wheel_forces": True, "energy": True}))

# ---- many structural modes: omega_max / omega_1 >= 1e4 -------------------------------------
many = copy.deepcopy(BEAM)
# A = 1000 m^2 (mass per length unchanged): an axially near-rigid beam, so that the axial modes
# (first one 2000 omega_1) no longer fill the lowest 150 and those reach bending mode ~145:
# omega_max / omega_1 > 1e4. With A = 0.1 they interleave and 150 modes reach only 2427.
many.update({"elements": 120, "modes": 150, "A": 1000.0})
for integ, opts in (("galpha", {"type": "generalized_alpha", "steps": 4000, "rho_inf": 0.9}),
                    ("bdf", {"type": "bdf", "dt": 1e-4, "rtol": 1e-6, "atol": 1e-9}),
                    ("rk45", {"type": "rk45", "dt": 1e-4, "rtol": 1e-6, "atol": 1e-9, "max_steps": 20000})):
    write("many_modes_%s" % integ, scene(
        "150 structure modes of a 120-element beam (omega_max / omega_1 > 1e4), one mass mu = 0.2, "
        "alpha = 0.25. Integrator %s. Expected: %s." % (integ, {
            "galpha": "stable at 4000 steps (omega_1 dt = 0.09), the low-mode response as with 12 modes",
            "bdf": "stable, steps set by the accuracy of the low modes",
            "rk45": "refused up front or stopped, naming the stable step and the mode"}[integ]),
        structure=many, integrator=opts))

# ---- undamped long runs ----------------------------------------------------------------------
und = copy.deepcopy(BEAM)
del und["damping"]
write("undamped_1e6_steps", scene(
    "Undamped example 1 (two wheels, gamma = 0.1, mu = 0.2, alpha = 0.25) with 1e6 generalized-alpha "
    "steps (rho_inf = 1: no numerical dissipation). Expected: energy balance residual bounded, no "
    "secular growth. The full run is documented in docs/stability.md; the test runs it at 1e5 steps.",
    structure=und, nondimensional={"alpha": 0.25, "mu": 0.2, "gamma": 0.1},
    vehicle={"type": "wheels", "count": 2},
    integrator={"type": "generalized_alpha", "steps": 1000000, "rho_inf": 1.0},
    time={"start": 0.0, "end": "exit", "after": 2.0},
    output={"samples": 1000, "probes": copy.deepcopy(PROBES), "wheel_forces": True, "energy": True}))
def free_free(base, modes=10):
    """The base beam with free ends (3 rigid-body modes among `modes`)."""
    b = copy.deepcopy(base)
    b["ends"] = "free-free"
    b["modes"] = modes
    return b


ff = free_free(und)
write("free_free_undamped", scene(
    "Undamped free-free beam (3 rigid-body modes kept among 10), no gravity, vibrating in its first "
    "flexible mode (5 mm) while a mu = 0.2 mass crosses at 20 m/s. Expected: the transverse linear "
    "momentum P_y and the angular momentum L_z of both bodies stay constant while the wheel is on "
    "the beam (to the integrator's second-order error) and the energy balance closes (the drive "
    "does work only through the prescribed travel); where the wheel leaves the free, displaced beam "
    "end onto the fixed exit track, the track takes its transverse momentum m v and the run says so "
    "in a note (the angular-momentum balance books the track's impulse as a jump).",
    structure=ff, nondimensional=None, vehicle={"type": "point_mass", "mass": 4000.0},
    motion={"type": "constant_speed", "speed": 20.0, "s0": 0.0},
    loads=None, initial={"type": "mode", "mode": 1, "amplitude": 0.005},
    integrator={"type": "generalized_alpha", "steps": 20000, "rho_inf": 1.0},
    time={"start": 0.0, "end": "exit"},
    output={"samples": 400, "probes": copy.deepcopy(PROBES), "wheel_forces": True, "energy": True,
            "momentum": True}))

# ---- contact switching ------------------------------------------------------------------------
write("switch_all_wheels_on_nodes", scene(
    "Five wheels 0.5 m apart (the element length): every wheel switches element at the same "
    "instant, and at t = 0 the front wheel is exactly on node 20 (midspan) and all the others on "
    "nodes. Expected: runs to the exit, velocity updates applied at the shared switch points, "
    "energy balance residual small.",
    nondimensional={"alpha": 0.25},
    vehicle={"type": "wheels", "masses": [800.0] * 5, "offsets": [10.0, 9.5, 9.0, 8.5, 8.0]}))
write("switch_enter_leave_sloped", scene(
    "Two wheels enter and leave the beam over its supports, where the beam (sagged by its own "
    "weight, static initial state) has a slope of 1.56e-3 rad. Expected: the run reports each "
    "entry and exit (notes 'enters', 'leaves', momentum-consistent update); the wheel's vertical "
    "velocity jumps by v theta = 0.18 m/s but the impulse goes into the pinned support (the wheel "
    "is at the support node, where G = 0), so the modal velocities do not jump; the wheel's "
    "kinetic-energy jump is booked and the energy balance closes.",
    nondimensional={"alpha": 0.5, "mu": 0.2, "gamma": 0.1}, vehicle={"type": "wheels", "count": 2},
    time={"start": 0.0, "end": "exit", "after": 0.02}))
write("start_stop_on_structure", scene(
    "The vehicle (two wheels 2 m apart, 2 t each) starts at rest on the beam at s = 4 m, "
    "accelerates at 20 m/s^2 (2 g, infinite jerk at the corners of the trapezoid), cruises at "
    "10 m/s, brakes at 20 m/s^2 and stops at s = 14 m, then stays 1 s. Expected: stable, energy "
    "balance residual small, the wheel forces jump by m a at the acceleration corners.",
    nondimensional=None, vehicle={"type": "wheels", "masses": [2000.0, 2000.0], "offsets": [4.0, 2.0]},
    motion={"type": "trapezoidal", "distance": 10.0, "v_max": 10.0, "accel": 20.0, "decel": 20.0},
    integrator={"type": "generalized_alpha", "dt": 2e-4, "rho_inf": 0.9},
    time={"start": 0.0, "end": 3.0}))

# ---- a heavy mass crossing a free-free structure under gravity (free fall) ----------------------
fall = free_free(BEAM)
write("heavy_free_free_fall", scene(
    "A 100 t mass (mu = 5) crosses a free-free beam at 40 m/s while the whole system falls "
    "freely under gravity (large rigid-body motion: 1.4 m in 0.53 s). Expected: every point falls "
    "as -g t^2 / 2 (uniform gravity deforms nothing), the wheel force stays zero, no drift of the "
    "rigid-body modes.",
    structure=fall, nondimensional=None, vehicle={"type": "point_mass", "mass": 100000.0},
    motion={"type": "constant_speed", "speed": 40.0, "s0": 0.0}, initial={"type": "rest"},
    time={"start": 0.0, "end": 0.49},
    integrator={"type": "generalized_alpha", "steps": 4000, "rho_inf": 0.9}))

# ---- very short next to very long elements (Matrix Market structure) -----------------------
# A pinned-pinned 20 m beam (example 1 section) of 8 elements, 4 m long next to 5 mm long
# (ratio 800), assembled here: 2D Euler-Bernoulli frame elements, consistent mass.
EA, EI, RHO_A = 2.1e11 * 0.1, 2.1e9, 1000.0
xs = [0.0, 4.0, 4.01, 8.0, 8.005, 12.0, 12.02, 16.0, 20.0]
nn = len(xs)
free = [(n, c) for n in range(nn) for c in ("Ux", "Uy", "Rz")
        if not (n == 0 and c in ("Ux", "Uy")) and not (n == nn - 1 and c == "Uy")]
index = {nc: i for i, nc in enumerate(free)}
Kg, Mg = {}, {}
for e in range(nn - 1):
    L = xs[e + 1] - xs[e]
    loc = [(e, "Ux"), (e, "Uy"), (e, "Rz"), (e + 1, "Ux"), (e + 1, "Uy"), (e + 1, "Rz")]
    k = [[0.0] * 6 for _ in range(6)]
    m = [[0.0] * 6 for _ in range(6)]
    for a, b, v in ((0, 0, 1), (0, 3, -1), (3, 0, -1), (3, 3, 1)):
        k[a][b] += EA / L * v
        m[a][b] += RHO_A * L / 6 * (2 if a == b else 1)
    kb = [[12, 6 * L, -12, 6 * L], [6 * L, 4 * L * L, -6 * L, 2 * L * L],
          [-12, -6 * L, 12, -6 * L], [6 * L, 2 * L * L, -6 * L, 4 * L * L]]
    mb = [[156, 22 * L, 54, -13 * L], [22 * L, 4 * L * L, 13 * L, -3 * L * L],
          [54, 13 * L, 156, -22 * L], [-13 * L, -3 * L * L, -22 * L, 4 * L * L]]
    bi = [1, 2, 4, 5]
    for a in range(4):
        for b in range(4):
            k[bi[a]][bi[b]] += EI / L**3 * kb[a][b]
            m[bi[a]][bi[b]] += RHO_A * L / 420 * mb[a][b]
    for a in range(6):
        for b in range(6):
            if loc[a] in index and loc[b] in index:
                i, j = index[loc[a]], index[loc[b]]
                if i >= j:
                    Kg[(i, j)] = Kg.get((i, j), 0.0) + k[a][b]
                    Mg[(i, j)] = Mg.get((i, j), 0.0) + m[a][b]
n = len(free)
write_mtx("short_long_K.mtx", n, [(i + 1, j + 1, v) for (i, j), v in sorted(Kg.items()) if v != 0],
          "pinned-pinned beam, elements 4 m next to 5-20 mm (make_scenes.py)")
write_mtx("short_long_M.mtx", n, [(i + 1, j + 1, v) for (i, j), v in sorted(Mg.items()) if v != 0],
          "consistent mass of the same beam")
with open(os.path.join(HERE, "short_long_mesh.json"), "w") as f:
    json.dump({"name": "beam with short and long elements", "dim": 2, "nodes": [[x, 0.0] for x in xs],
               "dofs": [[nd, c, i] for i, (nd, c) in enumerate(free)],
               "elements": [[e, e + 1, "beam"] for e in range(nn - 1)]}, f, indent=1)
    f.write("\n")
write("switch_short_long_elements", scene(
    "Two wheels (gamma = 0.1, mu = 0.2, alpha = 0.25) cross a beam whose 4 m elements alternate "
    "with 5, 10 and 20 mm ones (length ratio 800): a wheel crosses a short element within two "
    "steps. Expected: every switch point handled (velocity updates counted), the response "
    "converged in the step, energy balance residual small.",
    structure={"type": "matrix_market", "mass": "short_long_M.mtx", "stiffness": "short_long_K.mtx",
               "mesh": "short_long_mesh.json", "modes": 12, "damping": {"modal_ratio": 0.01}},
    rails=[{"elements": list(range(nn - 1))}],
    nondimensional={"alpha": 0.25, "mu": 0.2, "gamma": 0.1}, vehicle={"type": "wheels", "count": 2}))
