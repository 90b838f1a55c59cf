// Example 2 (paper Sec. V): the calibrated free-free truss scenes in reference_models/ are a
// truss problem at every modal truncation, not only at the scene's m1 = 15.
//
// Found by the validation harness: with the chords a thin 7.9 mm tube (the first calibration),
// the point mass (3-30 t) rode on members whose local bending stiffness is ~70 N/m. The
// 15-mode model cannot see that (its modes are global), but with all 126 modes (the reduced
// model and the Simbody full-order model agreed) the wheel force at the first chord node was
// 2.4e7 N and the run grew without bound. The scenes now carry a rail (chord I = 1e-6 m^4,
// 20 kg/m; docs/example2-calibration.md). These tests fail for the tube-only rail.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <string>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;

namespace {

std::string scenePath(const std::string& name) { return std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/" + name; }

struct Peaks {
  bool ok = false;
  std::string message;
  double left = 0, right = 0, energy = 0;
};

Peaks run(const Scene& scene, int m1) {
  ModelSpec spec = scene.model;
  spec.structure_modes = m1;
  const ReducedModel model(std::move(spec));
  const RunResult r = simulate(model, scene.run);
  Peaks p;
  p.ok = r.ok;
  p.message = r.message;
  p.energy = r.energy_balance_max;
  for (const Eigen::VectorXd& row : r.rows) {
    p.left = std::max(p.left, std::abs(row(3)));   // columns: t, tau, s, left_tip, right_tip, ...
    p.right = std::max(p.right, std::abs(row(4)));
  }
  return p;
}

}  // namespace

BOOST_AUTO_TEST_CASE(all_modes_and_fifteen_modes_tell_the_same_story) {
  for (const char* name : {"example2_alpha0.2_mu1.json", "example2_alpha0.4_mu1.json"}) {
    BOOST_TEST_CONTEXT(name) {
      const Scene scene = loadScene(scenePath(name));
      BOOST_REQUIRE(scene.run.probes.size() >= 2u);
      BOOST_TEST(scene.run.probes[0].label == "left_tip");
      const int all = scene.model.structure.numDofs();
      const Peaks few = run(scene, 15), full = run(scene, all);
      BOOST_TEST(few.ok, few.message);
      BOOST_TEST(full.ok, full.message);
      // Energy balance, relative to the vibration energy and the work exchanged (not to the
      // travel's kinetic energy, 100 times larger here, which would hide a residual):
      // generalized-alpha at the scene's 4000 steps measured 5.0e-5 / 7.1e-5 (15 modes,
      // alpha 0.2 / 0.4) and 5.6e-4 / 9.0e-4 (126 modes, whose upper truss modes are not
      // resolved by the step and are dissipated by rho_inf = 0.9): bounds 3e-4 and 3e-3 leave
      // a factor 3 or more.
      BOOST_TEST(few.energy < 3e-4);
      BOOST_TEST(full.energy < 3e-3);
      // Modal truncation: the peaks of the tips differ by 1.1 % (left) and 0.3 % (right)
      // between 15 and 126 modes. A 5 % bound keeps them in the same regime while the
      // tube-only rail gave a left tip 40 times the 15-mode one before the growth stop.
      BOOST_TEST(std::abs(full.left - few.left) < 0.05 * few.left);
      BOOST_TEST(std::abs(full.right - few.right) < 0.05 * few.right);
    }
  }
}
