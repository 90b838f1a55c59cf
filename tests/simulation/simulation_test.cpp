// Tests of lib/include/flextrack/simulation/simulation.hpp: whole runs against closed forms and
// conservation laws.
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <fstream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "common/fixtures.hpp"
#include "common/run_columns.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;

namespace {

constexpr double kPi = std::numbers::pi;

// A point mass at x0 on a rail along the whole of a pinned-pinned testBeam2d (the common
// scene of these tests).
ModelSpec pointMassOnBeam(int elements, int modes, double mass, double x0, double approach, double exit) {
  ModelSpec spec;
  spec.structure = testBeam2d(elements);
  spec.structure_modes = modes;
  spec.vehicle = makePointMass(2, mass, Eigen::Vector3d(x0, 0, 0));
  spec.wheels = {Wheel{0, 0}};
  spec.rails = {wholeBeamRail(spec.structure, approach, exit)};
  return spec;
}

// A run at constant speed v from s = 0 with generalized-alpha at step dt until t_end (the
// defaults of RunSpec otherwise).
RunSpec constantSpeedRun(double v, double dt, double t_end) {
  RunSpec run;
  run.motion = makeConstantSpeed(0.0, v);
  run.integrator.dt = dt;
  run.t_end = t_end;
  return run;
}

// Undamped pinned-pinned Euler-Bernoulli beam under a force -P entering at x = 0 at t = 0
// with speed v (Fryba, "Vibration of solids and structures under moving loads", Ch. 1):
// with phi_n = sin(n pi x / L), generalised mass rho A L / 2, forcing -P sin(Omega_n t),
// Omega_n = n pi v / L, from rest,
//   q_n(t) = -(2P/(rho A L)) [sin(Omega_n t) - (Omega_n/omega_n) sin(omega_n t)] / (omega_n^2 - Omega_n^2).
double movingForceSeries(double P, double v, double L, double EI, double rhoA, int N, double x, double t) {
  double w = 0;
  for (int n = 1; n <= N; ++n) {
    const double wn = std::pow(n * kPi / L, 2) * std::sqrt(EI / rhoA);
    const double Wn = n * kPi * v / L;
    const double qn = -(2 * P / (rhoA * L)) * (std::sin(Wn * t) - (Wn / wn) * std::sin(wn * t)) / (wn * wn - Wn * Wn);
    w += std::sin(n * kPi * x / L) * qn;
  }
  return w;
}

}  // namespace

BOOST_AUTO_TEST_CASE(massless_moving_force_matches_the_closed_form_modal_series) {
  const double L = 10, P = 1e4;
  const BeamSection sec = testBeamSection();
  const double EI = sec.E * sec.Iz, rhoA = sec.rho * sec.A;
  const double w1 = std::pow(kPi / L, 2) * std::sqrt(EI / rhoA);
  ModelSpec spec;
  spec.structure = testBeam2d(40);
  // The 8 lowest FE modes are the bending modes 1..7 and the first axial mode (which the
  // vertical force does not excite); the series keeps the same 7 bending modes.
  spec.structure_modes = 8;
  spec.vehicle = makePointMass(2, 1e-9, Eigen::Vector3d::Zero());  // massless: mu = 4e-12
  spec.wheels = {Wheel{0, 0}};
  spec.rails = {wholeBeamRail(spec.structure, 0, 1)};
  NodalLoad f;
  f.body = NodalLoad::Body::Vehicle;
  f.node = 0;
  f.component = Uy;
  f.value = -P;
  spec.loads = {f};
  const ReducedModel model(spec);
  for (double alpha : {0.25, 0.5, 0.8, 2.0}) {  // alpha = 1 is the n = 1 resonance (0/0 here)
    const double v = alpha * w1 * L / kPi;  // Eq. (82): docs/theory.md, "Eq. (82): alpha"
    RunSpec run;
    run.motion = makeConstantSpeed(0.0, v);
    run.integrator.kind = IntegratorKind::GeneralizedAlpha;
    run.integrator.rho_inf = 1.0;
    run.integrator.dt = 2e-5;
    run.t_end = L / v;
    run.output_dt = run.t_end / 200;
    Probe mid;
    mid.kind = Probe::Kind::RailPoint;
    mid.position = L / 2;
    mid.label = "mid";
    run.probes = {mid};
    const RunResult res = simulate(model, run);
    BOOST_REQUIRE_MESSAGE(res.ok, res.message);
    const int c = column(res, "mid");
    const double wstatic = P * L * L * L / (48 * EI);
    double err = 0, peak = 0;
    for (const Eigen::VectorXd& row : res.rows) {
      err = std::max(err, std::abs(row(c) - movingForceSeries(P, v, L, EI, rhoA, 7, L / 2, row(0))));
      peak = std::max(peak, std::abs(row(c)));
    }
    // Error budget relative to the static midspan deflection: FE frequencies of 40 Hermite
    // elements are high by ~(k h)^4 / 2880 (< 1e-8 for mode 1, 3e-5 for mode 7) and their
    // nodal shapes are the sines to the same order; the trapezoidal rule's phase error
    // (omega dt)^2 / 12 is 7e-11 for mode 1 and 2e-5 for mode 7 over the crossing. Modes 2..7
    // carry under 10% of the response, so 1e-4 of w_static bounds the sum with margin.
    BOOST_TEST(err < 1e-4 * wstatic, "alpha " << alpha << ": max error " << err << " m, w_static " << wstatic);
    BOOST_TEST(peak > 0.5 * wstatic);  // a non-trivial response
    // Constant speed: no s'' terms were computed.
    BOOST_TEST(!res.terms.k_beta);
  }
}

BOOST_AUTO_TEST_CASE(parked_vehicle_in_static_equilibrium_carries_its_weight) {
  // Sign convention (contact.hpp, reduced_model.hpp): F_c is the force of body 2 on body 1,
  // so a parked mass m under gravity -g y gives F_c,y = -m g.
  const double m = 500, g = 9.81;
  ModelSpec spec = pointMassOnBeam(10, 12, m, 3.3, 0, 0);
  spec.gravity = Eigen::Vector3d(0, -g, 0);
  const ReducedModel model(spec);
  RunSpec run;
  run.motion = makeConstantSpeed(0.0, 0.0);
  run.initial.kind = InitialState::Kind::Static;
  run.integrator.dt = 1e-3;
  run.t_end = 0.05;
  const RunResult res = simulate(model, run);
  BOOST_REQUIRE_MESSAGE(res.ok, res.message);
  const int fy = column(res, "F_w0_y");
  for (const Eigen::VectorXd& row : res.rows) {
    // The beam's own weight is not on the wheel; the wheel carries m g exactly in
    // equilibrium: round-off of a 14-DOF solve, 1e-9 relative.
    BOOST_TEST(std::abs(row(fy) + m * g) < 1e-9 * m * g);
  }
  // At rest no motion term is used.
  BOOST_TEST(!res.terms.motion_damping);
  BOOST_TEST(!res.terms.k_gamma);

  // Gravity on the vehicle only, every mode kept: the static deflection at node 3 (x = 3 m)
  // is the closed form of a simply supported beam under P = m g at a = 3.3 m (Hermite
  // elements are nodally exact for point loads): x <= a: P b x (L^2 - b^2 - x^2) / (6 L EI).
  spec.structure_gravity = false;
  spec.structure_modes = spec.structure.numDofs();
  const ReducedModel alone(spec);
  Probe node3;
  node3.kind = Probe::Kind::StructureDof;
  node3.node = 3;
  node3.component = Uy;
  node3.label = "n3";
  run.probes = {node3};
  const RunResult st = simulate(alone, run);
  BOOST_REQUIRE_MESSAGE(st.ok, st.message);
  const BeamSection sec = testBeamSection();
  const double L = 10, a = 3.3, b = L - a, x = 3.0, EI = sec.E * sec.Iz;
  const double expect = -m * g * b * x * (L * L - b * b - x * x) / (6 * L * EI);
  // Round-off of the dense 30-mode solve: 1e-9 relative.
  BOOST_TEST(std::abs(st.rows.front()(column(st, "n3")) - expect) < 1e-9 * std::abs(expect));
}

BOOST_AUTO_TEST_CASE(energy_balance_closes_at_second_order_in_the_step) {
  // Heavy moving mass (mu = 0.5), gravity, no damping: E(t) - E(0) = W_drive + W_jumps,
  // with W_drive the work of the eliminated constraint forces (-s' F_c.(G_s q + p_s)). The
  // residual is the time-discretisation error of the trapezoidal rule and of the power
  // quadrature: it must fall by ~4 when the step is halved.
  const BeamSection sec = testBeamSection();
  const double L = 10, rhoA = sec.rho * sec.A;
  ModelSpec spec;
  spec.structure = testBeam2d(12);
  spec.structure_modes = 6;
  spec.vehicle = makePointMass(2, 0.5 * rhoA * L, Eigen::Vector3d::Zero());
  spec.wheels = {Wheel{0, 0}};
  spec.rails = {wholeBeamRail(spec.structure, 0, 1)};
  spec.gravity = Eigen::Vector3d(0, -9.81, 0);
  const ReducedModel model(spec);
  std::vector<double> residual;
  for (double dt : {4e-4, 2e-4, 1e-4}) {
    RunSpec run;
    run.motion = makeConstantSpeed(0.0, 20.0);
    run.integrator.rho_inf = 1.0;
    run.integrator.dt = dt;
    run.t_end = L / 20.0;
    run.output_dt = 4e-3;
    const RunResult res = simulate(model, run);
    BOOST_REQUIRE_MESSAGE(res.ok, res.message);
    residual.push_back(res.energy_balance_max);
    BOOST_TEST(res.velocity_jumps > 0);  // axial rows of G_s jump at every station
  }
  const double r1 = residual[0] / residual[1], r2 = residual[1] / residual[2];
  // Second order: ratio 4 per halving; [3, 5.5] allows the pre-asymptotic mix of modes.
  BOOST_TEST(r1 > 3.0);
  BOOST_TEST(r1 < 5.5);
  BOOST_TEST(r2 > 3.0);
  BOOST_TEST(r2 < 5.5);
  BOOST_TEST(residual[2] < 1e-3);
}

BOOST_AUTO_TEST_CASE(a_motion_breakpoint_on_a_step_boundary_keeps_the_balance_second_order) {
  // Trapezoidal profile starting at t = 0.05 s and ending its acceleration at t = 0.8 s: both
  // breakpoints fall ON the step grid (dt = 1e-3, 5e-4). The step that ends there must use
  // the left limit of s'' like one that ends at a breakpoint inside an output interval: it
  // once used the value after it (breakpoints were looked for in the open (ta, tb)), an
  // O(dt) error per breakpoint - energy residual 1.3e-3 then 6.6e-4 (first order).
  ModelSpec spec;
  spec.structure = makeBeam(2, 10.0, 10, testBeamSection(), MassKind::Consistent, BeamEnds::FreeFree);
  spec.structure_modes = 8;
  spec.vehicle = makePointMass(2, 340.0, Eigen::Vector3d(1.0, 0, 0));
  spec.wheels = {Wheel{0, 0}};
  spec.rails = {wholeBeamRail(spec.structure, 0, 0)};
  const ReducedModel model(spec);
  std::vector<double> residual;
  for (double dt : {1e-3, 5e-4}) {
    RunSpec run;
    run.motion = makeTrapezoidal(0.0, 7.0, 3.0, 4.0, 4.0, 0.05);
    run.integrator.rho_inf = 1.0;
    run.integrator.dt = dt;
    run.initial.kind = InitialState::Kind::Mode;
    run.initial.amplitude = 0.01;
    run.t_end = 3.2;
    run.output_dt = 0.01;
    const RunResult res = simulate(model, run);
    BOOST_REQUIRE_MESSAGE(res.ok, res.message);
    residual.push_back(res.energy_balance_max);
  }
  BOOST_TEST_MESSAGE("breakpoints on the grid: energy balance " << residual[0] << " / " << residual[1]);
  // Second order: ratio 4 per halving ([3, 5.5] as above); measured 7.6e-7 / 1.9e-7 = 4.06.
  BOOST_TEST(residual[0] / residual[1] > 3.0);
  BOOST_TEST(residual[0] / residual[1] < 5.5);
}

// Undamped, and with Rayleigh damping D1 = a M1 + b K1 on the structure: damping acts on the
// deformation, so the a M1 part does not touch the rigid-body modes (a free structure has no
// ground to push on) and the momentum is kept. An a M1 acting on the rigid-body modes too
// loses momentum at the rate a P_structure: a drift of 242.6 N s (scale 600 N s).
BOOST_DATA_TEST_CASE(free_free_structure_conserves_total_linear_momentum, boost::unit_test::data::make({false, true}),
                     damped) {
  // No external force: the contact and drive forces are internal, so the total linear
  // momentum of structure + vehicle is constant, however the vehicle accelerates (the
  // structure recoils). Trapezoidal accelerate-cruise-decelerate profile, adaptive RK.
  ModelSpec spec;
  spec.structure = makeBeam(2, 10.0, 10, testBeamSection(), MassKind::Consistent, BeamEnds::FreeFree);
  spec.structure_modes = 8;  // 3 rigid + 5 flexible
  spec.vehicle = makePointMass(2, 150.0, Eigen::Vector3d(1.0, 0, 0));
  spec.wheels = {Wheel{0, 0}};
  spec.rails = {wholeBeamRail(spec.structure, 0, 0)};
  if (damped) {
    spec.structure_damping.kind = DampingSpec::Kind::Rayleigh;
    spec.structure_damping.alpha = 0.5;  // [1/s]
    spec.structure_damping.beta = 1e-4;  // [s]
  }
  const ReducedModel model(spec);
  BOOST_TEST(model.structureModes().rigid == 3);
  RunSpec run;
  run.motion = makeTrapezoidal(0.0, 7.0, 4.0, 6.0, 6.0, 0.05);
  run.integrator.kind = IntegratorKind::RungeKutta;
  run.integrator.rtol = 1e-11;
  run.integrator.atol = 1e-13;
  run.integrator.dt = 1e-4;
  run.initial.kind = InitialState::Kind::Mode;
  run.initial.amplitude = 0.01;
  run.t_end = 2.6;
  run.output_dt = 5e-3;
  run.momentum = true;
  const RunResult res = simulate(model, run);
  BOOST_REQUIRE_MESSAGE(res.ok, res.message);
  BOOST_TEST(res.terms.k_beta);
  const int px = column(res, "P_x"), py = column(res, "P_y");
  const double scale = 150.0 * 4.0;  // vehicle mass x cruise speed [N s]
  double drift = 0;
  for (const Eigen::VectorXd& row : res.rows)
    drift = std::max({drift, std::abs(row(px) - res.rows[0](px)), std::abs(row(py) - res.rows[0](py))});
  // Exact for the continuous reduced model (rigid modes kept, constraint modes reproduce a
  // rigid translation of body 2); the integrator's local error 1e-11 over ~1e4 steps and
  // the switch-point updates (exact momentum projections) leave ~1e-7 of the scale.
  BOOST_TEST(drift < 1e-6 * scale, "momentum drift " << drift << " N s");
}

// A parked vehicle with Rayleigh damping D2 = a M2 on a pinned-pinned beam that vibrates in
// its first mode. The run at s' = 0 drops the motion terms; it must still integrate all of D0
// and agree with the same scene crawling at s' = 1e-13 m/s (whose motion terms are 1e-13
// relative, and whose travel over the run, 2e-13 m, moves nothing). A parked run without
// B^T Dcc B stops as "energy balance violated at t = 0.33 s ... unstable".
BOOST_AUTO_TEST_CASE(a_parked_damped_vehicle_is_damped_as_one_that_crawls) {
  std::vector<Eigen::VectorXd> rows[2];
  std::string status[2];
  for (int crawl : {0, 1}) {
    ModelSpec spec = pointMassOnBeam(10, 6, 2000.0, 5.0, 1.0, 1.0);
    spec.vehicle_damping.kind = DampingSpec::Kind::Rayleigh;
    spec.vehicle_damping.alpha = 2.0;  // [1/s]: D2 = 2 M2, the case
    const ReducedModel model(spec);
    RunSpec run;
    run.motion = makeConstantSpeed(0.0, crawl ? 1e-13 : 0.0);
    run.integrator.dt = 1e-3;
    run.initial.kind = InitialState::Kind::Mode;
    run.initial.amplitude = 0.01;
    run.t_end = 2.0;
    run.output_dt = 1e-2;
    run.probes = {Probe{Probe::Kind::StructureDof, 5, Uy, 0, 0, "mid"}};
    const RunResult r = simulate(model, run);
    status[crawl] = r.ok ? "ok" : r.message;
    BOOST_REQUIRE_MESSAGE(r.ok, (crawl ? "crawling: " : "parked: ") << r.message);
    rows[crawl] = r.rows;
  }
  BOOST_REQUIRE_EQUAL(rows[0].size(), rows[1].size());
  double diff = 0, peak = 0, late = 0;
  for (size_t i = 0; i < rows[0].size(); ++i) {
    diff = std::max(diff, std::abs(rows[0][i](3) - rows[1][i](3)));
    peak = std::max(peak, std::abs(rows[1][i](3)));
    if (rows[1][i](0) > 1.0) late = std::max(late, std::abs(rows[1][i](3)));
  }
  BOOST_TEST_MESSAGE("parked vs crawling: max |w_mid difference| " << diff << " m, peak " << peak << " m, late (t > 1 s) "
                                                                   << late << " m");
  // The two runs integrate the same equations to 1e-13 relative (the motion terms), with the
  // same steps: 1e-9 of the peak is round-off with margin.
  BOOST_TEST(diff < 1e-9 * peak);
}

// Mass-proportional damping of a rigid vehicle, D2 = a M2, acts on its velocity relative to
// the prescribed travel, not on the travel itself: crossing a straight beam at constant speed,
// the along-track wheel force is the same as without damping. (Acting on the travel, it would
// be the drag -a m v = -5000 N: no real damper pulls on the travel.) A straight
// pinned-pinned beam under vertical loads has no axial response in linear theory (the axial
// and bending DOFs are uncoupled in K and M), so F_x is zero to round-off in both runs:
// 1e-9 m g is far above round-off (1e-16 relative of forces of order m g) and far below that
// drag (5e3 N = 0.5 m g).
BOOST_AUTO_TEST_CASE(mass_proportional_vehicle_damping_does_not_drag_on_the_travel) {
  const double m = 1000, v = 10, a = 0.5, g = 9.81;
  double fx[2] = {0, 0}, fy_diff = 0, fy_max = 0;
  std::vector<Eigen::VectorXd> undamped;
  for (int damped : {0, 1}) {
    ModelSpec spec = pointMassOnBeam(20, 10, m, 0.0, 1.0, 1.0);
    spec.gravity = Eigen::Vector3d(0, -g, 0);
    if (damped) {
      spec.vehicle_damping.kind = DampingSpec::Kind::Rayleigh;
      spec.vehicle_damping.alpha = a;
    }
    const ReducedModel model(spec);
    RunSpec run = constantSpeedRun(v, 1e-3, 1.0);
    const RunResult r = simulate(model, run);
    BOOST_REQUIRE_MESSAGE(r.ok, r.message);
    BOOST_TEST(!r.terms.k_alpha_tilde);
    const int cx = column(r, "F_w0_x"), cy = column(r, "F_w0_y");
    for (size_t i = 0; i < r.rows.size(); ++i) {
      fx[damped] = std::max(fx[damped], std::abs(r.rows[i](cx)));
      fy_max = std::max(fy_max, std::abs(r.rows[i](cy)));
      if (damped) fy_diff = std::max(fy_diff, std::abs(r.rows[i](cy) - undamped[i](cy)));
    }
    if (!damped) undamped = r.rows;
  }
  BOOST_TEST_MESSAGE("max |F_x|: undamped " << fx[0] << " N, damped " << fx[1] << " N (old drag a m v = " << a * m * v
                                            << " N); vertical force changed by " << fy_diff << " N of " << fy_max);
  BOOST_TEST(fx[0] < 1e-9 * m * g);
  BOOST_TEST(fx[1] < 1e-9 * m * g);
  // The damping does act on the vertical motion relative to the travel (the wheel follows
  // the deflecting beam): the vertical force changes, so the damping is not simply off.
  BOOST_TEST(fy_diff > 1e-6 * m * g);
}

BOOST_AUTO_TEST_CASE(a_wheel_leaving_all_track_stops_the_run_with_its_name_and_time) {
  ModelSpec spec = pointMassOnBeam(4, 4, 10.0, 9.0, 0, 0.5);
  const ReducedModel model(spec);
  RunSpec run = constantSpeedRun(5.0, 1e-3, 1.0);
  const RunResult res = simulate(model, run);
  BOOST_TEST(!res.ok);
  BOOST_TEST(res.message.find("wheel 0") != std::string::npos);
  BOOST_TEST(res.message.find("beyond all track") != std::string::npos);
  // Rows up to the failure only: the wheel reaches 10.5 m at t = 0.3 s.
  BOOST_TEST(!res.rows.empty());
  BOOST_TEST(res.rows.back()(0) <= 0.3 + 1e-9);
}

BOOST_AUTO_TEST_CASE(explicit_runge_kutta_is_refused_when_its_stable_step_is_tiny) {
  // 60 structure modes of an 80-element beam: omega_max = 2.7e4 rad/s (axial and high
  // bending modes), so rkf45 needs steps below 2.8 / 2.7e4 = 1e-4 s: ~1e4 steps per simulated
  // second. With a limit of 1e3 steps the run is refused up front, limit and mode named.
  ModelSpec spec = pointMassOnBeam(80, 60, 50.0, 1.0, 0, 0);
  const ReducedModel model(spec);
  RunSpec run;
  run.motion = makeConstantSpeed(0.0, 5.0);
  run.integrator.kind = IntegratorKind::RungeKutta;
  run.t_end = 1.0;
  run.explicit_step_limit = 1e3;
  try {
    simulate(model, run);
    BOOST_FAIL("explicit RK was not refused");
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    BOOST_TEST(m.find("stability limit") != std::string::npos);
    BOOST_TEST(m.find("generalized_alpha") != std::string::npos);
  }
  // The unconditionally stable generalized-alpha runs the same scene at a step chosen for
  // the low modes (1e-3 s >> 2.8 / omega_max) without trouble.
  run.integrator.kind = IntegratorKind::GeneralizedAlpha;
  run.integrator.dt = 1e-3;
  run.t_end = 0.5;
  const RunResult ok = simulate(model, run);
  BOOST_TEST(ok.ok, ok.message);
}

// Central differences (Newmark beta = 0, gamma = 1/2) are stable only for omega dt < 2.
// With 20 modes of a 40-element beam (omega_max ~ 1e4 rad/s) and dt = 1e-3 the solution
// grows without bound.
namespace {
ModelSpec unstableNewmarkModel() {
  ModelSpec spec = pointMassOnBeam(40, 20, 50.0, 1.0, 0, 0);
  spec.gravity = Eigen::Vector3d(0, -9.81, 0);
  return spec;
}
RunSpec unstableNewmarkRun() {
  RunSpec run;
  run.motion = makeConstantSpeed(0.0, 5.0);
  run.integrator.kind = IntegratorKind::Newmark;
  run.integrator.beta = 0.0;
  run.integrator.gamma = 0.5;
  run.integrator.dt = 1e-3;
  run.t_end = 1.5;
  return run;
}
}  // namespace

BOOST_AUTO_TEST_CASE(an_unstable_explicit_newmark_step_stops_the_run_with_the_cause) {
  // The run must stop (growth bound or non-finite state), not finish.
  const ReducedModel model(unstableNewmarkModel());
  const RunSpec run = unstableNewmarkRun();
  const RunResult res = simulate(model, run);
  BOOST_TEST(!res.ok);
  BOOST_TEST((res.message.find("energy balance violated") != std::string::npos ||
              res.message.find("non-finite") != std::string::npos),
             res.message);
  BOOST_TEST(res.rows.back()(0) < 1.5);  // stopped early, rows up to the last good output
  for (const Eigen::VectorXd& row : res.rows) BOOST_TEST(row.allFinite());
}

BOOST_AUTO_TEST_CASE(the_growth_stop_does_not_depend_on_writing_the_energy_columns) {
  // The same unstable run as above with and without the energy columns: it must stop at the
  // same output row with the same cause. (Before this was checked, "energy": false disabled
  // the growth bound and an exponentially growing run was reported complete once its numbers
  // stayed finite: found on example 2 with all 126 truss modes.)
  const ReducedModel model(unstableNewmarkModel());
  RunSpec run = unstableNewmarkRun();
  run.energy = true;
  const RunResult with = simulate(model, run);
  run.energy = false;
  const RunResult without = simulate(model, run);
  BOOST_TEST(!with.ok);
  BOOST_TEST(!without.ok);
  BOOST_TEST(without.message.find("energy balance violated") != std::string::npos, without.message);
  BOOST_TEST(without.rows.size() == with.rows.size());
}

// A velocity-update note only when the jump matters. A 100 kg mass starts 1 m before a beam at rest
// with no self weight (gravity on the vehicle only): the beam is flat where the wheel enters, so
// the update there is round-off (|delta eta'| of order 1e-19, which gets no note); it leaves a
// vibrating beam, where the update is physical (the wheel's vertical velocity s' w_x jumps to 0 on
// the rigid exit track) and is noted.
BOOST_AUTO_TEST_CASE(velocity_update_notes_only_when_the_jump_matters) {
  ModelSpec spec = pointMassOnBeam(20, 8, 100.0, -1.0, 2.0, 2.0);
  spec.gravity = Eigen::Vector3d(0, -9.81, 0);
  spec.structure_gravity = false;
  const ReducedModel model(spec);
  RunSpec run;
  run.motion = makeConstantSpeed(0.0, 10.0);
  run.integrator.dt = 1e-4;
  run.t_end = 1.15;  // the wheel leaves at t = 1.1 s
  const RunResult res = simulate(model, run);
  BOOST_REQUIRE_MESSAGE(res.ok, res.message);
  // The run's one note on the updates where wheels enter or leave counts the leaving only.
  bool leaving_only = false;
  for (const std::string& n : res.notes) {
    BOOST_TEST_MESSAGE("note: " << n);
    leaving_only = leaving_only || n.find("enter or leave the structure (0 entering, 1 leaving)") != std::string::npos;
  }
  BOOST_TEST(leaving_only);
}

// A wheel-force column says when its wheel is off the structure. The mass
// starts 1 m before the beam (10 m/s: on it for 0.1 s < t < 1.1 s): on_w0 is 0 on the
// approach, 1 on the beam, 0 on the exit track, and F_w0_y there is its weight on the rigid
// track (m g = 981 N: no dynamics on the rigid track), which the 0 in on_w0 tells apart.
BOOST_AUTO_TEST_CASE(wheel_columns_say_when_a_wheel_is_off_the_structure) {
  ModelSpec spec = pointMassOnBeam(20, 8, 100.0, -1.0, 2.0, 2.0);
  spec.gravity = Eigen::Vector3d(0, -9.81, 0);
  const ReducedModel model(spec);
  RunSpec run = constantSpeedRun(10.0, 1e-3, 1.2);
  const RunResult res = simulate(model, run);
  BOOST_REQUIRE_MESSAGE(res.ok, res.message);
  const int on = column(res, "on_w0"), fy = column(res, "F_w0_y");
  for (const Eigen::VectorXd& row : res.rows) {
    const double t = row(0);
    BOOST_TEST_INFO("t = " << t);
    if (t < 0.1 - 1e-9 || t > 1.1 + 1e-9) {
      BOOST_TEST(row(on) == 0.0);
      BOOST_TEST(std::abs(row(fy)) == 981.0, boost::test_tools::tolerance(1e-9));
    } else if (t > 0.1 + 1e-9 && t < 1.1 - 1e-9) {
      BOOST_TEST(row(on) == 1.0);
    }
  }
}


// A vehicle parked in static equilibrium (s' = 0 throughout, initial "static") on the 3D
// transporter's truss: nothing moves, so the energy E = T + V stays E0 up to round-off and
// every work term is zero. The growth stop compared the residual with half the energy scale
// max(|E - E0|, |W|, T) and with 1/2 m v_max^2 = 0, both themselves round-off, and stopped the
// run: "energy balance violated at t = 0.04 s (step 20): residual 2.84217e-14 J against an
// energy scale of 2.84217e-14 J" (found by the contact-offset helper). The residual of a run
// that stands still must be compared with the round-off of E itself.
BOOST_AUTO_TEST_CASE(a_vehicle_parked_in_static_equilibrium_is_not_stopped_by_round_off) {
  std::ifstream in(std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/transporter3d.json");
  nlohmann::json j = nlohmann::json::parse(in);
  j["motion"] = {{"type", "constant_speed"}, {"speed", 0.0}, {"s0", 10.4}};
  j["time"] = {{"start", 0.0}, {"end", 0.1}};
  const Scene scene = parseScene(j.dump(), std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/parked.json");
  const ReducedModel model(scene.model);
  const RunResult r = simulate(model, scene.run);
  BOOST_TEST_MESSAGE("parked: " << r.message << ", energy balance " << r.energy_balance_max);
  BOOST_TEST(r.ok);
  BOOST_REQUIRE(!r.rows.empty());
  BOOST_TEST(r.rows.back()(0) == 0.1);
}
