// A reduced model rebuilt with its structure modes given (ReducedModel(spec, modes), the Python
// module's pickle) equals the one that solved for them, bit for bit; checkModes refuses modes
// that are not M-orthonormal eigenpairs of the structure.

#include <boost/test/unit_test.hpp>

#include <string>

#include "flextrack/reduction/modal.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;

namespace {

/// A free-free beam (3 rigid-body modes in 2D) under a two-wheel vehicle, a short run.
Scene freeBeamScene(double E) {
  return parseScene(R"({
    "structure": {"type": "beam", "length": 10.0, "elements": 12, "E": )" + std::to_string(E) + R"(, "A": 0.01,
                  "I": 1e-4, "rho": 7800, "ends": "free-free", "modes": 8},
    "vehicle": {"type": "wheels", "masses": [200, 200], "offsets": [0, -1]},
    "motion": {"type": "constant_speed", "speed": 10, "s0": 2},
    "loads": {"gravity": [0, -9.81]},
    "integrator": {"type": "generalized_alpha", "dt": 1e-3},
    "time": {"end": 0.3},
    "output": {"probes": [{"label": "mid", "rail": 0, "fraction": 0.5}]}
  })", "free_beam.json");
}

void requireSameRun(const Scene& scene) {
  const ReducedModel solved(scene.model);
  const ReducedModel given(scene.model, solved.structureModes());
  BOOST_TEST(given.m1() == solved.m1());
  BOOST_TEST(given.structureModes().rigid == solved.structureModes().rigid);
  BOOST_TEST((given.phi1b().array() == solved.phi1b().array()).all());
  BOOST_TEST((given.D1().array() == solved.D1().array()).all());
  BOOST_TEST((given.f1().array() == solved.f1().array()).all());
  const RunResult a = simulate(solved, scene.run), b = simulate(given, scene.run);
  BOOST_TEST_REQUIRE(a.ok);
  BOOST_TEST_REQUIRE(a.rows.size() == b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) BOOST_TEST_REQUIRE((a.rows[i].array() == b.rows[i].array()).all());
}

}  // namespace

BOOST_AUTO_TEST_CASE(given_modes_give_the_same_model_and_run) {
  requireSameRun(loadScene(std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/example1.json"));
  const Scene free = freeBeamScene(2e11);
  requireSameRun(free);
  BOOST_TEST(ReducedModel(free.model).structureModes().rigid == 3);
}

BOOST_AUTO_TEST_CASE(modes_of_another_structure_or_corrupted_are_refused) {
  const Scene scene = freeBeamScene(2e11);
  const Modes good = ReducedModel(scene.model).structureModes();
  auto refused = [&](const Modes& m, const std::string& part) {
    try {
      ReducedModel(scene.model, m);
    } catch (const std::invalid_argument& e) {
      BOOST_TEST_INFO(e.what());
      BOOST_TEST(std::string(e.what()).find(part) != std::string::npos);
      return;
    }
    BOOST_ERROR("accepted modes that should be refused (" << part << ")");
  };
  // A stiffer structure of the same mesh: the same mass, so its modes are M-orthonormal here,
  // but 10 % stiffer: phi^T K phi = lambda / 1.1, 0.09 relative, far above 1e-8 (and the
  // round-off floor of this 36-DOF beam, ~1e-13 lambda).
  refused(ReducedModel(freeBeamScene(2.2e11).model).structureModes(), "(phi^T K phi)(4, 4)");
  Modes m = good;
  m.phi *= 1.001;  // phi^T M phi = 1.002 I
  refused(m, "phi^T M phi");
  m = good;
  m.lambda(5) *= 1.0001;  // one eigenvalue off by 1e-4 relative
  refused(m, "(phi^T K phi)(6, 6)");
  m = good;
  m.phi.conservativeResize(m.phi.rows() - 1, Eigen::NoChange);
  refused(m, "expected");
  m = good;
  m.rigid = 4;  // one zero mode more than the 3 rigid ones: mode 4 is flexible, lambda > 0
  refused(m, "eigenvalue 4 of a zero mode");
}
