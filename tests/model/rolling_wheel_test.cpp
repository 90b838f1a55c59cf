// Wheels that roll along the rail: per-wheel constrained components
// (Wheel::constrained). A component left free is an internal DOF of the vehicle in the
// boundary-retained reduction (Eqs. 23-25); the contact constrains only the others
// (docs/theory.md, "Wheels that roll along the rail").
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <random>
#include <string>

#include "common/core_fixtures.hpp"
#include "common/fixtures.hpp"
#include "common/full_model.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "flextrack/algorithm/evaluate.hpp"
#include "flextrack/algorithm/velocity_jump.hpp"

using namespace flextrack;

namespace {

// An axial bar of stiffness k between the translations of nodes a and b of a vehicle.
void addBar(FeModel& v, int a, int b, double k) {
  const int dim = v.dim;
  const Eigen::Vector3d d = (v.nodes.row(b) - v.nodes.row(a)).transpose();
  const Eigen::VectorXd e = (d / d.norm()).head(dim);
  Eigen::MatrixXd K = Eigen::MatrixXd(v.K);
  for (int i = 0; i < dim; ++i)
    for (int j = 0; j < dim; ++j) {
      const double kij = k * e(i) * e(j);
      K(v.dof(a, i), v.dof(a, j)) += kij;
      K(v.dof(b, i), v.dof(b, j)) += kij;
      K(v.dof(a, i), v.dof(b, j)) -= kij;
      K(v.dof(b, i), v.dof(a, j)) -= kij;
    }
  v.K = K.sparseView();
}

// The scenes of reduced_model_test (pinned beam in 2D, free-free box truss in 3D, spring
// vehicles, Rayleigh damping on both bodies so that K_alpha acts), with bars between the wheels
// so that the vehicle holds a wheel left free along the track (a triangle in 2D, a tetrahedron
// in 3D). 2D: wheel 1 rolls (constrains y only). 3D: wheel 1 rolls (y, z), wheel 2 constrains
// only z (free along the track and laterally); wheel 0 is the driven one.
ModelSpec rollingSpec(int dim, bool all_modes, int m1 = 0) {
  ModelSpec spec = testing::fullModelScene(dim);
  if (dim == 2) {
    addBar(spec.vehicle, 0, 1, 6e5);
    spec.wheels[1].constrained = {false, true, true};
  } else {
    addBar(spec.vehicle, 0, 1, 3e5);
    addBar(spec.vehicle, 1, 2, 3e5);
    addBar(spec.vehicle, 0, 2, 3e5);
    spec.wheels[1].constrained = {false, true, true};
    spec.wheels[2].constrained = {false, false, true};
  }
  int constrained = 0;
  for (const Wheel& w : spec.wheels)
    for (int c = 0; c < dim; ++c) constrained += w.constrained[c];
  spec.structure_modes = all_modes ? spec.structure.numDofs() : m1;
  spec.vehicle_modes = all_modes ? spec.vehicle.numDofs() - constrained : 0;
  testing::setRayleighDamping(spec);
  return spec;
}

}  // namespace

// (c) With all modes of both bodies the reduced model with the reduced constraint set equals
// the full Lagrange-multiplier model whose constraint rows are only the constrained components
// (tests/common/full_model.cpp: a free component is one more internal DOF q2i there). Tolerance
// as reduced_model_test: both sides solve systems with cond(M) ~ 1e4 and mix O(1e3) stiffness
// terms; 1e-8 of the largest acceleration (force) is ~1e4 eps (force scale / mass scale) with
// margin. The reduced model's contact force at a free component is 0 exactly: its columns of
// phi~2 are zero, so every block that forms F_c has zero rows there (0 times finite values).
BOOST_AUTO_TEST_CASE(all_modes_reduced_model_with_rolling_wheels_equals_full_model) {
  std::mt19937 rng(21);
  for (int dim : {2, 3}) {
    const ModelSpec spec = rollingSpec(dim, true);
    const ReducedModel model(spec);
    BOOST_TEST(!model.contact().allConstrained());
    // The free components are internal: n_2i = n_2 - (constrained components).
    const int free = dim == 2 ? 1 : 3;
    BOOST_TEST(static_cast<int>(model.vehicleReduction().i.size()) ==
               spec.vehicle.numDofs() - (dim * static_cast<int>(spec.wheels.size()) - free));
    Workspace ws(model);
    // The full model is Eq. (62)'s constrained linear model: a free structure's s''K_rot
    // (second order in its rotation, docs/theory.md "Free structures") is not in it.
    ws.terms.free_rotation = false;
    for (double s : {-0.2, 0.35, 1.0, 2.2}) {
      const auto c = testing::compareWithFull(spec, model, ws, s, 3.0, -1.5, rng);
      BOOST_TEST_MESSAGE("dim " << dim << ", s = " << s << ": accelerations " << c.acc << ", forces " << c.force
                                << ", free-component force " << c.free_force);
      BOOST_TEST(c.acc < 1e-8);
      BOOST_TEST(c.force < 1e-8);
      BOOST_TEST(c.free_force == 0.0);
    }
  }
}

// The same reduced constraint set with the wheels' free components constrained is a different
// system: the comparison above can fail. Here the all-constrained model of the same vehicle
// differs from its rolling version in the accelerations of the structure by far more than
// the tolerance (the along-track forces at the rolling wheels are gone).
BOOST_AUTO_TEST_CASE(constraining_the_rolling_wheels_changes_the_dynamics) {
  for (int dim : {2, 3}) {
    ModelSpec rolling = rollingSpec(dim, false, 8), held = rolling;
    for (Wheel& w : held.wheels) w.constrained = {true, true, true};
    const ReducedModel a(rolling), b(held);
    Workspace wa(a), wb(b);
    evaluate(a, wa, 1.0, 3.0, -1.5, 0.0, Side::kAhead);
    evaluate(b, wb, 1.0, 3.0, -1.5, 0.0, Side::kAhead);
    // At rest (eta = 0) the structure's accelerations M0^-1 F differ through the drive reaction
    // s'' Mcc p_s carried by different wheels.
    const Eigen::VectorXd xa = wa.M0.ldlt().solve(wa.F).head(8), xb = wb.M0.ldlt().solve(wb.F).head(8);
    BOOST_TEST_MESSAGE("dim " << dim << ": structure accelerations differ by " << (xa - xb).norm() / xb.norm());
    BOOST_TEST((xa - xb).norm() > 1e-6 * xb.norm());
  }
}

// (b) The plastic velocity update at a node where only a wheel that rolls crosses: the axial rows
// of G_s jump there (linear axial interpolation), but the wheel's along-track velocity is an
// internal vehicle DOF, not tied to the rail's strain, so there is nothing to update. The same
// wheel constrained along the track dissipates `loss_held` > 0 there; rolling, the loss and |delta
// eta'| are round-off: the bending rows of G_s agree on both sides of a node to ~eps / l (Hermite
// is C1), so delta eta' ~ eps relative to the update of the constrained wheel and the loss
// (quadratic in it) ~ eps^2: bounds 1e-12 and 1e-20.
BOOST_AUTO_TEST_CASE(a_rolling_wheel_crossing_a_node_needs_no_velocity_update) {
  std::mt19937 rng(3);
  std::normal_distribution<double> nd;
  ModelSpec rolling = rollingSpec(2, true);
  // Wheel 0 (at x = 1.3) crosses node 2 of the 1 m elements at s = 0.7: let it roll and drive
  // through wheel 1.
  rolling.wheels[0].constrained = {false, true, true};
  rolling.wheels[1].constrained = {true, true, true};
  ModelSpec held = rolling;
  held.wheels[0].constrained = {true, true, true};
  held.vehicle_modes = held.vehicle.numDofs() - 4;
  const double s = 0.7, sd = 4.0;
  double loss[2], jump[2];
  for (int k = 0; k < 2; ++k) {
    const ReducedModel model(k == 0 ? held : rolling);
    Workspace before(model), after(model);
    evaluate(model, before, s, sd, 0.0, 0.0, Side::kBehind);
    evaluate(model, after, s, sd, 0.0, 0.0, Side::kAhead);
    const int n = model.size();
    rng.seed(3);
    Eigen::VectorXd eta(model.m1() + 10), eta_d(model.m1() + 10);
    for (int i = 0; i < eta.size(); ++i) {
      eta(i) = 1e-3 * nd(rng);
      eta_d(i) = 1e-2 * nd(rng);
    }
    eta.conservativeResize(n);  // the same structure state in both models
    eta_d.conservativeResize(n);
    const Eigen::VectorXd eta_d0 = eta_d;
    loss[k] = velocityJump(model, before, after, sd, eta, eta_d);
    jump[k] = (eta_d - eta_d0).norm();
  }
  BOOST_TEST_MESSAGE("velocity update at a node: wheel held along the track |delta eta'| " << jump[0] << ", loss "
                                                                                            << loss[0] << " J; rolling "
                                                                                            << jump[1] << ", " << loss[1]
                                                                                            << " J");
  BOOST_TEST(loss[0] > 0);
  BOOST_TEST(jump[1] < 1e-12 * jump[0]);
  BOOST_TEST(loss[1] < 1e-20 * loss[0]);
}

// The library refuses constraint sets that do not define a contact, naming the key.
BOOST_AUTO_TEST_CASE(bad_constraint_sets_are_refused_naming_the_key) {
  auto message = [](const ModelSpec& spec) {
    try {
      const ReducedModel m(spec);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  auto contains = [](const std::string& text, const std::string& part) {
    BOOST_TEST_INFO(text);
    BOOST_TEST(text.find(part) != std::string::npos);
  };
  ModelSpec none = rollingSpec(2, false, 4);
  none.wheels[0].constrained = {false, true, true};
  const std::string m1 = message(none);
  contains(m1, "vehicle.wheels[*].constrain");
  contains(m1, "no wheel is constrained along the track");
  ModelSpec nothing = rollingSpec(2, false, 4);
  nothing.wheels[1].constrained = {false, false, true};
  const std::string m2 = message(nothing);
  contains(m2, "vehicle.wheels[1].constrain");
  contains(m2, "found no constrained component");
  // A wheel free along the track that nothing in the vehicle holds: K_2ii singular, and the
  // message points at the key.
  ModelSpec loose = rollingSpec(2, false, 4);
  Eigen::MatrixX3d w(2, 3);
  w << 1.3, 0, 0, 2.9, 0, 0;
  loose.vehicle = makeWheelSet(2, Eigen::Vector2d(100, 100), w);
  loose.vehicle_damping = DampingSpec{};
  const std::string m3 = message(loose);
  contains(m3, "K_2ii");
  contains(m3, "vehicle.wheels[*].constrain");
}

// (a) A two-wheel rigid vehicle (type "wheels", the paper's example-1 vehicle) on a pinned beam
// whose rail is its axis, accelerating at a = 2 m/s^2 from 5 m/s, wheel 1 left free along the
// track ("constrain": [["along", "normal"], ["normal"]]):
// - the axial force at wheel 1 is zero at every output time (exactly: no constraint there);
// - the driven wheel 0 carries the whole drive reaction: with the transverse modes only (a
//   straight beam's bending modes have no axial motion) F_w0_x = -(m0 + m1) a, against -m0 a
//   and -m1 a at the two wheels when both are held; round-off of the eigen-solve leaves axial
//   components ~1e-15 in the bending modes, so 1e-9 relative is a wide bound;
// - the vertical response (midspan deflection, vertical wheel forces) is that of the held
//   vehicle: on a straight beam bending and axial motion decouple, and the two models differ
//   only in the along-track rows. Bound 1e-10 of the peak: the runs differ through those
//   round-off axial components only (~1e-15 relative per step, a few hundred steps).
BOOST_AUTO_TEST_CASE(two_wheel_rigid_vehicle_with_a_rolling_wheel_on_a_beam) {
  const std::string base = R"({
    "structure": {"type": "beam", "length": 10.0, "elements": 10, "E": 2.0e11, "A": 0.01,
                  "I": 1.0e-4, "rho": 7800.0, "modes": {"count": 6, "kind": "transverse"},
                  "damping": {"modal_ratio": 0.01}},
    "vehicle": {"type": "wheels", "masses": [600.0, 400.0], "offsets": [0.0, -2.5] @C@},
    "rails": [{"along": "beam"}],
    "motion": {"type": "constant_acceleration", "v0": 5.0, "accel": 2.0},
    "loads": {"gravity": [0.0, -9.81]},
    "integrator": {"type": "generalized_alpha", "dt": 1e-3},
    "time": {"start": 0.0, "end": 1.5},
    "output": {"samples": 60, "probes": [{"label": "mid", "rail": 0, "fraction": 0.5}], "energy": true}
  })";
  auto run = [&](const std::string& constrain) {
    std::string text = base;
    text.replace(text.find("@C@"), 3, constrain);
    const Scene scene = parseScene(text, "rolling.json");
    const ReducedModel model(scene.model);
    RunResult r = simulate(model, scene.run);
    BOOST_REQUIRE_MESSAGE(r.ok, r.message);
    return r;
  };
  const RunResult held = run(""), rolling = run(R"(, "constrain": [["along", "normal"], ["normal"]])");
  auto col = [](const RunResult& r, const std::string& name) {
    const auto it = std::find(r.columns.begin(), r.columns.end(), name);
    BOOST_REQUIRE_MESSAGE(it != r.columns.end(), name);
    return static_cast<int>(it - r.columns.begin());
  };
  const double m0 = 600, m1 = 400, a = 2.0;
  double peak_mid = 0, peak_fy = 0, d_mid = 0, d_fy = 0, worst_x0 = 0, worst_x1 = 0, worst_held = 0, free_x = 0;
  BOOST_REQUIRE(held.rows.size() == rolling.rows.size());
  for (std::size_t i = 0; i < held.rows.size(); ++i) {
    const Eigen::VectorXd &h = held.rows[i], &r = rolling.rows[i];
    peak_mid = std::max(peak_mid, std::abs(h(col(held, "mid [m]"))));
    d_mid = std::max(d_mid, std::abs(h(col(held, "mid [m]")) - r(col(rolling, "mid [m]"))));
    for (const char* f : {"F_w0_y [N]", "F_w1_y [N]"}) {
      peak_fy = std::max(peak_fy, std::abs(h(col(held, f))));
      d_fy = std::max(d_fy, std::abs(h(col(held, f)) - r(col(rolling, f))));
    }
    free_x = std::max(free_x, std::abs(r(col(rolling, "F_w1_x [N]"))));
    worst_x0 = std::max(worst_x0, std::abs(r(col(rolling, "F_w0_x [N]")) + (m0 + m1) * a));
    worst_held = std::max({worst_held, std::abs(h(col(held, "F_w0_x [N]")) + m0 * a),
                           std::abs(h(col(held, "F_w1_x [N]")) + m1 * a)});
    (void)worst_x1;
  }
  BOOST_TEST_MESSAGE("rolling wheel: max |F_w1_x| " << free_x << " N; driven wheel off -(m0+m1) a by " << worst_x0
                                                    << " N; held wheels off -m_k a by " << worst_held
                                                    << " N; midspan differs by " << d_mid << " of " << peak_mid
                                                    << " m, vertical forces by " << d_fy << " of " << peak_fy << " N");
  BOOST_TEST(peak_mid > 0);
  BOOST_TEST(free_x == 0.0);
  BOOST_TEST(worst_x0 < 1e-9 * (m0 + m1) * a);
  BOOST_TEST(worst_held < 1e-9 * (m0 + m1) * a);
  BOOST_TEST(d_mid < 1e-10 * peak_mid);
  BOOST_TEST(d_fy < 1e-10 * peak_fy);
  // The energy balance closes as well as for the held vehicle (the integrator's O(dt^2) error,
  // the same step): within twice its residual.
  BOOST_TEST_MESSAGE("energy balance: held " << held.energy_balance_max << ", rolling " << rolling.energy_balance_max);
  BOOST_TEST(rolling.energy_balance_max <= 2 * held.energy_balance_max + 1e-12);
}

// (b) On the example-2 truss (reference_models/example2_alpha0.4_mu1.json: free-free, coarse
// chords with large axial strain, where the axial velocity updates matter) a
// two-wheel rigid vehicle (mu = 1 split on two wheels, 2.5 bays apart) rides the top chord,
// both wheels on the truss from start to end, so every switch point is a rail node crossing.
// Held along the track, every crossing of either wheel fires a plastic update that matters
// (dE_kin + W_loss above 1e-9 of the kinetic energy, RunResult::velocity_jumps); with the rear
// wheel rolling, its crossings fire none (the update is exactly zero there, test above): the
// count falls to the driven wheel's crossings. The driven wheel keeps its own (it carries the
// along-track inertia of the whole rigid vehicle; docs/theory.md).
BOOST_AUTO_TEST_CASE(on_the_example2_truss_a_rolling_wheel_fires_no_axial_velocity_update) {
  std::ifstream in(std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/example2_alpha0.4_mu1.json");
  nlohmann::json j = nlohmann::json::parse(in);
  j["nondimensional"]["gamma"] = 0.125;  // 3.81 m = 2.5 bays: the wheels never cross nodes together
  j["vehicle"] = {{"type", "wheels"}, {"count", 2}};
  j["motion"]["s0"] = 4.0;   // rear wheel at sigma = 0.19 m: on the truss
  j["time"]["end"] = 10.0;   // front wheel at sigma = 4 + 2.561 * 10 = 29.6 m < 30.48 m
  auto run = [&](bool rolling, long& driven_crossings, long& all_crossings) {
    nlohmann::json k = j;
    if (rolling) k["vehicle"]["constrain"] = nlohmann::json::parse(R"([["along", "normal"], ["normal"]])");
    const Scene scene = parseScene(k.dump(), "example2_two_wheels.json");
    const ReducedModel model(scene.model);
    RunResult r = simulate(model, scene.run);
    BOOST_REQUIRE_MESSAGE(r.ok, r.message);
    // The node crossings of each wheel over the run, from the rail stations.
    const ContactKinematics& ck = model.contact();
    const double s0 = scene.run.motion->s(scene.run.t_start), s1 = scene.run.motion->s(scene.run.t_end);
    driven_crossings = all_crossings = 0;
    for (double se : ck.switchPoints(s0, s1))
      for (int w = 0; w < 2; ++w)
        for (double st : ck.stations(0))
          if (std::abs(ck.sigma(w, se) - st) < 1e-9) {
            ++all_crossings;
            if (w == 0) ++driven_crossings;
          }
    return r;
  };
  long d_held = 0, a_held = 0, d_roll = 0, a_roll = 0;
  const RunResult held = run(false, d_held, a_held), rolling = run(true, d_roll, a_roll);
  BOOST_TEST_MESSAGE("example-2 truss, two wheels: " << a_held << " node crossings (" << d_held
                     << " of the driven wheel); held: " << held.velocity_jumps << " updates that matter, W_jumps "
                     << held.work_jumps << " J, loss " << held.jump_dissipation << " J, largest |d eta'| "
                     << held.max_velocity_jump << "; rear wheel rolling: " << rolling.velocity_jumps << ", "
                     << rolling.work_jumps << " J, " << rolling.jump_dissipation << " J, " << rolling.max_velocity_jump);
  BOOST_TEST(a_held == a_roll);
  BOOST_TEST(a_held > d_held);
  BOOST_TEST(held.velocity_updates == a_held);
  BOOST_TEST(held.velocity_jumps == a_held);
  BOOST_TEST(rolling.velocity_jumps == d_roll);
}

// A conservation law on a run: a free-free planar beam (3 rigid modes), no gravity, loads or
// damping, constant speed, the triangle vehicle of rollingSpec (wheels 1 m apart, body 0.8 m
// above, a bar between the wheels) with its rear wheel rolling, both wheels on the beam
// throughout. No external force or torque acts on the pair, so P and L are constants of the
// motion of the reduced model (docs/theory.md, "Momentum": with the free component internal,
// phi~2 of the rigid fields is still the vehicle's rigid motion, and F_c = 0 there). As in
// momentum_test, generalized-alpha (rho_inf = 1) conserves L only to its truncation error:
// second order, a ratio 4 per halving of the step (3..5 for the pre-asymptotic mix of modes),
// and below 1e-6 of (vehicle mass x speed x rail length) at 6000 steps (momentum_test's bound).
BOOST_AUTO_TEST_CASE(free_free_beam_with_a_rolling_wheel_conserves_momentum) {
  ModelSpec spec;
  spec.structure = makeBeam(2, 10.0, 10, testBeamSection(), MassKind::Consistent, BeamEnds::FreeFree);
  spec.structure_modes = 8;
  Eigen::MatrixX3d w(2, 3);
  w << 1.0, 0, 0, 2.0, 0, 0;
  spec.vehicle = testing::springVehicle(2, w, Eigen::Vector3d(1.5, 0.8, 0), 2e5, 20.0, 300.0);
  addBar(spec.vehicle, 0, 1, 2e5);
  spec.vehicle_modes = 3;  // n2 = 6, 3 constrained components
  spec.wheels = {Wheel{0, 0}, Wheel{1, 0}};
  spec.wheels[1].constrained = {false, true, true};
  spec.rails = {wholeBeamRail(spec.structure, 0, 0)};
  const ReducedModel model(spec);
  BOOST_REQUIRE(model.structureModes().rigid == 3);
  RunSpec run;
  run.motion = makeConstantSpeed(0.0, 2.0);
  run.integrator.kind = IntegratorKind::GeneralizedAlpha;
  run.integrator.rho_inf = 1.0;
  run.initial.kind = InitialState::Kind::Mode;
  run.initial.amplitude = 0.01;
  run.t_end = 3.0;
  run.momentum = true;
  auto drift = [&](int steps, double& dP) {
    RunSpec r = run;
    r.integrator.dt = r.t_end / steps;
    const RunResult res = simulate(model, r);
    BOOST_REQUIRE_MESSAGE(res.ok, res.message);
    double dL = 0;
    dP = 0;
    for (size_t c = 0; c < res.columns.size(); ++c)
      for (const Eigen::VectorXd& row : res.rows) {
        const double change = std::abs(row(c) - res.rows.front()(c));
        if (res.columns[c] == "L_z [N m s]") dL = std::max(dL, change);
        if (res.columns[c].rfind("P_", 0) == 0) dP = std::max(dP, change);
      }
    return dL;
  };
  double dP_coarse = 0, dP_fine = 0;
  const double coarse = drift(3000, dP_coarse), fine = drift(6000, dP_fine);
  const double scale = 340.0 * 2.0 * 10.0, p_scale = 340.0 * 2.0;
  BOOST_TEST_MESSAGE("free-free beam, rear wheel rolling: |L_z - L0| max " << coarse << " / " << fine
                     << " N m s at 3000 / 6000 steps (scale " << scale << "), |P - P0| " << dP_coarse << " / "
                     << dP_fine << " N s");
  BOOST_TEST(coarse / fine > 3.0);
  BOOST_TEST(coarse / fine < 5.0);
  BOOST_TEST(fine < 1e-6 * scale);
  // P: the same truncation-error bound relative to the vehicle's momentum m v.
  BOOST_TEST(dP_fine < 1e-6 * p_scale);
}
