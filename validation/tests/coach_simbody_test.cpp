// The planar 10-DOF coach (vehicle type "rail_vehicle") crossing a flexible beam against the
// Simbody full-order model of the harness: the coach is written again for Simbody from the
// hand-written equations of tests/common/coach_equations.hpp (one slider per DOF: car-body and
// bogie bounce and pitch, the four wheelsets; the primary and secondary springs and dampers as
// the model's Force::Custom, -K z - D z'), the wheelsets held on the rail by Lagrange
// multipliers, Eq. (1). The two sides share only the beam's FE model and the coach's numbers:
// flextrack builds its coach from the scene (railway/coach.cpp), reduces both bodies (Eqs. (12),
// (15)) and integrates with generalized-alpha; Simbody integrates the unreduced system with
// Runge-Kutta-Merson. Car-body bounce and pitch accelerations, the four wheel forces and the
// midspan deflection are compared over the whole crossing (entry and exit over the supports
// included, with their plastic velocity updates), with every mode kept and with a few.
#define BOOST_TEST_MODULE coach_simbody
#include <boost/test/unit_test.hpp>

#include "simbody/full_order.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/coach_equations.hpp"
#include "common/run_columns.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;
using namespace flextrack::validation;

namespace {

// Car-body centre at s = 0: the front wheel 1.13 m before the beam. The wheels enter at
// t = 0.028, 0.091, 0.466, 0.528 s and leave 0.75 s later, none on an output time (0.005 s).
constexpr double kOffset = -11.13, kSpeed = 40.0, kOutputDt = 5e-3;
constexpr int kSamples = 260;  // to 1.3 s: the last wheel leaves at 1.278 s
constexpr int kMidNode = 5;  // x = 15 m of the 10 elements of 3 m

/// The scene; contact_stiffness > 0: a linearised Hertz spring under every wheelset.
nlohmann::json coachScene(const CoachSpec& c, double contact_stiffness = 0) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "structure": {"type": "beam", "length": 30.0, "elements": 10, "E": 2.1e11, "A": 0.1,
                  "I": 0.05, "mass_per_length": 5000.0, "damping": {"modal_ratio": 0.02}},
    "motion": {"type": "constant_speed", "speed": 40.0},
    "loads": {"gravity": [0.0, -9.81]},
    "initial": {"type": "static"},
    "integrator": {"type": "generalized_alpha", "rho_inf": 0.9, "dt": 5e-4},
    "time": {"end": 1.3},
    "output": {"energy": false, "wheel_forces": true, "probes": [
      {"label": "mid", "rail": 0, "fraction": 0.5},
      {"label": "cb_y", "body": "vehicle", "part": "car_body", "component": "Uy", "quantity": "acceleration"},
      {"label": "cb_rz", "body": "vehicle", "part": "car_body", "component": "Rz", "quantity": "acceleration"}]}
  })");
  j["vehicle"] = {{"type", "rail_vehicle"},
                  {"offset", kOffset},
                  {"car_body", {{"mass", c.car_body_mass}, {"pitch_inertia", c.car_body_pitch_inertia}}},
                  {"bogie", {{"mass", c.bogie_mass}, {"pitch_inertia", c.bogie_pitch_inertia}}},
                  {"wheelset", {{"mass", c.wheelset_mass}}},
                  {"primary", {{"stiffness", c.primary_stiffness}, {"damping", c.primary_damping}}},
                  {"secondary", {{"stiffness", c.secondary_stiffness}, {"damping", c.secondary_damping}}},
                  {"bogie_distance", c.bogie_distance},
                  {"axle_distance", c.axle_distance}};
  if (contact_stiffness > 0) j["vehicle"]["contact_stiffness"] = contact_stiffness;
  return j;
}

/// The coach for Simbody from the hand-written matrices: nodes car body, front bogie, rear
/// bogie, wheelsets 1..4 front to rear, at their rail coordinates (s = 0) on the running line.
/// DOFs 0..9 in the order of coachMatrices (y_c, theta_c, y_b1, theta_b1, y_b2, theta_b2,
/// w_1..w_4), then the wheelsets' Ux (10..13: their mass m_w, held along the rail as in the
/// library's coach, whose contact points have every translation).
/// With a contact stiffness k_H: nodes 7..10 are the contact points under the wheelsets (Ux
/// 10..13, Uy 14..17), each joined to its wheelset's w_k by k_H; the wheelsets keep only their
/// bounce. Simbody's sliders need a mass: the contact points get 1e-8 m_w, whose only effect
/// (they move with the rail: both components held) is an inertia force ~2e-5 kg x the rail's
/// acceleration in the wheel force, below 1e-7 of the wheel load.
FeModel simbodyCoach(const CoachSpec& c, double contact_stiffness = 0) {
  const double a = c.bogie_distance / 2, b = c.axle_distance / 2;
  const bool spring = contact_stiffness > 0;
  const testing::CoachMatrices m = testing::coachMatrices(c);
  FeModel v;
  v.dim = 2;
  v.name = "10-DOF coach (hand-written)";
  const double x[7] = {kOffset, kOffset + a, kOffset - a, kOffset + a + b, kOffset + a - b, kOffset - a + b, kOffset - a - b};
  const int nodes = spring ? 11 : 7, n = spring ? 18 : 14;
  v.nodes = Eigen::MatrixX3d::Zero(nodes, 3);
  v.dof = Eigen::Matrix<int, Eigen::Dynamic, 6>::Constant(nodes, 6, -1);
  for (int k = 0; k < nodes; ++k) v.nodes(k, 0) = x[k < 7 ? k : k - 4];
  for (int k = 0; k < 3; ++k) {
    v.dof(k, Uy) = 2 * k;
    v.dof(k, Rz) = 2 * k + 1;
  }
  for (int w = 0; w < 4; ++w) {
    v.dof(3 + w, Uy) = 6 + w;
    if (spring) {
      v.dof(7 + w, Ux) = 10 + w;
      v.dof(7 + w, Uy) = 14 + w;
    } else {
      v.dof(3 + w, Ux) = 10 + w;
    }
  }
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n), K = M, D = M;
  M.topLeftCorner(10, 10) = m.M;
  K.topLeftCorner(10, 10) = m.K;
  D.topLeftCorner(10, 10) = m.C;
  for (int w = 0; w < 4; ++w) {
    M(10 + w, 10 + w) = spring ? 1e-8 * c.wheelset_mass : c.wheelset_mass;
    if (!spring) continue;
    M(14 + w, 14 + w) = 1e-8 * c.wheelset_mass;
    K(6 + w, 6 + w) += contact_stiffness;
    K(14 + w, 14 + w) += contact_stiffness;
    K(6 + w, 14 + w) -= contact_stiffness;
    K(14 + w, 6 + w) -= contact_stiffness;
  }
  v.M = M.sparseView();
  v.K = K.sparseView();
  v.D = Eigen::SparseMatrix<double>(D.sparseView());
  return v;
}

/// The Simbody run of the scene's crossing from the static equilibrium at t = 0 (the beam under
/// its weight, the coach's suspension compressed on the rigid approach track).
FullOrderResult runSimbody(const Scene& scene, const CoachSpec& c, double accuracy, double contact_stiffness = 0,
                           int samples = kSamples) {
  FullOrderScene f;
  f.structure = scene.model.structure;
  f.vehicle = simbodyCoach(c, contact_stiffness);
  const int first_wheel = contact_stiffness > 0 ? 7 : 3;
  for (int w = 0; w < 4; ++w) {
    f.wheel_nodes.push_back(first_wheel + w);
    FullOrderRail r;
    r.elements = scene.model.rails[0].elements;
    r.offset = f.vehicle.nodes(first_wheel + w, 0);
    f.rails.push_back(r);
  }
  f.s = [](double t) { return kSpeed * t; };
  f.s_dot = [](double) { return kSpeed; };
  f.s_ddot = [](double) { return 0.0; };
  f.gravity = Eigen::Vector3d(0, -9.81, 0);
  f.structure_damping.kind = FullOrderDamping::Kind::Modal;
  f.structure_damping.zeta = 0.02;
  f.vehicle_damping.kind = FullOrderDamping::Kind::Explicit;
  // Static start: Newton on Simbody's own residuals to |u-dot| < 1e-9 m/s^2.
  const FullOrderStatic st = solveStaticFullOrder(f, 0.0, 1e-9);
  f.structure_q0 = st.structure_q;
  f.vehicle_q0 = st.vehicle_q;
  FullOrderOptions o;
  o.integrator = "rkm";
  o.accuracy = accuracy;
  for (int i = 0; i <= samples; ++i) o.output_times.push_back(i * kOutputDt);
  o.probes = {f.structure.dof(kMidNode, Uy)};
  o.vehicle_probes = {0, 1};
  const FullOrderResult r = runFullOrder(f, o);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  BOOST_REQUIRE(r.times.size() == samples + 1);
  BOOST_TEST_MESSAGE("Simbody (rkm " << accuracy << "): " << r.num_coordinates << " coordinates, "
                                     << r.num_constraints << " multipliers, " << r.steps << " steps, "
                                     << r.events.size() << " velocity jumps, " << r.cpu_seconds << " s CPU");
  return r;
}

/// flextrack's crossing with m1 structure modes (-1: all) and every coach mode.
RunResult runFlextrack(const Scene& scene, int m1, double dt, int samples = kSamples) {
  ModelSpec spec = scene.model;
  spec.structure_modes = m1 < 0 ? spec.structure.numDofs() : m1;
  spec.vehicle_modes = spec.vehicle.numDofs() - 2 * static_cast<int>(spec.wheels.size());
  const ReducedModel model(spec);
  RunSpec run = scene.run;
  run.integrator.kind = IntegratorKind::GeneralizedAlpha;
  run.integrator.rho_inf = 0.9;
  run.integrator.dt = dt;
  run.t_end = samples * kOutputDt;
  run.output_dt = kOutputDt;
  RunResult r = simulate(model, run);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  BOOST_REQUIRE(r.rows.size() == static_cast<size_t>(samples + 1));
  return r;
}

/// One compared quantity: flextrack's column, Simbody's value at sample i, and whether sample i
/// counts (wheel forces: while the wheel is on the beam; Simbody reports 0 off it).
struct Quantity {
  std::string column;
  std::function<double(int)> reference;
  std::string on_column;  ///< "" = every sample
};

struct Difference {
  double diff = 0, peak = 0, estimate = 0;
};

/// max |flextrack - Simbody| over the counted samples, the peak |flextrack| there and
/// flextrack's own error estimate from the run at half the step (a: dt, b: dt/2; second order:
/// |x(dt) - x(dt/2)| / 3).
Difference compare(const RunResult& a, const RunResult& b, const Quantity& q) {
  const int c = column(b, q.column), on = q.on_column.empty() ? -1 : column(b, q.on_column);
  Difference d;
  for (std::size_t i = 0; i < b.rows.size(); ++i) {
    if (on >= 0 && b.rows[i](on) != 1.0) continue;
    d.peak = std::max(d.peak, std::abs(b.rows[i](c)));
    d.diff = std::max(d.diff, std::abs(b.rows[i](c) - q.reference(i)));
    d.estimate = std::max(d.estimate, std::abs(a.rows[i](c) - b.rows[i](c)) / 3);
  }
  return d;
}

std::vector<Quantity> quantities(const FullOrderResult& s) {
  std::vector<Quantity> qs = {
      {"mid [m]", [&s](int i) { return s.probes(i, 0); }, ""},
      {"cb_y [m/s^2]", [&s](int i) { return s.vehicle_probe_accelerations(i, 0); }, ""},
      {"cb_rz [rad/s^2]", [&s](int i) { return s.vehicle_probe_accelerations(i, 1); }, ""},
  };
  for (int w = 0; w < 4; ++w) {
    const std::string k = std::to_string(w);
    qs.push_back({"F_w" + k + "_y [N]", [&s, w](int i) { return s.contact_forces[w](i, 1); }, "on_w" + k + " [-]"});
  }
  return qs;
}

/// The Simbody crossing at accuracy 1e-9, run once for the test cases (16 s of CPU).
const FullOrderResult& simbodyReference() {
  static const FullOrderResult r = [] {
    const CoachSpec c = testing::exampleCoach();
    return runSimbody(parseScene(coachScene(c).dump(), "coach_simbody.json"), c, 1e-9);
  }();
  return r;
}

}  // namespace

// Every mode of both bodies: the reduced model is the full-order one (Eqs. (12)-(15) with the
// complete bases), so the two differ by their integrators' errors alone. Tolerance per
// quantity: 3 times flextrack's step-halving error estimate (the pre-asymptotic mix of modes:
// generalized-alpha damps the beam's top modes, which neither step resolves, differently at the
// two steps) plus 1e-6 of the peak for Simbody (rkm at accuracy 1e-9 per step, over ~1.5e4 steps
// of a lightly damped system: the allowance rolling_simbody_test uses for the same setting).
BOOST_AUTO_TEST_CASE(all_modes_coach_matches_the_simbody_full_order_model) {
  const Scene scene = parseScene(coachScene(testing::exampleCoach()).dump(), "coach_simbody.json");
  const FullOrderResult& s = simbodyReference();
  BOOST_TEST(s.num_constraints == 8);  // 4 wheels x (Ux, Uy) on the planar rail
  const RunResult a = runFlextrack(scene, -1, 5e-4), b = runFlextrack(scene, -1, 2.5e-4);
  for (const Quantity& q : quantities(s)) {
    const Difference d = compare(a, b, q);
    BOOST_TEST_MESSAGE(q.column << ": flextrack - Simbody " << d.diff << " of peak " << d.peak
                                << " (" << d.diff / d.peak << "), flextrack's error estimate " << d.estimate);
    BOOST_TEST(d.peak > 0);
    BOOST_TEST(d.diff <= 3 * d.estimate + 1e-6 * d.peak, q.column << ": " << d.diff << " > " << 3 * d.estimate + 1e-6 * d.peak);
  }
}

// A few structure modes (every coach mode): the reduced model's own error, against the same
// reference. The omitted modes (omega_i beyond the kept ones) respond to the wheel loads nearly
// quasi-statically, so the midspan deflection misses about their static share: the largest over
// the load's node j of |(K^-1 - sum_{i <= m1} phi_i phi_i^T / omega_i^2) e_j| at midspan, relative
// to the midspan deflection under a midspan load. Twice that share of the peak is allowed (the
// dynamic amplification of the lowest omitted modes: the axles pass at up to 100 rad/s, the
// third bending mode is at 143 rad/s). The car-body acceleration has no such simple bound: it
// must converge, 12 modes at least 10 times closer to the full-order model than 1 mode.
BOOST_AUTO_TEST_CASE(few_modes_coach_against_the_simbody_full_order_model) {
  const Scene scene = parseScene(coachScene(testing::exampleCoach()).dump(), "coach_simbody.json");
  const FullOrderResult& s = simbodyReference();
  const FeModel& beam = scene.model.structure;
  const Eigen::MatrixXd K(beam.K), M(beam.M);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modes(K, M);
  const Eigen::MatrixXd flexibility = K.inverse();
  const int mid = beam.dof(kMidNode, Uy);
  auto staticShare = [&](int m1) {
    Eigen::MatrixXd residual = flexibility;
    for (int i = 0; i < m1; ++i)
      residual -= modes.eigenvectors().col(i) * modes.eigenvectors().col(i).transpose() / modes.eigenvalues()(i);
    double worst = 0;
    for (int node = 1; node < beam.numNodes() - 1; ++node)
      worst = std::max(worst, std::abs(residual(mid, beam.dof(node, Uy))));
    return worst / flexibility(mid, mid);
  };
  std::vector<double> cb_error;
  for (int m1 : {1, 2, 4, 8, 12}) {
    const RunResult a = runFlextrack(scene, m1, 5e-4), b = runFlextrack(scene, m1, 2.5e-4);
    for (const Quantity& q : quantities(s)) {
      const Difference d = compare(a, b, q);
      BOOST_TEST_MESSAGE("m1 " << m1 << ", " << q.column << ": flextrack - Simbody " << d.diff << " of peak " << d.peak
                               << " (" << d.diff / d.peak << "), flextrack's error estimate " << d.estimate);
      if (q.column == "mid [m]") {
        BOOST_TEST_MESSAGE("m1 " << m1 << ": static share of the omitted modes " << staticShare(m1));
        BOOST_TEST(d.diff <= 2 * staticShare(m1) * d.peak, "m1 " << m1 << ": " << d.diff / d.peak);
      }
      if (q.column == "cb_y [m/s^2]") cb_error.push_back(d.diff);
    }
  }
  BOOST_TEST(cb_error.back() < cb_error.front() / 10);
}

// Contact springs (a linearised Hertz spring of 1.5e9 N/m under every wheelset, the wheelset
// bouncing on it at 920 rad/s): every mode, to 0.65 s (every wheel on the beam from 0.528 s),
// the tolerance of the rigid-contact case above (the contact points' slider mass adds < 1e-7
// of the wheel load). The wheel forces peak at 2.7-3.5 times the static load: the plastic
// impact of the contact point at the entry kink now loads the contact spring, which rings.
BOOST_AUTO_TEST_CASE(coach_on_contact_springs_matches_the_simbody_full_order_model) {
  const CoachSpec c = testing::exampleCoach();
  const double k_H = 1.5e9;
  const int samples = 130;
  const Scene scene = parseScene(coachScene(c, k_H).dump(), "coach_simbody.json");
  const FullOrderResult s = runSimbody(scene, c, 1e-9, k_H, samples);
  BOOST_TEST(s.num_constraints == 8);
  // Steps of 0.1 and 0.05 ms: the wheelset on its spring (920 rad/s) at omega dt <= 0.09 (at
  // 0.5 ms the entry impacts' ringing leaves 5-14 % of the peak wheel force to the integrator).
  const RunResult a = runFlextrack(scene, -1, 1e-4, samples), b = runFlextrack(scene, -1, 5e-5, samples);
  for (const Quantity& q : quantities(s)) {
    const Difference d = compare(a, b, q);
    BOOST_TEST_MESSAGE("contact springs, " << q.column << ": flextrack - Simbody " << d.diff << " of peak " << d.peak
                                           << " (" << d.diff / d.peak << "), flextrack's error estimate " << d.estimate);
    BOOST_TEST(d.peak > 0);
    BOOST_TEST(d.diff <= 3 * d.estimate + 1e-6 * d.peak, q.column << ": " << d.diff << " > " << 3 * d.estimate + 1e-6 * d.peak);
  }
}
