// Runs with integrator.type "modal_exact" (moving forces on uncoupled modes, exact between
// switch points): against the moving-force series of a simply supported beam, against
// generalized-alpha at fine steps (its O(dt^2) error estimated by step halving), and the
// scene's refusals.
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "flextrack/common/errors.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;

namespace {

constexpr double kPi = std::numbers::pi;

nlohmann::json beamScene(int elements, int modes, double zeta, double speed, const nlohmann::json& loads_kN,
                         const nlohmann::json& offsets, const std::string& integrator, double dt) {
  nlohmann::json structure = {{"type", "beam"}, {"dim", 2}, {"length", 12.0}, {"elements", elements},
                              {"E", 2.1e11}, {"A", 1.0}, {"I", 2e-3}, {"mass_per_length", 2000.0},
                              {"mass", "consistent"}, {"ends", "pinned-pinned"}, {"modes", modes}};
  if (zeta > 0) structure["damping"] = {{"modal_ratio", zeta}};
  nlohmann::json in = {{"type", integrator}, {"dt", dt}};
  if (integrator == "generalized_alpha") in["rho_inf"] = 1.0;
  return {{"structure", structure},
          {"vehicle", {{"type", "wheels"}, {"axle_loads", {{"kN", loads_kN}}}, {"offsets", offsets}, {"inertia", false}}},
          {"rails", {{{"along", "beam"}}}},
          {"motion", {{"type", "constant_speed"}, {"speed", speed}, {"s0", 0.0}}},
          {"loads", {{"gravity", {0.0, -9.81}}}},
          {"initial", {{"type", "static"}}},
          {"integrator", in},
          {"time", {{"start", 0.0}, {"end", "exit"}}},
          {"output", {{"dt", 1e-3}, {"probes", {{{"label", "mid"}, {"rail", 0}, {"fraction", 0.5}}}}}}};
}

RunResult runScene(const nlohmann::json& j) {
  const Scene scene = parseScene(j.dump(), "modal_exact_run_test.json");
  const ReducedModel model(scene.model);
  const RunResult r = simulate(model, scene.run);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  return r;
}

int column(const RunResult& r, const std::string& name) {
  const auto it = std::find(r.columns.begin(), r.columns.end(), name);
  BOOST_REQUIRE_MESSAGE(it != r.columns.end(), "no column " << name);
  return static_cast<int>(it - r.columns.begin());
}

}  // namespace

// (A = 1 m^2 puts the first axial mode, 2.7e3 rad/s, above the fifth bending mode, 785 rad/s:
// the kept modes are bending modes 1 to 5.)
// One force P = 100 kN crossing the undamped beam (12 m, EI = 4.2e8 N m^2, m = 2000 kg/m) at
// 40 m/s: with mass-normalised modes phi_n = sqrt(2/(m L)) sin(n pi x / L), each mode obeys
// q_n'' + omega_n^2 q_n = -P phi_n(v t) while the force is on the beam, so from rest
//   q_n(t) = -P sqrt(2/(m L)) (sin(Omega_n t) - Omega_n/omega_n sin(omega_n t)) / (omega_n^2 - Omega_n^2),
// Omega_n = n pi v / L, omega_n = (n pi / L)^2 sqrt(EI / m), and the midspan deflection is
// sum_n phi_n(L/2) q_n(t) (5 terms, the 5 modes kept). The FE model (48 Hermite elements) has
// these modes and frequencies to O((n h / L)^4) (Hermite interpolation, below 1e-6 relative for
// n <= 5, h = L/48), and the consistent load of the point force is the Hermite interpolation of
// phi_n at the force: the run must match the series to 1e-6 of the largest deflection.
BOOST_AUTO_TEST_CASE(single_force_against_the_series) {
  const double L = 12.0, EI = 2.1e11 * 2e-3, m = 2000.0, v = 40.0, P = 100e3;
  const RunResult r = runScene(beamScene(48, 5, 0.0, v, {100.0}, {0.0}, "modal_exact", 1e-3));
  const int t_col = column(r, "t [s]"), w_col = column(r, "mid [m]");
  // The run starts from the self-weight sag (the force on the support loads no free DOF): the
  // force's share is w - w(0), the structure being linear.
  const double w0 = r.rows.front()(w_col);
  double err = 0, peak = 0;
  for (const Eigen::VectorXd& row : r.rows) {
    const double t = row(t_col);
    if (t > L / v) break;
    double w = 0;
    for (int n = 1; n <= 5; ++n) {
      const double wn = (n * kPi / L) * (n * kPi / L) * std::sqrt(EI / m), Om = n * kPi * v / L;
      const double a = std::sqrt(2 / (m * L));
      const double q = -P * a * (std::sin(Om * t) - Om / wn * std::sin(wn * t)) / (wn * wn - Om * Om);
      w += a * std::sin(n * kPi / 2) * q;
    }
    err = std::max(err, std::abs(row(w_col) - w0 - w));
    peak = std::max(peak, std::abs(w));
  }
  BOOST_TEST_MESSAGE("series: max |w - w_series| " << err << " of " << peak);
  BOOST_CHECK_GT(peak, 1e-4);
  BOOST_CHECK_LE(err, 1e-6 * peak);
}

// Three axles on a damped beam (6 elements: 21 switch points): generalized-alpha (rho_inf = 1,
// second order) at dt and dt/2 against modal_exact. With e(dt) ~ c dt^2, GA(dt/2) is within
// |GA(dt) - GA(dt/2)| / 3 of the limit; the exact run must be that limit: within 1.5 times
// the estimate (the 1.5 for the next order of the expansion), and the coarse run 4x as far.
BOOST_AUTO_TEST_CASE(generalized_alpha_converges_to_it) {
  const nlohmann::json loads = {80.0, 80.0, 80.0}, offsets = {0.0, -2.0, -4.0};
  const RunResult ex = runScene(beamScene(6, 5, 0.02, 15.0, loads, offsets, "modal_exact", 1e-3));
  const RunResult coarse = runScene(beamScene(6, 5, 0.02, 15.0, loads, offsets, "generalized_alpha", 2e-4));
  const RunResult fine = runScene(beamScene(6, 5, 0.02, 15.0, loads, offsets, "generalized_alpha", 1e-4));
  BOOST_REQUIRE_EQUAL(ex.rows.size(), fine.rows.size());
  BOOST_REQUIRE_EQUAL(ex.rows.size(), coarse.rows.size());
  const int w = column(ex, "mid [m]");
  double e_fine = 0, e_coarse = 0, estimate = 0;
  for (std::size_t i = 0; i < ex.rows.size(); ++i) {
    e_fine = std::max(e_fine, std::abs(ex.rows[i](w) - fine.rows[i](w)));
    e_coarse = std::max(e_coarse, std::abs(ex.rows[i](w) - coarse.rows[i](w)));
    estimate = std::max(estimate, std::abs(coarse.rows[i](w) - fine.rows[i](w)) / 3);
  }
  BOOST_TEST_MESSAGE("GA dt/2 error " << e_fine << ", estimate " << estimate << ", GA dt error " << e_coarse
                                      << " (ratio " << e_coarse / e_fine << ")");
  BOOST_CHECK_LE(e_fine, 1.5 * estimate);
  BOOST_CHECK_GT(e_coarse / e_fine, 3.0);
  BOOST_CHECK_LT(e_coarse / e_fine, 5.0);
}

// Switch points exact: a force crawling at 0.05 m/s over the beam (the first mode's period is
// 0.03 s, the crossing 240 s) is in static equilibrium to O((Omega/omega)^2) ~ 1e-10, and the
// exact integrator, advancing output interval by output interval (5 s, 1.6e2 periods in one
// step), reproduces the static deflection under a force anywhere in an element, entering
// mid-element points between switch points: w(L/2) = P x (3 L^2 - 4 x^2) / (48 EI) for the force
// at x <= L/2 (Euler-Bernoulli, which Hermite elements reproduce exactly at the nodes).
BOOST_AUTO_TEST_CASE(crawling_force_is_static) {
  const double L = 12.0, EI = 2.1e11 * 2e-3, v = 0.05, P = 100e3;
  nlohmann::json j = beamScene(8, 8, 0.05, v, {100.0}, {0.0}, "modal_exact", 5.0);
  j["output"]["dt"] = 5.0;
  const RunResult r = runScene(j);
  const int t_col = column(r, "t [s]"), w_col = column(r, "mid [m]");
  // 8 modes of 8 elements (all bending modes of the free DOFs but the rotations' share):
  // the static deflection in the kept modes differs from the full FE one by the truncation,
  // measured here against the closed form: at most 2e-3 of the peak.
  const double w0 = r.rows.front()(w_col);  // the self-weight sag, as in the series test
  double err = 0, peak = 0;
  for (const Eigen::VectorXd& row : r.rows) {
    const double x = v * row(t_col);
    if (x > L / 2) break;
    const double w = -P * x * (3 * L * L - 4 * x * x) / (48 * EI);
    err = std::max(err, std::abs(row(w_col) - w0 - w));
    peak = std::max(peak, std::abs(w));
  }
  BOOST_TEST_MESSAGE("static: max |w - w_static| " << err << " of " << peak);
  BOOST_CHECK_GT(peak, 1e-3);
  BOOST_CHECK_LE(err, 2e-3 * peak);
}

// A vehicle with inertia or a motion that is not at constant speed: refused, naming
// integrator.type.
BOOST_AUTO_TEST_CASE(refusals_name_integrator_type) {
  nlohmann::json j = beamScene(6, 5, 0.02, 15.0, {80.0}, {0.0}, "modal_exact", 1e-3);
  j["vehicle"] = {{"type", "wheels"}, {"masses", {2000.0}}, {"offsets", {0.0}}};
  j["loads"] = {{"gravity", {0.0, -9.81}}};
  try {
    parseScene(j.dump(), "inertia.json");
    BOOST_FAIL("a vehicle with inertia was not refused");
  } catch (const InputError& e) {
    BOOST_TEST_MESSAGE(e.what());
    BOOST_CHECK(std::string(e.what()).find("integrator.type") != std::string::npos);
    BOOST_CHECK(std::string(e.what()).find("inertia") != std::string::npos);
  }
}
