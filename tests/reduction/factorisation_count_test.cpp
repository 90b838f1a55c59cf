// How many sparse Cholesky factorisations reading and reducing a large structure costs
// (SparseCholesky::factorizationsAttempted). Each is a full pass of fill-in at 1e6 DOFs (8-17 s
// in docs/benchmarks.md). Before: four for a supported matrix_market structure (readFeModel's
// checks of M and of K + sigma M, the scene's mechanism check, the build's eigen-solve); now
// two: M's check and the one eigen-solve, whose factorisation of K_ff is also the test of K.

#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <string>

#include "flextrack/common/errors.hpp"
#include "flextrack/fe/fe_model.hpp"
#include "flextrack/io/matrix_market.hpp"
#include "flextrack/reduction/modal.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/linalg/sparse_cholesky.hpp"

namespace {

using namespace flextrack;
namespace fs = std::filesystem;

/// An unsupported 2D beam of 400 elements (1203 DOFs: the sparse eigen-solve) written as
/// Matrix Market + mesh under BINARY_DIR/factorisation_count_test/NAME, with K replaced by
/// K - shift M; returns the directory.
fs::path writeBeam(const std::string& name, double shift) {
  BeamSection s;
  s.E = 2.1e11;
  s.A = 0.1;
  s.Iz = 0.01;
  s.rho = 1e4;
  FeModel beam = makeBeam(2, 20.0, 400, s, MassKind::Consistent, BeamEnds::FreeFree, Eigen::Vector3d::Zero(),
                          Eigen::Vector3d::UnitX());
  beam.K -= shift * beam.M;
  const fs::path d = fs::path(FLEXTRACK_BINARY_DIR) / "factorisation_count_test" / name;
  fs::create_directories(d);
  writeFeModel(beam, (d / "M.mtx").string(), (d / "K.mtx").string(), (d / "mesh.json").string());
  return d;
}

/// The beam pinned at both ends (node 0 and node 400) as a matrix_market structure under a
/// moving mass, 8 modes.
std::string sceneFor(const fs::path& d) {
  return R"({
  "structure": {"type": "matrix_market", "mass": ")" + (d / "M.mtx").string() + R"(", "stiffness": ")" +
         (d / "K.mtx").string() + R"(", "mesh": ")" + (d / "mesh.json").string() + R"(",
                "supports": [{"node": 0, "fix": ["Ux", "Uy"]}, {"node": 400, "fix": ["Uy"]}], "modes": 8},
  "vehicle": {"type": "point_mass", "mass": 1000.0},
  "rails": [{"nodes": [0, 400]}],
  "motion": {"type": "constant_speed", "speed": 20.0},
  "integrator": {"type": "generalized_alpha", "dt": 1e-3},
  "time": {"end": "exit"},
  "output": {"samples": 10, "probes": [{"label": "mid", "rail": 0, "fraction": 0.5}]}
})";
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_structure_is_factorised_once_besides_its_mass_check) {
  const fs::path d = writeBeam("sound", 0.0);
  // readFeModel by itself (the library's reader for callers without an eigen-solve): M and
  // K + sigma M, two factorisations.
  long before = SparseCholesky::factorizationsAttempted();
  readFeModel((d / "M.mtx").string(), (d / "K.mtx").string(), (d / "mesh.json").string());
  BOOST_TEST(SparseCholesky::factorizationsAttempted() - before == 2);

  before = SparseCholesky::factorizationsAttempted();
  const Scene scene = parseScene(sceneFor(d), (d / "scene.json").string());
  const ReducedModel model(scene.model);
  BOOST_TEST(model.structureModesReused());
  BOOST_TEST(SparseCholesky::factorizationsAttempted() - before == 2);  // M's check, K_ff of the eigen-solve
}

// The K test the reader leaves to the eigen-solve is not weaker but stricter. K - 2 lambda_1 M
// (lambda_1 of the pinned beam, about 1.3e3 rad^2/s^2) has the eigenvalues -2 lambda_1 in the
// free beam's rigid directions and -lambda_1 once pinned, with a positive diagonal. readFeModel's
// own test, the Cholesky of K + sigma M with sigma = 1e-8 max K_ii / M_ii (about 1e5 here),
// accepts it; the scene refuses it through the eigen-solve's factorisation of K_ff, naming the
// structure and what was expected.
BOOST_AUTO_TEST_CASE(an_indefinite_stiffness_is_still_refused) {
  const fs::path sound = writeBeam("sound_for_lambda", 0.0);
  const Scene s0 = parseScene(sceneFor(sound), (sound / "scene.json").string());
  const double lambda1 = lowestModes(s0.model.structure, 1).lambda(0);
  const fs::path d = writeBeam("indefinite", 2.0 * lambda1);
  BOOST_CHECK_NO_THROW(readFeModel((d / "M.mtx").string(), (d / "K.mtx").string(), (d / "mesh.json").string()));
  try {
    parseScene(sceneFor(d), (d / "scene.json").string());
    BOOST_FAIL("an indefinite K was accepted");
  } catch (const InputError& e) {
    const std::string what = e.what();
    BOOST_TEST_MESSAGE(what);
    BOOST_TEST(what.find("structure") != std::string::npos);
    BOOST_TEST(what.find("expected K positive semidefinite") != std::string::npos);
  }
}
