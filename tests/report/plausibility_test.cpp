// Plausibility warnings (flextrack/report/plausibility.hpp, Scene::notes): runs that complete but
// may mean little get a note naming the cause. Each case checks the note's text (the field,
// the wheel, the values) and a control scene without the mistake that gets no note, so that
// no check passes by saying something always.

#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/bridge_scene.hpp"
#include "flextrack/common/errors.hpp"
#include "flextrack/report/plausibility.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;
using json = nlohmann::json;

namespace {

/// The issue's bridge: a 30 m simply supported span crossed by a 4-axle locomotive
/// (4 x 20 t, axles at 0, -2.5, -10.5, -13 m behind the first) at 20 m/s, from the static state.
json bridge() { return flextrack::testing::bridgeScene(); }

std::string joined(const std::vector<std::string>& notes) {
  std::string s;
  for (const std::string& n : notes) s += n + "\n";
  return s;
}

void checkHas(const std::vector<std::string>& notes, const std::vector<std::string>& fragments) {
  const std::string all = joined(notes);
  for (const std::string& f : fragments) {
    BOOST_TEST_INFO("notes: " << all << "expected to contain: " << f);
    BOOST_CHECK(all.find(f) != std::string::npos);
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(control_scene_has_no_notes) {
  const Scene s = parseScene(bridge().dump(), "bridge.json");
  BOOST_TEST_INFO(joined(s.notes));
  BOOST_TEST(s.notes.empty());
}

// Offsets [0, 2.5, 10.5, 13] instead of [0, -2.5, -10.5, -13]: three wheels start on the span.
BOOST_AUTO_TEST_CASE(positive_offsets_say_which_wheel_starts_where) {
  json j = bridge();
  j["vehicle"]["offsets"] = {0, 2.5, 10.5, 13};
  j["initial"]["type"] = "rest";
  const Scene s = parseScene(j.dump(), "bridge.json");
  BOOST_REQUIRE(s.notes.size() == 1u);
  checkHas(s.notes, {"3 wheels start on the structure at time.start = 0 s (s = 0 m)",
                     "wheel 1 at rail coordinate 2.5 m", "wheel 2 at rail coordinate 10.5 m",
                     "wheel 3 at rail coordinate 13 m", "rail 0 runs from 0 to 30 m",
                     "the wheel offsets [0, 2.5, 10.5, 13] are positive",
                     "vehicle.offsets [0, -2.5, -10.5, -13]", "initial.type \"rest\" applies their weight at once"});
  // Wheel 0 at sigma = 0 (the support) is not "on": it is where a vehicle that drives on starts.
  BOOST_TEST(joined(s.notes).find("wheel 0") == std::string::npos);
  // Control: the whole vehicle parked on the span (s0 = 5 m: wheels at 5 .. 18 m) is deliberate.
  j["motion"]["s0"] = 5.0;
  j["time"] = {{"end", 1.0}};
  BOOST_TEST(parseScene(j.dump(), "bridge.json").notes.empty());
}

// Without gravity and loads, from rest, nothing excites the structure: the note says so and
// the run shows it (the midspan deflection is exactly zero at every sample).
BOOST_AUTO_TEST_CASE(no_gravity_no_loads_is_identically_zero) {
  json j = bridge();
  j.erase("loads");
  j["initial"]["type"] = "rest";
  j["time"] = {{"end", 0.5}};
  const Scene s = parseScene(j.dump(), "bridge.json");
  BOOST_REQUIRE(s.notes.size() == 1u);
  checkHas(s.notes, {"nothing loads the structure: no loads.gravity, no loads.nodal, a constant speed, and initial.type \"rest\"",
                     "the response is identically zero"});
  const RunResult r = simulate(ReducedModel(s.model), s.run);
  BOOST_REQUIRE(r.ok);
  double peak = 0;
  for (const Eigen::VectorXd& row : r.rows) peak = std::max(peak, std::abs(row(3)));
  BOOST_TEST(peak == 0.0);
  // Control: an initial mode shape is an excitation, no note.
  j["initial"] = {{"type", "mode"}, {"mode", 1}, {"amplitude", 0.01}};
  BOOST_TEST(parseScene(j.dump(), "bridge.json").notes.empty());
}

// A negative speed with a numeric end from s0 = 0 runs away from the span: the note names the
// speed; from past the far end the same speed crosses the span and there is no note.
BOOST_AUTO_TEST_CASE(negative_speed_away_from_the_structure_names_the_speed) {
  json j = bridge();
  j["motion"]["speed"] = -20.0;
  j["time"] = {{"end", 1.0}};
  const Scene s = parseScene(j.dump(), "bridge.json");
  BOOST_REQUIRE(s.notes.size() == 1u);
  checkHas(s.notes, {"no wheel is on the structure during the run (t = 0 .. 1 s, s from 0 to -20 m",
                     "motion.speed = -20 m/s runs the vehicle backwards, away from the structure"});
  j["motion"]["s0"] = 45.0;  // wheels at 45 .. 32 m, beyond the 30 m span; at t = 1 s, 25 .. 12 m
  BOOST_TEST(parseScene(j.dump(), "bridge.json").notes.empty());
  // A forward run that ends before the first wheel arrives: the note names time.end.
  j = bridge();
  j["motion"]["s0"] = -30.0;
  j["time"] = {{"end", 1.0}};
  checkHas(parseScene(j.dump(), "bridge.json").notes, {"the vehicle does not reach it before time.end = 1 s"});
}

// The static wheel loads: rigid wheel masses carry their weights; the two-wheel sprung
// Matrix Market vehicle of tests/bad_inputs (wheels held, body on springs) carries its whole
// weight on the wheels: their sum is the total weight (vertical equilibrium), sum m g.
BOOST_AUTO_TEST_CASE(static_wheel_loads_balance_the_weight) {
  const Scene s = parseScene(bridge().dump(), "bridge.json");
  const std::vector<double> W = staticWheelLoads(s);
  BOOST_REQUIRE(W.size() == 4u);
  for (double w : W) BOOST_TEST(w == 20000 * 9.81, boost::test_tools::tolerance(1e-12));
  const std::string data = std::string(FLEXTRACK_SOURCE_DIR) + "/tests/bad_inputs/";
  json j = bridge();
  j["vehicle"] = {{"type", "matrix_market"}, {"mass", data + "vehicle2_M.mtx"},
                  {"stiffness", data + "vehicle2_K.mtx"}, {"mesh", data + "vehicle2_mesh.json"},
                  {"wheels", json::array({{{"node", 0}}, {{"node", 1}}})}, {"modes", 1}};
  const Scene mm = parseScene(j.dump(), "bridge.json");
  const std::vector<double> Wm = staticWheelLoads(mm);
  BOOST_REQUIRE(Wm.size() == 2u);
  // r^T M r along y over the whole vehicle = its mass; the static loads carry all of it.
  // Tolerance: one LDLT solve of a 2-DOF K_ii, round-off ~1e-15 relative.
  BOOST_TEST(Wm[0] > 0);
  BOOST_TEST(Wm[1] > 0);
  BOOST_TEST(Wm[0] + Wm[1] == mm.scales.vehicle_mass * 9.81, boost::test_tools::tolerance(1e-12));
  // The frame vehicle of the transporter (4 wheels, 3D beams, a payload on a mast and arm):
  // the four reactions carry its whole weight. With r the unit translation along g, K r = 0
  // (free-free vehicle), so the wheel sum r_c^T (f - K u) is r^T f = m |g| minus r_i^T of the
  // residual f_i - K_ii u_i of the LDLT solve, which is at round-off: 3e-15 relative measured,
  // 1e-12 allowed.
  const Scene tr = loadScene(std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/transporter3d.json");
  const std::vector<double> Wt = staticWheelLoads(tr);
  BOOST_REQUIRE(Wt.size() == 4u);
  double sum = 0;
  for (double w : Wt) {
    BOOST_TEST(w > 0);
    sum += w;
  }
  BOOST_TEST_INFO("sum " << sum << " N, weight " << tr.scales.vehicle_mass * tr.model.gravity.norm() << " N");
  BOOST_TEST(sum == tr.scales.vehicle_mass * tr.model.gravity.norm(), boost::test_tools::tolerance(1e-12));
}

// A light mass on a beam that vibrates in its first mode with amplitude A: the contact point
// accelerates by up to A omega_1^2 = 0.05 m x (50.3 rad/s)^2 = 126 m/s^2 >> g, so the contact
// force swings far below zero. The note names the wheel, the lowest force (equal to the
// history's lowest normal force, computed here from the F_w columns) and its fraction.
// Control: from the static state (initial.type "static") the beam does not vibrate but for
// the moving mass's own excitation (mu = 0.13, alpha = 0.06: the force stays within a few %
// of m g, 967 .. 1006 N when this test was written), far above 10 %: no note. (A start from
// "mode" with amplitude 0 is no control: it releases the self weight from the undeformed
// beam, a free vibration of 5 mm, 5e-3 omega_1^2 = 12.6 m/s^2 > g, and the contact is lost.)
BOOST_AUTO_TEST_CASE(wheel_force_below_a_tenth_of_static_is_noted) {
  json j = json::parse(R"({
    "structure": {"type": "beam", "length": 10.0, "elements": 10, "E": 2.0e11, "A": 0.01,
                  "I": 1.0e-4, "rho": 7800.0, "modes": 6},
    "vehicle": {"type": "point_mass", "mass": 100.0},
    "motion": {"type": "constant_speed", "speed": 10.0},
    "loads": {"gravity": [0.0, -9.81]},
    "initial": {"type": "mode", "mode": 1, "amplitude": 0.05},
    "integrator": {"dt": 1e-3},
    "time": {"end": "exit"}
  })");
  const Scene s = parseScene(j.dump(), "beam.json");
  BOOST_TEST(s.notes.empty());
  const RunResult r = simulate(ReducedModel(s.model), s.run);
  BOOST_REQUIRE(r.ok);
  const std::vector<std::string> notes = wheelForceNotes(s, r, 0.1);
  BOOST_REQUIRE(notes.size() == 1u);
  const int cy = static_cast<int>(std::find(r.columns.begin(), r.columns.end(), "F_w0_y [N]") - r.columns.begin());
  BOOST_REQUIRE(cy < static_cast<int>(r.columns.size()));
  double lowest = INFINITY;  // normal force along g = (0, -9.81): -F_y
  for (const Eigen::VectorXd& row : r.rows) lowest = std::min(lowest, -row(cy));
  BOOST_TEST(lowest < 0);
  char buf[64];
  std::snprintf(buf, sizeof buf, "falls to %.6g N, %.3g %% of its static value 981 N", lowest, 100 * lowest / 981.0);
  checkHas(notes, {"wheel 0: the normal contact force", buf, "below 10 %", "the contact is lost"});
  j["initial"] = {{"type", "static"}};
  const Scene calm = parseScene(j.dump(), "beam.json");
  BOOST_TEST(wheelForceNotes(calm, simulate(ReducedModel(calm.model), calm.run), 0.1).empty());
}

// A structure without mass on any translation (rotations only: every r^T M r is 0) has
// rho l = 0: the note says how rho l was computed and to give structure.rho_l; with it given,
// no note.
BOOST_AUTO_TEST_CASE(rho_l_zero_is_noted) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "flextrack_plausibility_rot";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "M.mtx") << "%%MatrixMarket matrix coordinate real symmetric\n2 2 2\n1 1 1.0\n2 2 1.0\n";
  std::ofstream(dir / "K.mtx") << "%%MatrixMarket matrix coordinate real symmetric\n2 2 3\n1 1 1000.0\n2 1 -1000.0\n2 2 1000.0\n";
  std::ofstream(dir / "mesh.json")
      << R"({"dim": 2, "nodes": [[0, 0], [10, 0]], "dofs": [[0, "Rz", 0], [1, "Rz", 1]], "elements": [[0, 1, "beam"]]})";
  json j = json::parse(R"({
    "structure": {"type": "matrix_market", "mass": "M.mtx", "stiffness": "K.mtx", "mesh": "mesh.json", "modes": 1},
    "vehicle": {"type": "point_mass", "mass": 100.0},
    "rails": [{"elements": [0]}],
    "motion": {"type": "constant_speed", "speed": 10.0},
    "loads": {"gravity": [0.0, -9.81]},
    "integrator": {"dt": 1e-3},
    "time": {"end": 0.5}
  })");
  const std::string path = (dir / "s.json").string();
  const Scene s = parseScene(j.dump(), path);
  BOOST_TEST(s.scales.structure_mass == 0.0);
  BOOST_REQUIRE(s.notes.size() == 1u);
  checkHas(s.notes, {"rho l = 0 (r^T M r, the mass of a unit rigid translation", "mu is undefined",
                     "give it as structure.rho_l [kg]"});
  // A nondimensional mu on it is an error naming mu and the cause (it was "vehicle:
  // makeWheelSet: mass 0 must be positive and finite, got 0").
  json nd = j;
  nd["vehicle"] = {{"type", "wheels"}, {"count", 2}};
  nd["nondimensional"] = {{"mu", 0.2}, {"gamma", 0.1}};
  try {
    parseScene(nd.dump(), path);
    BOOST_FAIL("nondimensional.mu with rho l = 0 was accepted");
  } catch (const InputError& e) {
    const std::string msg = e.what();
    BOOST_TEST_INFO(msg);
    BOOST_TEST(msg.find("nondimensional.mu: mu = m / (rho l) needs the structure's rho l, which is 0") != std::string::npos);
    BOOST_TEST(msg.find("give structure.rho_l") != std::string::npos);
  }
  j["structure"]["rho_l"] = 50.0;
  BOOST_TEST(parseScene(j.dump(), path).notes.empty());
}

// The steps per period the collocation step check asks (collocationStepsPerPeriod): the
// accuracy of the trapezoidal rule at kMinStepsPerPeriod over one period of a free
// oscillation. Gauss with one stage is the implicit midpoint rule, whose stability function
// (1 + z / 2) / (1 - z / 2) is the trapezoidal rule's: exactly kMinStepsPerPeriod (to the
// bisection's 1e-6). The others against the period's error computed here from their closed-form
// stability functions: Radau IIA s = 1 is implicit Euler, R = 1 / (1 - z), and Gauss s = 2 has
// R = (1 + z / 2 + z^2 / 12) / (1 - z / 2 + z^2 / 12); at the N* returned the error equals the
// threshold (to the bisection), and a higher order needs fewer steps.
BOOST_AUTO_TEST_CASE(collocation_steps_per_period_follow_from_the_stability_functions) {
  const double tol = trapezoidalPeriodResponseError();
  BOOST_TEST_MESSAGE("trapezoidal rule at " << kMinStepsPerPeriod << " steps: " << tol << " over one period");
  BOOST_TEST(std::abs(tol - 2 * std::sin(std::abs(20 * std::atan(M_PI / 10) - 2 * M_PI) / 2)) < 1e-15);
  const double gauss1 = collocationStepsPerPeriod(IntegratorKind::Gauss, 1);
  BOOST_TEST(std::abs(gauss1 - kMinStepsPerPeriod) <= 1e-5 * kMinStepsPerPeriod, gauss1);
  // The period's error of a closed-form R at N steps a period (the phase of these R grows
  // continuously below N = 2, so the principal value is the followed one at N > 2).
  auto err = [](auto R, double N) {
    const std::complex<double> r = R(std::complex<double>(0, 2 * M_PI / N));
    return std::abs(std::pow(std::abs(r), N) * std::exp(std::complex<double>(0, N * std::arg(r))) - 1.0);
  };
  auto euler = [](std::complex<double> z) { return 1.0 / (1.0 - z); };
  auto gauss2 = [](std::complex<double> z) { return (1.0 + z / 2.0 + z * z / 12.0) / (1.0 - z / 2.0 + z * z / 12.0); };
  const double radau1 = collocationStepsPerPeriod(IntegratorKind::Radau, 1);
  const double g2 = collocationStepsPerPeriod(IntegratorKind::Gauss, 2);
  BOOST_TEST_MESSAGE("steps per period needed: Gauss s=1 " << gauss1 << ", s=2 " << g2 << ", radau s=1 " << radau1);
  // The error crosses the threshold at N*: within 1e-5 relative on either side.
  BOOST_TEST(err(euler, radau1 * (1 + 1e-5)) <= tol);
  BOOST_TEST(err(euler, radau1 * (1 - 1e-5)) > tol);
  BOOST_TEST(err(gauss2, g2 * (1 + 1e-5)) <= tol);
  BOOST_TEST(err(gauss2, g2 * (1 - 1e-5)) > tol);
  for (IntegratorKind kind : {IntegratorKind::Gauss, IntegratorKind::Radau}) {
    double prev = 1e300;
    for (int s = 1; s <= 5; ++s) {
      const double need = collocationStepsPerPeriod(kind, s);
      BOOST_TEST_MESSAGE((kind == IntegratorKind::Gauss ? "gauss" : "radau") << " s=" << s << ": " << need);
      BOOST_TEST(need <= prev);
      BOOST_TEST(need >= 1.0);
      prev = need;
    }
  }
}
