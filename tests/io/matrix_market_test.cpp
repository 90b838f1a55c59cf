// Tests of matrix_market.hpp: Matrix Market reading/writing and FE models read from files.
#include <boost/test/unit_test.hpp>

#include "common/fixtures.hpp"
#include "flextrack/common/errors.hpp"
#include "flextrack/fe/fe_model.hpp"
#include "flextrack/io/matrix_market.hpp"
#include "flextrack/scene/scene.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <unistd.h>
#include <vector>

using namespace flextrack;
namespace fs = std::filesystem;

namespace {

// A scratch directory per test process.
const fs::path& scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("flextrack_mm_test_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

// Removes the scratch directory when the test process ends.
struct ScratchCleanup {
  ~ScratchCleanup() {
    std::error_code ec;
    fs::remove_all(scratch(), ec);
  }
};
BOOST_TEST_GLOBAL_FIXTURE(ScratchCleanup);

std::string writeText(const std::string& name, const std::string& text) {
  const std::string path = (scratch() / name).string();
  std::ofstream(path) << text;
  return path;
}

// The call throws InputError whose message contains every one of `parts`.
void expectInputError(const std::function<void()>& call, const std::vector<std::string>& parts) {
  try {
    call();
    BOOST_ERROR("no InputError thrown; expected one mentioning " << parts.front());
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const std::string& p : parts) BOOST_TEST(what.find(p) != std::string::npos, "'" << p << "' not in: " << what);
  }
}

Eigen::MatrixXd dense(const Eigen::SparseMatrix<double>& A) { return Eigen::MatrixXd(A); }

}  // namespace

BOOST_AUTO_TEST_CASE(round_trip_is_exact) {
  std::mt19937 gen(12345);
  std::uniform_real_distribution<double> val(-1e6, 1e6);
  std::uniform_int_distribution<int> pick(0, 3);
  Eigen::SparseMatrix<double> A(7, 5);
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 5; ++j)
      if (pick(gen) == 0) t.emplace_back(i, j, val(gen) * std::pow(10.0, pick(gen) * 7 - 10));
  A.setFromTriplets(t.begin(), t.end());
  const std::string path = (scratch() / "random.mtx").string();
  writeMatrixMarket(path, A);
  const Eigen::SparseMatrix<double> B = readMatrixMarket(path);
  BOOST_TEST(B.rows() == 7);
  BOOST_TEST(B.cols() == 5);
  // 17 significant digits identify a double uniquely: the round trip is exact.
  BOOST_TEST((dense(A) - dense(B)).cwiseAbs().maxCoeff() == 0.0);
  BOOST_TEST(B.nonZeros() == A.nonZeros());
  Eigen::SparseMatrix<double> bad = A;
  bad.coeffRef(0, 0) = NAN;
  BOOST_CHECK_THROW(writeMatrixMarket(path, bad), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(reads_symmetric_array_and_integer_files) {
  const std::string sym = writeText("sym.mtx",
                                    "%%MatrixMarket matrix coordinate real symmetric\n"
                                    "% a comment\n\n"
                                    "3 3 4\n"
                                    "1 1 2.0\n"
                                    "2 1 -1e0\n"
                                    "3 2 +0.5\n"
                                    "3 3 4\n");
  Eigen::Matrix3d expected;
  expected << 2, -1, 0, -1, 0, 0.5, 0, 0.5, 4;
  BOOST_TEST((dense(readMatrixMarket(sym)) - expected).cwiseAbs().maxCoeff() == 0.0);

  const std::string arr = writeText("arr.mtx",
                                    "%%MatrixMarket matrix array real general\n"
                                    "2 3\n1\n2\n3\n4\n5\n6\n");
  Eigen::Matrix<double, 2, 3> e2;
  e2 << 1, 3, 5, 2, 4, 6;  // column by column
  BOOST_TEST((dense(readMatrixMarket(arr)) - e2).cwiseAbs().maxCoeff() == 0.0);

  const std::string arrs = writeText("arrs.mtx",
                                     "%%MatrixMarket matrix array real symmetric\n"
                                     "3 3\n2\n-1\n0\n0\n0.5\n4\n");
  BOOST_TEST((dense(readMatrixMarket(arrs)) - expected).cwiseAbs().maxCoeff() == 0.0);

  const std::string integer = writeText("int.mtx",
                                        "%%MatrixMarket Matrix Coordinate Integer General\n"
                                        "2 2 2\n1 1 7\n2 2 -3\n");
  BOOST_TEST((dense(readMatrixMarket(integer)) - Eigen::Vector2d(7, -3).asDiagonal().toDenseMatrix()).norm() == 0.0);
}

BOOST_AUTO_TEST_CASE(each_bad_file_names_file_line_value_and_expectation) {
  auto read = [](const std::string& p) { return [p] { readMatrixMarket(p); }; };
  const std::string head = "%%MatrixMarket matrix coordinate real general\n";
  std::string p;
  p = writeText("banner.mtx", "%%MatrixMarket matrix coordinate complex general\n1 1 1\n1 1 1 0\n");
  expectInputError(read(p), {"banner.mtx", "line 1", "complex", "expected"});
  p = writeText("notmm.mtx", "1 2 3\n");
  expectInputError(read(p), {"notmm.mtx", "line 1", "'1 2 3'", "%%MatrixMarket"});
  p = writeText("empty.mtx", "");
  expectInputError(read(p), {"empty.mtx", "empty"});
  p = writeText("size.mtx", head + "% c\n3 3\n");
  expectInputError(read(p), {"size.mtx", "line 3", "'3 3'", "rows cols entries"});
  p = writeText("fewer.mtx", head + "2 2 3\n1 1 1\n2 2 1\n");
  expectInputError(read(p), {"fewer.mtx", "after 2 entries", "3 were announced at line 2"});
  p = writeText("more.mtx", head + "2 2 1\n1 1 1\n2 2 1\n");
  expectInputError(read(p), {"more.mtx", "line 4", "more entries than the 1 announced"});
  p = writeText("range.mtx", head + "2 2 2\n1 1 1\n3 1 1\n");
  expectInputError(read(p), {"range.mtx", "line 4", "(3, 1)", "rows 1..2"});
  p = writeText("zero.mtx", head + "2 2 1\n0 1 1\n");
  expectInputError(read(p), {"zero.mtx", "line 3", "(0, 1)", "out of range"});
  p = writeText("text.mtx", head + "2 2 1\n1 1 abc\n");
  expectInputError(read(p), {"text.mtx", "line 3", "'abc'", "expected a real"});
  p = writeText("nan.mtx", head + "2 2 1\n1 1 nan\n");
  expectInputError(read(p), {"nan.mtx", "line 3", "'nan'", "finite"});
  p = writeText("inf.mtx", head + "2 2 1\n1 1 -inf\n");
  expectInputError(read(p), {"inf.mtx", "line 3", "'-inf'", "finite"});
  p = writeText("huge.mtx", head + "2 2 1\n1 1 1e400\n");
  expectInputError(read(p), {"huge.mtx", "line 3", "'1e400'"});
  p = writeText("index.mtx", head + "2 2 1\n1.0 1 1\n");
  expectInputError(read(p), {"index.mtx", "line 3", "'1.0'", "integer row index"});
  p = writeText("tokens.mtx", head + "2 2 1\n1 1 1 5\n");
  expectInputError(read(p), {"tokens.mtx", "line 3", "'row col value'"});
  p = writeText("upper.mtx", "%%MatrixMarket matrix coordinate real symmetric\n2 2 1\n1 2 1\n");
  expectInputError(read(p), {"upper.mtx", "line 3", "(1, 2)", "lower triangle"});
  p = writeText("rect.mtx", "%%MatrixMarket matrix coordinate real symmetric\n2 3 1\n1 1 1\n");
  expectInputError(read(p), {"rect.mtx", "line 2", "square", "2 x 3"});
  p = writeText("dup.mtx", head + "2 2 2\n2 1 1\n2 1 5\n");
  expectInputError(read(p), {"dup.mtx", "line 4", "duplicate entry (2, 1)", "line 3"});
  p = writeText("intfield.mtx", "%%MatrixMarket matrix coordinate integer general\n1 1 1\n1 1 1.5\n");
  expectInputError(read(p), {"intfield.mtx", "line 3", "'1.5'", "integer"});
  p = writeText("shortarr.mtx", "%%MatrixMarket matrix array real general\n2 2\n1\n2\n3\n");
  expectInputError(read(p), {"shortarr.mtx", "after 3 entries", "4 were announced"});
  // A size line that would allocate gigabytes of empty columns (fuzz_matrix_market's finding).
  p = writeText("dims.mtx", head + "77777 1342163635 0\n");
  expectInputError(read(p), {"dims.mtx", "line 2", "[0, 1e8]", "77777 x 1342163635"});
  p = writeText("count.mtx", head + "2 2 5\n");
  expectInputError(read(p), {"count.mtx", "line 2", "[0, 4]", "got 5"});
  expectInputError(read((scratch() / "missing.mtx").string()), {"missing.mtx", "cannot open"});
}

BOOST_AUTO_TEST_CASE(fe_model_round_trip) {
  FeModel beam = testBeam2d(8);
  beam.D = Eigen::SparseMatrix<double>(1e-3 * beam.K + 0.1 * beam.M);
  const FeModel truss = makeBoxTruss(3, 1.0, 0.8, [] {
    BeamSection s = testBeamSection();
    s.A = 2e-3;
    return s;
  }(), testBeamSection(), MassKind::Lumped);
  for (const FeModel* m : std::vector<const FeModel*>{&beam, &truss}) {
    const std::string base = (scratch() / m->name).string();
    const bool damped = m->D.has_value();
    writeFeModel(*m, base + "_M.mtx", base + "_K.mtx", base + ".json", damped ? base + "_D.mtx" : "");
    const FeModel r = readFeModel(base + "_M.mtx", base + "_K.mtx", base + ".json", damped ? base + "_D.mtx" : "");
    BOOST_TEST(r.dim == m->dim);
    BOOST_TEST(r.name == m->name);
    BOOST_TEST((r.nodes - m->nodes).cwiseAbs().maxCoeff() == 0.0);
    BOOST_TEST((r.dof - m->dof).cwiseAbs().maxCoeff() == 0);
    BOOST_TEST((dense(r.M) - dense(m->M)).cwiseAbs().maxCoeff() == 0.0);
    BOOST_TEST((dense(r.K) - dense(m->K)).cwiseAbs().maxCoeff() == 0.0);
    BOOST_TEST(r.D.has_value() == damped);
    if (damped) BOOST_TEST((dense(*r.D) - dense(*m->D)).cwiseAbs().maxCoeff() == 0.0);
    BOOST_REQUIRE(r.elements.size() == m->elements.size());
    for (std::size_t e = 0; e < r.elements.size(); ++e) {
      BOOST_TEST(r.elements[e].a == m->elements[e].a);
      BOOST_TEST(r.elements[e].b == m->elements[e].b);
      BOOST_TEST((r.elements[e].kind == m->elements[e].kind));
    }
    // rigid_load = M r of the model as read (r: unit translations along each axis).
    BOOST_REQUIRE(r.rigid_load.rows() == r.numDofs());
    for (int c = 0; c < 3; ++c) {
      Eigen::VectorXd unit = Eigen::VectorXd::Zero(r.numDofs());
      for (int k = 0; k < r.numNodes(); ++k)
        if (r.dof(k, c) >= 0) unit(r.dof(k, c)) = 1;
      BOOST_TEST((r.rigid_load.col(c) - dense(r.M) * unit).cwiseAbs().maxCoeff() <= 1e-13 * dense(r.M).norm());
    }
  }
  BOOST_CHECK_THROW(writeFeModel(beam, "a", "b", "c"), std::invalid_argument);  // D without a path
}

BOOST_AUTO_TEST_CASE(fe_model_checks_name_the_problem) {
  // A 2-DOF model: one node (dim 2) with Ux, Uy. M = diag(2, 3), K = [[4, -1], [-1, 4]].
  const std::string head = "%%MatrixMarket matrix coordinate real general\n";
  const std::string M = writeText("m.mtx", head + "2 2 2\n1 1 2\n2 2 3\n");
  const std::string K = writeText("k.mtx", head + "2 2 4\n1 1 4\n2 1 -1\n1 2 -1\n2 2 4\n");
  auto mesh = [](const std::string& name, const std::string& dofs, const std::string& extra = "") {
    return writeText(name, R"({"dim": 2, "nodes": [[0, 0, 0], [1, 0]], "dofs": )" + dofs + extra + "}");
  };
  const std::string good = mesh("good.json", R"([[0, "Ux", 1], [1, "Uy", 0]])", R"(, "elements": [[0, 1, "bar"]])");
  const FeModel ok = readFeModel(M, K, good);
  BOOST_TEST(ok.dof(0, Ux) == 1);
  BOOST_TEST(ok.dof(1, Uy) == 0);
  BOOST_TEST(ok.dof(0, Uy) == -1);
  BOOST_TEST(ok.elements.size() == 1u);
  BOOST_TEST(ok.name == good);

  auto read = [&](const std::string& m, const std::string& k, const std::string& j, const std::string& d = "") {
    return [=] { readFeModel(m, k, j, d); };
  };
  expectInputError(read(M, K, mesh("n.json", R"([[0, "Ux", 1], [5, "Uy", 0]])")),
                   {"n.json", "dofs[1][0]", "node 5", "0..1"});
  expectInputError(read(M, K, mesh("c.json", R"([[0, "Ux", 1], [1, "Rx", 0]])")),
                   {"c.json", "dofs[1][1]", "\"Rx\"", "\"Rz\""});
  expectInputError(read(M, K, mesh("dupi.json", R"([[0, "Ux", 1], [1, "Uy", 1]])")),
                   {"dupi.json", "dofs[1][2]", "index 1", "dofs[0]"});
  expectInputError(read(M, K, mesh("dupc.json", R"([[0, "Ux", 1], [0, "Ux", 0]])")),
                   {"dupc.json", "dofs[1]", "listed twice"});
  expectInputError(read(M, K, mesh("range.json", R"([[0, "Ux", 1], [1, "Uy", 2]])")),
                   {"range.json", "dofs[1][2]", "index 2", "0..1"});
  expectInputError(read(M, K, mesh("count.json", R"([[0, "Ux", 0]])")),
                   {"m.mtx", "2 x 2", "1 DOFs"});
  expectInputError(read(M, K, mesh("el.json", R"([[0, "Ux", 1], [1, "Uy", 0]])", R"(, "elements": [[0, 1, "truss"]])")),
                   {"el.json", "elements[0][2]", "\"truss\"", "\"beam\" or \"bar\""});
  expectInputError(read(M, K, mesh("eln.json", R"([[0, "Ux", 1], [1, "Uy", 0]])", R"(, "elements": [[0, 3, "bar"]])")),
                   {"eln.json", "elements[0][1]", "node 3"});
  expectInputError(read(M, K, mesh("type.json", R"([[0, "Ux", 1.5], [1, "Uy", 0]])")),
                   {"type.json", "dofs[0][2]", "1.5", "integer"});
  expectInputError(read(M, K, writeText("dim.json", R"({"dim": 4, "nodes": [], "dofs": []})")),
                   {"dim.json", "dim", "expected 2 or 3, got 4"});
  expectInputError(read(M, K, writeText("nodes.json", R"({"dim": 2, "dofs": []})")), {"nodes.json", "nodes", "missing"});
  expectInputError(read(M, K, writeText("z.json", R"({"dim": 2, "nodes": [[0, 0, 1]], "dofs": []})")),
                   {"z.json", "nodes[0][2]", "z = 0"});
  expectInputError(read(M, K, writeText("bad.json", R"({"dim": 2, "nodes": [)")), {"bad.json", "invalid JSON"});

  const std::string Mu = writeText("mu.mtx", head + "2 2 3\n1 1 2\n2 1 0.5\n2 2 3\n");
  expectInputError(read(Mu, K, good), {"mu.mtx", "entry (2, 1)", "not symmetric", "0.5"});
  const std::string Mn = writeText("mn.mtx", head + "2 2 4\n1 1 1\n2 1 2\n1 2 2\n2 2 1\n");
  expectInputError(read(Mn, K, good), {"mn.mtx", "M is not positive definite", "expected > 0"});
  // K = [[1, 2], [2, 1]] has eigenvalues 3 and -1: indefinite.
  const std::string Kn = writeText("kn.mtx", head + "2 2 4\n1 1 1\n2 1 2\n1 2 2\n2 2 1\n");
  expectInputError(read(M, Kn, good), {"kn.mtx", "K is not positive semidefinite", "sigma"});
  const std::string Kd = writeText("kd.mtx", head + "2 2 1\n2 2 -1\n");
  expectInputError(read(M, Kd, good), {"kd.mtx", "entry (2, 2)", "-1", ">= 0"});
  // A singular K (rigid mode) passes: K = [[1, -1], [-1, 1]].
  const std::string Ks = writeText("ks.mtx", head + "2 2 4\n1 1 1\n2 1 -1\n1 2 -1\n2 2 1\n");
  BOOST_CHECK_NO_THROW(readFeModel(M, Ks, good));
  const std::string K3 = writeText("k3.mtx", head + "3 3 1\n1 1 1\n");
  expectInputError(read(M, K3, good), {"k3.mtx", "K is 3 x 3", "2 DOFs"});
  const std::string Dn = writeText("dn.mtx", head + "2 2 2\n1 1 -1\n2 2 1\n");
  expectInputError(read(M, K, good, Dn), {"dn.mtx", "D is not positive semidefinite"});
}

BOOST_AUTO_TEST_CASE(psd_check_passes_free_free_structures) {
  // Rigid-body modes (exact zeros up to round-off) must not be taken for negative eigenvalues.
  const FeModel t = testTruss2d(10);
  const FeModel b = makeBeam(3, 10, 30, testBeamSection(), MassKind::Consistent, BeamEnds::FreeFree);
  for (const FeModel* m : std::vector<const FeModel*>{&t, &b}) {
    const std::string base = (scratch() / ("ff_" + std::to_string(m->dim))).string();
    writeFeModel(*m, base + "_M.mtx", base + "_K.mtx", base + ".json");
    BOOST_CHECK_NO_THROW(readFeModel(base + "_M.mtx", base + "_K.mtx", base + ".json"));
  }
}

namespace {

/// How the pinned-pinned beam of the gravity tests is exported.
enum class Export {
  Full,              ///< free-free M, K; the scene applies the supports
  Constrained,       ///< M, K with the supports already removed, no load file
  ConstrainedLoad,   ///< the same plus "gravity_load": the unit-acceleration loads
};

/// A scene whose structure is a Hermite beam (length L along x, `elements` elements,
/// consistent mass, pinned-pinned: node 0 holds all translations, and Rx in 3D; the last node
/// the transverse translations) read from Matrix Market files exported as `how` says.
/// Gravity g along -y (2D) or -z (3D). Returns the scene path.
std::string pinnedMatrixMarketBeamScene(int dim, double L, int elements, double g, Export how) {
  const FeModel model = makeBeam(dim, L, elements, testBeamSection(), MassKind::Consistent,
                                 how == Export::Full ? BeamEnds::FreeFree : BeamEnds::PinnedPinned);
  const fs::path dir = scratch() / ("mm_sag_" + std::to_string(dim) + "_" + std::to_string(static_cast<int>(how)));
  fs::create_directories(dir);
  writeFeModel(model, (dir / "M.mtx").string(), (dir / "K.mtx").string(), (dir / "mesh.json").string());
  nlohmann::json j;
  j["structure"] = {{"type", "matrix_market"}, {"mass", "M.mtx"}, {"stiffness", "K.mtx"}, {"mesh", "mesh.json"},
                    {"modes", 4}};
  if (how == Export::Full) {
    const nlohmann::json pin = dim == 2 ? nlohmann::json{"Ux", "Uy"} : nlohmann::json{"Ux", "Uy", "Uz", "Rx"};
    const nlohmann::json roller = dim == 2 ? nlohmann::json{"Uy"} : nlohmann::json{"Uy", "Uz"};
    j["structure"]["supports"] = {{{"node", 0}, {"fix", pin}}, {{"node", elements}, {"fix", roller}}};
  }
  if (how == Export::ConstrainedLoad) {
    // The generator's rigid_load is M of the free-free beam times the rigid translations,
    // restricted to the free DOFs: what an FE program exports for unit gravity load cases.
    const Eigen::MatrixXd load = model.rigid_load.leftCols(dim);
    writeMatrixMarket((dir / "gravity_load.mtx").string(), load.sparseView());
    j["structure"]["gravity_load"] = "gravity_load.mtx";
  }
  j["vehicle"] = {{"type", "point_mass"}, {"mass", 100.0}};
  j["rails"] = nlohmann::json::array({{{"nodes", {0, elements}}}});
  j["motion"] = {{"type", "constant_speed"}, {"speed", 10.0}};
  j["loads"] = {{"gravity", dim == 2 ? nlohmann::json{0.0, -g} : nlohmann::json{0.0, 0.0, -g}}};
  j["integrator"] = {{"dt", 1e-3}};
  j["time"] = {{"end", 0.1}};
  const fs::path scene = dir / "scene.json";
  std::ofstream(scene) << j.dump(2);
  return scene.string();
}

/// Midspan sag of the scene's structure under its own weight: K u = F_gravity, solved on the
/// structure's sparse K and gravity load as the scene builds them. Also returns the 2-norm
/// condition number of the bending block of K that carries the load (the transverse
/// translations and bending rotations: Uy, Rz in 2D, Uz, Ry in 3D, for a beam along x).
double midspanSag(const Scene& scene, int elements, double& cond) {
  const FeModel& s = scene.model.structure;
  const Eigen::VectorXd F = gravityLoad(s, scene.model.gravity);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(s.K);
  BOOST_REQUIRE(ldlt.info() == Eigen::Success);
  const Eigen::VectorXd u = ldlt.solve(F);
  const int w = s.dim == 2 ? Uy : Uz, r = s.dim == 2 ? Rz : Ry;
  std::vector<int> bending;
  for (int k = 0; k < s.numNodes(); ++k)
    for (int c : {w, r})
      if (s.dof(k, c) >= 0) bending.push_back(s.dof(k, c));
  const Eigen::MatrixXd K = Eigen::MatrixXd(s.K)(bending, bending);
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K).eigenvalues();
  cond = ev.maxCoeff() / ev.minCoeff();
  return u(s.dof(elements / 2, w));
}

}  // namespace

// A pinned-pinned Hermite beam exported as FULL Matrix Market matrices, its
// supports applied by the scene: the self-weight sag at midspan must be the closed form
// 5 w L^4 / (384 EI), w = rho A g. Consistent (work-equivalent) loads on Hermite elements give
// exact nodal deflections for a uniform load, so only round-off remains: this needs the load
// of the FULL M (the coupling M_fs r_s to the fixed DOFs), which M_ff r_f after the supports
// has lost (the nodes next to the supports get ~13% too little load).
// Tolerance: for a straight beam along x, K and the load have no entries coupling the bending
// DOFs (Uy, Rz in 2D; Uz, Ry in 3D) to the others, so LDLT solves the bending block on its
// own: a backward-stable solve has a relative error of order eps cond(K_b), K_b that block.
// cond(K_b) is computed here (5.4e3 for 10 elements, printed) and the test requires
// 100 eps cond(K_b) <= 1e-9 (a factor 100 over the first-order bound for the growth
// constants of its n = 20 DOFs), so 1e-9 relative is a round-off bound; a lost load share (with
// the load M_ff r_f the sag is 1.4% short) fails it by 7 orders of magnitude.
BOOST_AUTO_TEST_CASE(gravity_sag_of_a_matrix_market_beam_with_scene_supports_is_exact) {
  const double L = 10, g = 9.81, eps = std::numeric_limits<double>::epsilon();
  const int elements = 10;
  const BeamSection sec = testBeamSection();
  const double w = sec.rho * sec.A * g;
  for (int dim : {2, 3}) {
    const double EI = sec.E * (dim == 2 ? sec.Iz : sec.Iy);
    const double exact = -5 * w * std::pow(L, 4) / (384 * EI);
    for (Export how : {Export::Full, Export::ConstrainedLoad, Export::Constrained}) {
      const Scene scene = loadScene(pinnedMatrixMarketBeamScene(dim, L, elements, g, how));
      double cond = 0;
      const double sag = midspanSag(scene, elements, cond);
      BOOST_TEST_MESSAGE("dim " << dim << ", export " << static_cast<int>(how) << ": midspan sag " << sag
                                << " m, closed form " << exact << " m, relative error " << std::abs(sag / exact - 1)
                                << ", cond(K_b) " << cond);
      BOOST_TEST(100 * eps * cond <= 1e-9);
      if (how != Export::Constrained) {
        BOOST_TEST(sag == exact, boost::test_tools::tolerance(1e-9));
      } else {
        // Documented limit (matrix_market.hpp): from a constrained M the coupling to the
        // supports is lost and M r gives the nodes next to them too little load, so the sag
        // is short: 1.4% for 10 elements (0.00085 m of 0.059 m).
        BOOST_TEST(std::abs(sag) < (1 - 1e-2) * std::abs(exact));
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(gravity_load_file_is_checked_and_kept) {
  // The load of the node next to a support: 13% more than M_ff r_f for a consistent mass.
  const FeModel beam = testBeam2d(10);
  const std::string base = (scratch() / "gl").string();
  writeFeModel(beam, base + "_M.mtx", base + "_K.mtx", base + ".json");
  FeModel r = readFeModel(base + "_M.mtx", base + "_K.mtx", base + ".json");
  const Eigen::MatrixXd load = beam.rigid_load.leftCols(2);
  writeMatrixMarket(base + "_F.mtx", load.sparseView());
  readGravityLoad(r, base + "_F.mtx");
  BOOST_REQUIRE(r.rigid_load.rows() == beam.numDofs());
  BOOST_TEST((r.rigid_load - beam.rigid_load).cwiseAbs().maxCoeff() == 0.0);  // 17 digits: exact
  // The free-free share of node 1: m l (1/2 + 1/2) with m l = 27 kg per 1 m element; M_ff r_f
  // misses the coupling 9/70 m l to the pinned node 0 (0.129 of the node's load).
  const double ml = testBeamSection().rho * testBeamSection().A * 1.0;
  BOOST_TEST(r.rigid_load(beam.dof(1, Uy), 1) == ml, boost::test_tools::tolerance(1e-14));
  FeModel plain = readFeModel(base + "_M.mtx", base + "_K.mtx", base + ".json");
  BOOST_TEST(plain.rigid_load(beam.dof(1, Uy), 1) == ml * (1 - 9.0 / 70), boost::test_tools::tolerance(1e-14));

  const std::string head = "%%MatrixMarket matrix array real general\n";
  expectInputError([&] { readGravityLoad(r, base + "_M.mtx"); },
                   {"gl_M.mtx", "the gravity load is 30 x 30", "expected 30 x 2", "one column per axis (x, y)"});
  expectInputError([&] { readGravityLoad(r, writeText("short.mtx", head + "2 2\n1\n2\n3\n4\n")); },
                   {"short.mtx", "the gravity load is 2 x 2", "expected 30 x 2"});
  expectInputError([&] { readGravityLoad(r, writeText("nan.mtx", head + "1 1\nnan\n")); },
                   {"nan.mtx", "line 3", "expected a finite real value, got 'nan'"});
  BOOST_CHECK_THROW(readGravityLoad(r, (scratch() / "no_such_load.mtx").string()), std::runtime_error);
  BOOST_TEST((r.rigid_load - beam.rigid_load).cwiseAbs().maxCoeff() == 0.0);  // a failed read changes nothing
}
