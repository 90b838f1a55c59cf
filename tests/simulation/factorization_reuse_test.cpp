// Generalized-alpha keeps M, C, K of Eq. (62) and their factorizations while the reduced system
// reports the same matrix version (SecondOrderSystem::evaluateVersioned): moving forces have
// constant matrices (the contact blocks Mcc, Kcc, Dcc, Mnc, Dnc are zero), and with wheel masses
// the matrices are constant only while no wheel is on the structure. Checked against the path
// that evaluates and factorizes every step (IntegratorOptions::reuse_factorizations = false).

#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "flextrack/track/motion.hpp"

using namespace flextrack;

namespace {

constexpr int kElements = 6;

// A 12 m pinned-pinned beam of kElements elements, 5 modes with 2 % modal damping, crossed at
// 15 m/s by three axles 2 m apart: as moving forces (inertia false) or as wheel masses.
Scene trainScene(bool moving_force, double approach = 0.0) {
  nlohmann::json j = {
      {"structure", {{"type", "beam"}, {"dim", 2}, {"length", 12.0}, {"elements", kElements}, {"E", 2.1e11},
                     {"A", 0.05}, {"I", 2e-3}, {"mass_per_length", 2000.0}, {"mass", "consistent"},
                     {"ends", "pinned-pinned"}, {"modes", 5}, {"damping", {{"modal_ratio", 0.02}}}}},
      {"vehicle", {{"type", "wheels"}, {"masses", {2000.0, 2000.0, 2000.0}}, {"offsets", {0.0, -2.0, -4.0}}}},
      {"rails", {{{"along", "beam"}}}},
      {"motion", {{"type", "constant_speed"}, {"speed", 15.0}, {"s0", 0.0}}},
      {"loads", {{"gravity", {0.0, -9.81}}}},
      {"initial", {{"type", "static"}}},
      {"integrator", {{"type", "generalized_alpha"}, {"dt", 2e-4}, {"rho_inf", 0.9}}},
      {"time", {{"start", 0.0}, {"end", "exit"}}},
      {"output", {{"dt", 1e-3}, {"probes", {{{"label", "mid"}, {"rail", 0}, {"fraction", 0.5}}}}}}};
  if (moving_force) j["vehicle"]["inertia"] = false;
  if (approach > 0) j["rails"][0]["approach"] = approach;  // rigid track before the beam [m]
  return parseScene(j.dump(), "factorization_reuse_test.json");
}

RunResult run(const Scene& scene, bool reuse) {
  const ReducedModel model(scene.model);
  RunSpec spec = scene.run;
  spec.integrator.reuse_factorizations = reuse;
  const RunResult r = simulate(model, spec);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  return r;
}

// max |a - b| over every output entry, and max |a| (the scale).
std::pair<double, double> historyDifference(const RunResult& a, const RunResult& b) {
  BOOST_REQUIRE_EQUAL(a.rows.size(), b.rows.size());
  double diff = 0, scale = 0;
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    BOOST_REQUIRE_EQUAL(a.rows[i].size(), b.rows[i].size());
    diff = std::max(diff, (a.rows[i] - b.rows[i]).cwiseAbs().maxCoeff());
    scale = std::max(scale, a.rows[i].cwiseAbs().maxCoeff());
  }
  return {diff, scale};
}

}  // namespace

// Moving forces: one evaluation of M, C, K and one LDLT of M for the whole run; the LU of the
// grid step once, and one for each shortened step before and after a switch point (an axle
// crossing one of the kElements + 1 boundaries: 3 axles x 7 = 21 switch points, 2 steps each).
BOOST_AUTO_TEST_CASE(moving_forces_factorize_once) {
  const Scene scene = trainScene(true);
  const RunResult old_path = run(scene, false);
  const RunResult reuse = run(scene, true);
  BOOST_TEST_MESSAGE("moving forces: " << old_path.stats.steps << " steps; every step: " << old_path.stats.evaluations
                                       << " evaluations, " << old_path.stats.factorizations
                                       << " factorizations; reuse: " << reuse.stats.evaluations << " evaluations, "
                                       << reuse.stats.load_evaluations << " load evaluations, "
                                       << reuse.stats.factorizations << " factorizations");
  BOOST_CHECK_EQUAL(reuse.stats.steps, old_path.stats.steps);
  BOOST_CHECK_EQUAL(reuse.stats.evaluations, 1);
  BOOST_CHECK_EQUAL(reuse.stats.load_evaluations + reuse.stats.evaluations, old_path.stats.evaluations);
  const long switch_points = 3 * (kElements + 1);
  BOOST_CHECK_LE(reuse.stats.factorizations, 2 + 2 * switch_points);
  BOOST_CHECK_GT(old_path.stats.factorizations, old_path.stats.steps);  // one LU a step, LDLTs at the restarts
  // The same history to round-off: the kept LU solves the grid steps (whose S differs from the
  // kept one by the round-off of t_{n+1} - t_n) with refinement to the backward error of a
  // direct solve, n eps |S| |x| with n = 5 and cond(S) ~ 1 (I + c gamma h D + c beta h^2 Lambda
  // with omega_5 h = 0.9): ~1e-15 relative a step, and the damped scheme does not amplify it:
  // 1e-15 x 3000 steps < 1e-11 of the largest output entry, summed without cancellation.
  const auto [diff, scale] = historyDifference(reuse, old_path);
  BOOST_TEST_MESSAGE("moving forces: max |history difference| " << diff << " of " << scale);
  BOOST_CHECK_LE(diff, 1e-11 * scale);
}

// Wheel masses: M0, C, K change with s while a wheel is on the structure: the same evaluations
// and factorizations as the old path there, the same history to the bit (no kept LU is used).
BOOST_AUTO_TEST_CASE(moving_masses_unchanged) {
  const Scene scene = trainScene(false);
  const RunResult old_path = run(scene, false);
  const RunResult reuse = run(scene, true);
  BOOST_TEST_MESSAGE("moving masses: every step: " << old_path.stats.evaluations << " evaluations, "
                                                   << old_path.stats.factorizations << " factorizations; reuse: "
                                                   << reuse.stats.evaluations << " + " << reuse.stats.load_evaluations
                                                   << " load evaluations, " << reuse.stats.factorizations
                                                   << " factorizations");
  BOOST_CHECK_EQUAL(reuse.stats.steps, old_path.stats.steps);
  // The run starts with the first axle at the beam's start and ends when the last one leaves:
  // only the very last state (every wheel off) may keep its matrices.
  BOOST_CHECK_LE(old_path.stats.evaluations - reuse.stats.evaluations, 2);
  BOOST_CHECK_LE(old_path.stats.factorizations - reuse.stats.factorizations, 2);
  const auto [diff, scale] = historyDifference(reuse, old_path);
  BOOST_CHECK_EQUAL(diff, 0.0);
  BOOST_CHECK_GT(scale, 0.0);
}

// Wheel masses that start 6 m before the beam (12 m of rigid approach track): while no wheel is on it (B = 0) the matrices are
// those of the bare structure and are kept; the counts drop by the approach's steps.
BOOST_AUTO_TEST_CASE(approach_on_rigid_track_keeps_matrices) {
  const Scene scene = trainScene(false, 12.0);  // the last axle starts at s = -10 m
  const ReducedModel model(scene.model);
  RunSpec spec = scene.run;
  spec.motion = makeConstantSpeed(-6.0, 15.0);
  spec.t_end = (12.0 + 4.0 + 6.0) / 15.0;
  spec.integrator.reuse_factorizations = false;
  const RunResult old_path = simulate(model, spec);
  spec.integrator.reuse_factorizations = true;
  const RunResult reuse = simulate(model, spec);
  BOOST_REQUIRE_MESSAGE(old_path.ok && reuse.ok, old_path.message << reuse.message);
  // 6 m at 15 m/s: 0.4 s = 2000 steps of 2e-4 s before the first axle enters.
  BOOST_TEST_MESSAGE("approach: every step " << old_path.stats.factorizations << " factorizations; reuse "
                                             << reuse.stats.factorizations);
  BOOST_CHECK_GE(old_path.stats.evaluations - reuse.stats.evaluations, 1990);
  BOOST_CHECK_GE(old_path.stats.factorizations - reuse.stats.factorizations, 1990);
  const auto [diff, scale] = historyDifference(reuse, old_path);
  BOOST_CHECK_LE(diff, 1e-11 * scale);  // as moving_forces_factorize_once
}
