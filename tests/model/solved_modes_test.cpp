// The scene reader's mechanism check solves the structure's lowest modes; the build takes them
// instead of solving again (ModelSpec::structure_solved), but only for the K and M they were
// solved for (matrixFingerprint). At 1e6 DOFs the second solve was a factorisation and a
// Lanczos run of its own (docs/benchmarks.md).

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <string>

#include "flextrack/reduction/modal.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"

namespace {

using namespace flextrack;

/// A pinned 2D beam of 400 elements (1200 DOFs less the supports: the sparse solve) under a
/// moving mass, keeping `modes` modes.
std::string beamScene(int modes) {
  return R"({
  "structure": {"type": "beam", "length": 20.0, "elements": 400, "E": 2.1e11, "A": 0.1, "I": 0.01,
                "mass_per_length": 1000.0, "modes": )" + std::to_string(modes) + R"(},
  "vehicle": {"type": "point_mass", "mass": 1000.0},
  "motion": {"type": "constant_speed", "speed": 20.0},
  "integrator": {"type": "generalized_alpha", "dt": 1e-3},
  "time": {"end": "exit"},
  "output": {"samples": 10, "probes": [{"label": "mid", "rail": 0, "fraction": 0.5}]}
})";
}

/// max_j |a_j - b_j| / b_j.
double relativeDifference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return ((a - b).array() / b.array()).abs().maxCoeff();
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_build_takes_the_modes_the_scene_check_solved) {
  for (int m1 : {4, 12}) {  // fewer than the check's 6 (it solves 6, the build takes 4) and more
    const Scene scene = parseScene(beamScene(m1), "beam.json");
    BOOST_REQUIRE(scene.model.structure_solved);
    BOOST_TEST(scene.model.structure_solved->modes.lambda.size() == std::max(6, m1));
    const ReducedModel model(scene.model);
    BOOST_TEST(model.structureModesReused());
    BOOST_REQUIRE_EQUAL(model.m1(), m1);
    // Against an eigen-solve of its own: the two Lanczos runs (for 6 or 12 vectors) agree to
    // their convergence tolerance, 1e-12 on the Ritz values (modal.cpp); the stored lambda are
    // phi^T K phi, each within its round-off floor (Modes::lambda_roundoff) of the exact
    // quotient, so the two may differ by the sum of their floors (plus 1e-12 lambda).
    const Modes own = lowestModes(scene.model.structure, m1);
    const Modes& got = model.structureModes();
    for (int j = 0; j < m1; ++j)
      BOOST_TEST(std::abs(got.lambda(j) - own.lambda(j)) <=
                     got.lambda_roundoff(j) + own.lambda_roundoff(j) + 1e-12 * own.lambda(j),
                 "mode " << j + 1 << ": " << got.lambda(j) << " vs " << own.lambda(j) << ", floors "
                         << got.lambda_roundoff(j) << ", " << own.lambda_roundoff(j));
    BOOST_TEST(model.structureModes().rigid_source == own.rigid_source);
  }
}

BOOST_AUTO_TEST_CASE(a_structure_changed_after_the_solve_is_solved_anew) {
  Scene scene = parseScene(beamScene(6), "beam.json");
  const Eigen::VectorXd before = scene.model.structure_solved->modes.lambda;
  scene.model.structure.K *= 4.0;  // omega doubles
  const ReducedModel model(scene.model);
  BOOST_TEST(!model.structureModesReused());
  // Scaling K by 4 (a power of 2) scales the exact quotients exactly; the floors bound the rest.
  const Modes& got = model.structureModes();
  const Eigen::VectorXd& floor_before = scene.model.structure_solved->modes.lambda_roundoff;
  for (int j = 0; j < 6; ++j)
    BOOST_TEST(std::abs(got.lambda(j) - 4.0 * before(j)) <=
               got.lambda_roundoff(j) + 4.0 * floor_before(j) + 1e-12 * got.lambda(j));
  BOOST_TEST(relativeDifference(got.lambda, 4.0 * before) < 1e-3);  // and not the unscaled ones
}

BOOST_AUTO_TEST_CASE(the_fingerprint_sees_one_bit_of_one_value) {
  const Scene scene = parseScene(beamScene(6), "beam.json");
  Eigen::SparseMatrix<double> K = scene.model.structure.K;
  const Eigen::SparseMatrix<double>& M = scene.model.structure.M;
  const std::uint64_t f = matrixFingerprint(K, M);
  BOOST_TEST(matrixFingerprint(Eigen::SparseMatrix<double>(K), M) == f);  // a copy
  K.valuePtr()[K.nonZeros() / 2] = std::nextafter(K.valuePtr()[K.nonZeros() / 2], 1e300);
  BOOST_TEST(matrixFingerprint(K, M) != f);
  BOOST_TEST(matrixFingerprint(M, scene.model.structure.K) != f);  // the order of the two matrices
}
