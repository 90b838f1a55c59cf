#pragma once
// Helpers of the extreme-case tests (tests/simulation/extreme_*_test.cpp): load a scene of
// reference_models/extreme/, run it, read columns, compare with a refined run.

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

namespace extreme {

inline std::string scenePath(const std::string& name) {
  return std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/extreme/" + name + ".json";
}

inline flextrack::Scene load(const std::string& name) { return flextrack::loadScene(scenePath(name)); }

/// Column index by name; fails the test if absent.
inline int column(const flextrack::RunResult& r, const std::string& name) {
  const auto it = std::find(r.columns.begin(), r.columns.end(), name);
  BOOST_REQUIRE_MESSAGE(it != r.columns.end(), "no column \"" << name << "\"");
  return static_cast<int>(it - r.columns.begin());
}

inline double maxAbs(const flextrack::RunResult& r, int c) {
  double m = 0;
  for (const Eigen::VectorXd& row : r.rows) m = std::max(m, std::abs(row(c)));
  return m;
}

/// Run a scene with the fixed step divided by `refine` (same output samples).
inline flextrack::RunResult run(const flextrack::Scene& scene, int refine = 1) {
  flextrack::RunSpec spec = scene.run;
  spec.integrator.dt /= refine;
  const flextrack::ReducedModel model(scene.model);
  return flextrack::simulate(model, spec);
}

/// A scene run at its step and at a quarter of it; both must complete.
struct Refinement {
  flextrack::Scene scene;
  flextrack::RunResult coarse, fine;
};
inline Refinement refine(const std::string& name) {
  Refinement r{load(name), {}, {}};
  r.coarse = run(r.scene, 1);
  BOOST_REQUIRE_MESSAGE(r.coarse.ok, name << ": " << r.coarse.message);
  r.fine = run(r.scene, 4);
  BOOST_REQUIRE_MESSAGE(r.fine.ok, name << ": " << r.fine.message);
  return r;
}

/// max_t |a(t) - b(t)| / max_t |b(t)| over column c of two runs sampled at the same times.
inline double relativeDifference(const flextrack::RunResult& a, const flextrack::RunResult& b, int c) {
  BOOST_REQUIRE_EQUAL(a.rows.size(), b.rows.size());
  double d = 0;
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    // Same sample times (to 1e-6 relative: scenes given by alpha on two meshes differ in
    // omega_1, hence in speed and end time, by ~1e-7 relative).
    BOOST_REQUIRE_LE(std::abs(a.rows[i](0) - b.rows[i](0)), 1e-6 * (1 + std::abs(b.rows[i](0))));
    d = std::max(d, std::abs(a.rows[i](c) - b.rows[i](c)));
  }
  return d / maxAbs(b, c);
}

/// The energy balance as a check that can fail. The residual E - E0 - W_drive
/// - W_loads + W_damp - W_jumps of a consistent model is the integrator's truncation error, of
/// the method's order p = 2 in the step: at a quarter of the step it falls 4^2 = 16 times
/// (observed 10.8-16 on the extreme scenes). A missing or wrong term in the equations leaves a
/// residual that does not fall with the step. Passes when the coarse residual (relative to the
/// vibration energy and the work exchanged, RunResult::energy_scale) is below `bound` and the
/// fine one is below coarse / 8 (second order with a factor 2 for the pre-asymptotic mix), or
/// both are at the round-off floor 1e-9. `why` says which part failed.
inline bool energyBalanceConverges(const flextrack::RunResult& coarse, const flextrack::RunResult& fine, double bound,
                                   std::string* why = nullptr) {
  const double c = coarse.energy_balance_max, f = fine.energy_balance_max;
  std::string w;
  if (!(c < bound)) w = "residual " + std::to_string(c) + " above " + std::to_string(bound);
  else if (!(f < c / 8 || c < 1e-9)) w = "residual does not converge: " + std::to_string(c) + " -> " + std::to_string(f);
  if (why) *why = w;
  return w.empty();
}

/// The largest positive energy residual over a run, relative to its energy scale: energy the
/// integration created. Algorithmic dissipation of an unresolved stiff mode only removes energy.
inline double energyCreated(const flextrack::RunResult& r) {
  const int c = column(r, "E_residual [J]");
  double m = 0;
  for (const Eigen::VectorXd& row : r.rows) m = std::max(m, row(c));
  return r.energy_scale > 0 ? m / r.energy_scale : 0.0;
}

/// An adaptive run of a stiff scene that its method handles (the stable step or the error
/// control allows the run): it agrees with generalized-alpha (scene `galpha`) at its step
/// divided by `refine` to `bound` of the peak midspan deflection. Returns the adaptive run.
inline flextrack::RunResult checkHandled(const std::string& name, const std::string& galpha, double bound = 1e-2,
                                         int refine = 4) {
  const flextrack::RunResult r = run(load(name));
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  const flextrack::RunResult ga = run(load(galpha), refine);
  BOOST_REQUIRE_MESSAGE(ga.ok, ga.message);
  const double err = relativeDifference(r, ga, column(r, "midspan [m]"));
  BOOST_TEST_MESSAGE(name << ": steps " << r.stats.steps << " (" << r.stats.rejected << " rejected), wall "
                          << r.wall_seconds << " s, vs galpha " << err << ", energy balance " << r.energy_balance_max);
  BOOST_CHECK_LT(err, bound);
  return r;
}

}  // namespace extreme
