// Tests of the validation harness's comparison code (validation/harness/metrics.hpp) on synthetic
// signals with known answers, and of its adapters (validation/harness/cases.hpp): on a small
// beam the reduced model with all modes and the Simbody full-order model agree to within the
// estimated errors of their integrators.
#define BOOST_TEST_MODULE harness
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "harness/cases.hpp"
#include "harness/metrics.hpp"

namespace h = flextrack::validation::harness;

BOOST_AUTO_TEST_CASE(history_error_of_scaled_and_shifted_sines) {
  // ref = sin(t), x = 1.1 sin(t) + 0.05 on t in [0, 2 pi]: |x - ref| = |0.1 sin t + 0.05| peaks at
  // t = pi/2 with 0.15; peaks: max|x| = 1.15 (t = pi/2), max|ref| = 1. Sampled at pi/2 exactly.
  const int n = 401;  // t_k = 2 pi k / 400 contains pi/2 (k = 100)
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n, 0, 2 * std::numbers::pi);
  const Eigen::VectorXd ref = t.array().sin();
  const Eigen::VectorXd x = 1.1 * ref.array() + 0.05;
  const h::HistoryError e = h::historyError(x, ref);
  // Tolerance: the samples reproduce sin(pi/2) = 1 to rounding (a few ulp of pi/2 in t).
  BOOST_TEST(std::abs(e.ref_peak - 1.0) <= 1e-14);
  BOOST_TEST(std::abs(e.max_rel - 0.15) <= 1e-14);
  BOOST_TEST(std::abs(e.peak_rel - 0.15) <= 1e-14);
  // A run that undershoots: negative peak error, same history error.
  const Eigen::VectorXd y = 0.9 * ref;
  BOOST_TEST(std::abs(h::historyError(y, ref).peak_rel + 0.1) <= 1e-14);
  BOOST_TEST(std::abs(h::historyError(y, ref).max_rel - 0.1) <= 1e-14);
  // Identical signals: zero error exactly.
  BOOST_TEST(h::historyError(ref, ref).max_rel == 0.0);
  BOOST_CHECK_THROW(h::historyError(ref.head(3), ref), std::invalid_argument);
  BOOST_CHECK_THROW(h::historyError(ref, Eigen::VectorXd::Zero(n)), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(masked_error_ignores_unselected_samples) {
  Eigen::VectorXd ref = Eigen::VectorXd::Constant(5, 2.0), x = ref;
  x[0] = 100;  // a spike where the mask excludes it (e.g. a wheel next to the exit support)
  x[3] = 2.5;
  const std::vector<bool> mask = {false, true, true, true, true};
  BOOST_TEST(h::maskedMaxError(x, ref, mask, 2.0) == 0.25);
  BOOST_TEST(h::maskedMaxError(x, ref, std::vector<bool>(5, true), 2.0) == 49.0);
  BOOST_TEST(h::maskedMaxError(x, ref, std::vector<bool>(5, false), 2.0) == 0.0);
}

BOOST_AUTO_TEST_CASE(log_log_rate_of_a_power_law_and_its_floor) {
  // e = 3 m^-2.5 exactly: slope 2.5 to rounding of the logs (~1e-15 relative per point).
  std::vector<double> m = {2, 4, 8, 16, 32}, e;
  for (double v : m) e.push_back(3 * std::pow(v, -2.5));
  BOOST_TEST(std::abs(h::logLogRate(m, e) - 2.5) <= 1e-12);
  // Points at or under the floor are left out: the rate of the others is kept.
  std::vector<double> ef = e;
  ef[3] = ef[4] = 1e-10;
  BOOST_TEST(std::abs(h::logLogRate(m, ef, 1e-10) - 2.5) <= 1e-12);
  BOOST_TEST(std::isnan(h::logLogRate({2}, {1.0})));
  BOOST_TEST(h::median({3, 1, 2}) == 2.0);
  BOOST_TEST(h::median({4, 1, 2, 3}) == 2.5);
  BOOST_CHECK_THROW(h::median({}), std::invalid_argument);
}

// A small example-1 scene: 8-element pinned-pinned beam, one moving mass, alpha = 0.5, mu = 0.5.
const char* kSmallScene = R"({
  "description": "harness_test: small moving-mass beam",
  "structure": {"type": "beam", "dim": 2, "length": 10.0, "elements": 8, "E": 2.1e11, "A": 0.01,
                "I": 1e-4, "mass_per_length": 500.0, "mass": "consistent", "ends": "pinned-pinned",
                "modes": 4, "damping": {"modal_ratio": 0.02}},
  "nondimensional": {"alpha": 0.5, "mu": 0.5, "gamma": 0},
  "vehicle": {"type": "wheels", "count": 1},
  "rails": [{"along": "beam"}],
  "motion": {"type": "constant_speed", "s0": 0.0},
  "loads": {"gravity": [0.0, -9.81]},
  "initial": {"type": "static"},
  "integrator": {"type": "generalized_alpha", "steps": 2000, "rho_inf": 0.9},
  "time": {"start": 0.0, "end": "exit"},
  "output": {"samples": 100, "probes": [{"label": "midspan", "rail": 0, "fraction": 0.5}]}
})";

BOOST_AUTO_TEST_CASE(all_modes_reduced_model_agrees_with_simbody_to_integrator_error) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "flextrack_harness_test";
  std::filesystem::create_directories(dir / "reference_models");
  { std::ofstream(dir / "reference_models" / "small.json") << kSmallScene; }
  const h::Case c{"small", "reference_models/small.json", 1, 0.5, 0.5, 0};
  const h::Prepared p = h::prepare(c, dir.string());
  const double span = p.scene.run.t_end - p.scene.run.t_start;
  auto ga = [&](int steps) {
    flextrack::IntegratorOptions io = p.scene.run.integrator;
    io.dt = span / steps;
    return io;
  };
  // Reduced model with all modes: the FE model itself in modal coordinates. Its integration
  // error at dt is estimated by step halving (generalized-alpha is second order: e(dt) ~
  // (4/3) |x(dt) - x(dt/2)|, and e(dt/2) ~ e(dt) / 4).
  const h::History r1 = h::runReduced(p, p.dofs, ga(2000));
  const h::History r2 = h::runReduced(p, p.dofs, ga(4000));
  BOOST_REQUIRE(r1.ok);
  BOOST_REQUIRE(r2.ok);
  const double peak = r2.probes.col(0).cwiseAbs().maxCoeff();
  const double e_red = (4.0 / 3.0) * (r1.probes - r2.probes).cwiseAbs().maxCoeff() / 4.0;
  // Simbody at accuracy a; its error estimated by its change from 10 a (a tolerance-proportional
  // method: e(a) <= |x(10a) - x(a)| when the error falls with the tolerance).
  flextrack::validation::FullOrderOptions o;
  o.integrator = "rkm";  // see validation/tools/validate.cpp: CPodes is slow on all-modes coordinates
  o.accuracy = 1e-7;
  const h::History s1 = h::runSimbody(p, o);
  o.accuracy = 1e-6;
  const h::History s0 = h::runSimbody(p, o);
  BOOST_REQUIRE_MESSAGE(s1.ok, s1.message);
  BOOST_REQUIRE_MESSAGE(s0.ok, s0.message);
  const double e_sim = (s0.probes - s1.probes).cwiseAbs().maxCoeff();
  const double diff = (r2.probes - s1.probes).cwiseAbs().maxCoeff();
  BOOST_TEST_MESSAGE("all modes vs Simbody: diff " << diff / peak << ", estimated errors reduced " << e_red / peak
                                                   << ", Simbody " << e_sim / peak << " (relative to the peak)");
  // The two models are the same equations: the difference is the sum of the two integration
  // errors; a factor 2 covers the estimates being estimates (the asymptotic ratio is not exact),
  // and 1e-9 of the peak the rounding and the Simbody constraint tolerance.
  BOOST_TEST(diff <= 2 * (e_red + e_sim) + 1e-9 * peak);
  // And it is not trivially satisfied: the estimates themselves are small.
  BOOST_TEST(e_red + e_sim <= 1e-3 * peak);
  // Fewer modes must differ by more than the integration errors (the test can fail).
  const h::History r_low = h::runReduced(p, 1, ga(4000));
  BOOST_TEST((r_low.probes - s1.probes).cwiseAbs().maxCoeff() > 10 * (e_red + e_sim));
  std::filesystem::remove_all(dir);
}
