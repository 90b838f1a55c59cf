// Models from FE codes (structure.type "nastran_dmig", "abaqus_matrix"; docs/own-model.md):
// the 10-element pinned beam of tools/dev/fe_code_fixtures.py, exported as a NASTRAN DMIG punch
// (g-set with the supports in the scene; a-set with the PAX gravity load) and as Abaqus
// matrix output, against flextrack's built-in beam it was written from:
//   - the matrices entry by entry, to the precision of the printed digits,
//   - the lowest modes, to a first-order perturbation bound of those digits,
//   - the crossing (probe and wheel-force histories), to the phase drift that bound allows;
// a small-field punch written here from the built-in model (4-5 significant digits, NASTRAN's
// implied exponents "1.2346+8", values abutting the field before); a 3D box truss through both
// formats; a rail with its own beam elements. Malformed files: fe_import_errors_test.cpp.
#include <boost/test/unit_test.hpp>

#include "common/fe_import_common.hpp"

using namespace fe_import;

BOOST_AUTO_TEST_CASE(dmig_g_set_with_scene_supports_matches_the_builtin_beam) {
  compareWithBuiltin(parse(importedScene(dmigG())), kLargeFieldDigits);
}

BOOST_AUTO_TEST_CASE(dmig_a_set_with_pax_gravity_matches_the_builtin_beam) {
  json st = {{"type", "nastran_dmig"},  {"punch", "beam_a.pch"},          {"bulk", "beam.bdf"},
             {"gravity_load", {{"dmig", "PAX"}}}, {"rho_l", 20000.0}, {"rigid_body_modes", 0}};
  compareWithBuiltin(parse(importedScene(st)), kLargeFieldDigits);
}

BOOST_AUTO_TEST_CASE(abaqus_matrix_input_matches_the_builtin_beam) {
  compareWithBuiltin(parse(importedScene(abaqus())), kExactDigits);
}

// Without PAX the a-set model's gravity load is M_aa r: the coupling to the fixed DOFs is lost
// (docs/own-model.md). The load at the DOFs next to a support differs; the test that PAX is
// read (above) would not see a reader that ignored it unless this differs.
BOOST_AUTO_TEST_CASE(dmig_a_set_without_pax_loses_the_support_coupling) {
  json st = {{"type", "nastran_dmig"}, {"punch", "beam_a.pch"}, {"bulk", "beam.bdf"}, {"rho_l", 20000.0}};
  const Scene s = parse(importedScene(st));
  const Scene b = parse(builtinScene());
  const double d = (s.model.structure.rigid_load - b.model.structure.rigid_load).cwiseAbs().maxCoeff();
  BOOST_TEST(d > 1e-3 * b.model.structure.rigid_load.cwiseAbs().maxCoeff());
}

namespace {

// A NASTRAN real in 8 columns with the implied exponent ("-1.235+8"), the most digits that fit.
std::string nastran8(double v) {
  for (int p = 6; p >= 0; --p) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*E", p, v);
    std::string s(buf);
    const auto e = s.find('E');
    std::string mant = s.substr(0, e), ex = s.substr(e + 1);
    const char sign = ex[0];
    ex = ex.substr(1);
    while (ex.size() > 1 && ex[0] == '0') ex.erase(0, 1);
    if (mant.find('.') == std::string::npos) mant += ".";
    const std::string out = mant + sign + ex;
    if (out.size() <= 8) return std::string(8 - out.size(), ' ') + out;
  }
  throw std::logic_error("cannot write in 8 columns");
}

std::string field8(const std::string& s) { return s.size() >= 8 ? s : std::string(8 - s.size(), ' ') + s; }

// The built-in beam (before supports: makeBeam free-free is not reachable from a scene, so the
// supported model plus the Dirichlet rows it dropped are not needed: the a-set is written) as
// a small-field DMIG punch, two rows per card line; returns the largest relative rounding.
double writeSmallFieldPunch(const FeModel& m, const std::string& path) {
  std::vector<std::pair<int, int>> label(m.numDofs());
  const int code[6] = {1, 2, 3, 4, 5, 6};
  for (int k = 0; k < m.numNodes(); ++k)
    for (int c = 0; c < 6; ++c)
      if (m.dof(k, c) >= 0) label[m.dof(k, c)] = {1001 + k, code[c]};
  double worst = 0;
  std::ostringstream out;
  out << "$ small-field DMIG written by fe_import_test\n";
  for (const auto& [name, A] : {std::pair<std::string, const Eigen::SparseMatrix<double>*>{"KAAX", &m.K},
                                {"MAAX", &m.M}}) {
    const Eigen::MatrixXd D(*A);
    out << "DMIG    " << std::string(name + "    ").substr(0, 8) << field8("0") << field8("6") << field8("1") << "\n";
    for (int j = 0; j < m.numDofs(); ++j) {
      out << "DMIG    " << std::string(name + "    ").substr(0, 8) << field8(std::to_string(label[j].first))
          << field8(std::to_string(label[j].second)) << "        ";
      int on_line = 1;  // the first row goes on the card line (fields 6-9)
      for (int i = 0; i <= j; ++i) {
        if (D(i, j) == 0) continue;
        const std::string v = nastran8(D(i, j));
        std::string cpy = v;
        const auto sgn = cpy.find_first_of("+-", cpy.find_first_not_of(" +-"));
        cpy.insert(sgn, "E");
        worst = std::max(worst, std::abs(std::stod(cpy) - D(i, j)) / std::abs(D(i, j)));
        if (on_line == 2) {
          out << "\n        ";
          on_line = 0;
        }
        out << field8(std::to_string(label[i].first)) << field8(std::to_string(label[i].second)) << v << "        ";
        ++on_line;
      }
      out << "\n";
    }
  }
  writeFile(path, out.str());
  return worst;
}

}  // namespace

BOOST_AUTO_TEST_CASE(small_field_dmig_with_implied_exponents) {
  const Scene b = parse(builtinScene());
  const std::string dir = tempDir();
  const double eps = writeSmallFieldPunch(b.model.structure, dir + "small.pch");
  BOOST_TEST_MESSAGE("small field: largest relative rounding of a value " << eps);
  BOOST_TEST(eps <= 5e-4);  // at least 4 significant digits in 8 columns ("-1.235+8")
  std::filesystem::copy_file(kFixtures + "beam.bdf", dir + "beam.bdf", std::filesystem::copy_options::overwrite_existing);
  json st = {{"type", "nastran_dmig"}, {"punch", "small.pch"}, {"bulk", "beam.bdf"}, {"rho_l", 20000.0}};
  json j = importedScene(st);
  const Scene s = parseScene(j.dump(), dir + "scene.json");
  const FeModel& mi = s.model.structure;
  const FeModel& mb = b.model.structure;
  // Each entry rounded by at most eps of itself; the modes within the bound that follows.
  checkSameMatricesAndModes(mi, mb, eps, 6);
}


// ---------------------------------------------------------------- a 3D model

namespace {

// The same as Abaqus matrix output (17 digits, upper triangle) with a *NODE block, and the
// gravity load as a Matrix Market n x dim file in the imported DOF order (ascending label,
// then component: the order of `label`, node-major as the built-in model numbers its DOFs).
void writeAbaqusA(const FeModel& m, const std::string& k, const std::string& mass, const std::string& inp,
                  const std::string& load) {
  const auto label = labelsOf(m);
  for (int i = 1; i < m.numDofs(); ++i) BOOST_REQUIRE(label[i - 1] < label[i]);
  for (const auto& [path, A] : {std::pair<std::string, const Eigen::SparseMatrix<double>*>{k, &m.K}, {mass, &m.M}}) {
    const Eigen::MatrixXd D(*A);
    std::ostringstream out;
    out << "** written by fe_import_test\n";
    for (int i = 0; i < m.numDofs(); ++i)
      for (int j = i; j < m.numDofs(); ++j)
        if (D(i, j) != 0) {
          char b[128];
          std::snprintf(b, sizeof b, "%lld, %d, %lld, %d, %.17g\n", label[i].first, label[i].second, label[j].first,
                        label[j].second, D(i, j));
          out << b;
        }
    writeFile(path, out.str());
  }
  std::ostringstream n;
  n << "*HEADING\n written by fe_import_test\n*NODE, NSET=ALL\n";
  for (int kk = 0; kk < m.numNodes(); ++kk) {
    char b[128];
    std::snprintf(b, sizeof b, "%d, %.17g, %.17g, %.17g\n", 1001 + kk, m.nodes(kk, 0), m.nodes(kk, 1), m.nodes(kk, 2));
    n << b;
  }
  n << "*ELEMENT, TYPE=B31\n";
  writeFile(inp, n.str());
  std::ostringstream l;
  l << "%%MatrixMarket matrix array real general\n" << m.numDofs() << " " << m.dim << "\n";
  for (int c = 0; c < m.dim; ++c)
    for (int i = 0; i < m.numDofs(); ++i) {
      char b[64];
      std::snprintf(b, sizeof b, "%.17g\n", m.rigid_load(i, c));
      l << b;
    }
  writeFile(load, l.str());
}

}  // namespace

BOOST_AUTO_TEST_CASE(box_truss_3d_through_dmig_and_abaqus) {
  const std::string dir = tempDir();
  const Scene builtin = parseScene(transporterScene().dump(), std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/t.json");
  const FeModel& m = builtin.model.structure;
  BOOST_TEST_MESSAGE("box truss: " << m.numNodes() << " nodes, " << m.numDofs() << " free DOFs");
  writeDmigA(m, dir + "truss.pch", dir + "truss.bdf");
  json dmig = {{"type", "nastran_dmig"}, {"punch", "truss.pch"}, {"bulk", "truss.bdf"}, {"gravity_load", {{"dmig", "PAX"}}}};
  const std::vector<std::string> cols{"truss_midspan_left_uz", "truss_mid_bottom_uz", "payload_ux", "F_w"};
  compareScenes(parseScene(importedTransporter(builtin, dmig).dump(), dir + "t.json"), builtin, kLargeFieldDigits,
                cols, 10);
  writeAbaqusA(m, dir + "truss_STIF1.mtx", dir + "truss_MASS1.mtx", dir + "truss.inp", dir + "truss_g.mtx");
  json abq = {{"type", "abaqus_matrix"}, {"stiffness", "truss_STIF1.mtx"}, {"mass", "truss_MASS1.mtx"},
              {"input", "truss.inp"}, {"gravity_load", {{"matrix_market", "truss_g.mtx"}}}};
  // 17 digits: the model's own doubles, read back exactly.
  compareScenes(parseScene(importedTransporter(builtin, abq).dump(), dir + "t.json"), builtin, 0, cols, 10);
}

// The example scenes shipped with the fixtures (docs/own-model.md) read and give the built-in
// beam's first frequency, and its static midspan deflection under self-weight: 5 q l^4 /
// (384 EI) for a pinned beam, which Hermite elements with the consistent load give exactly at
// the nodes (q = 9810 N/m, l = 20 m, EI = 2.1e9 N m^2: 0.00973214 m).
BOOST_AUTO_TEST_CASE(shipped_example_scenes) {
  const Scene builtin = parse(builtinScene());
  for (const char* name : {"example1_dmig.json", "example1_abaqus.json"}) {
    std::ifstream in(kFixtures + name);
    std::stringstream ss;
    ss << in.rdbuf();
    const Scene s = parseScene(ss.str(), kFixtures + name);
    BOOST_TEST(s.scales.omega1 == builtin.scales.omega1, boost::test_tools::tolerance(1e-8));
    BOOST_TEST(s.scales.structure_mass == 20000.0, boost::test_tools::tolerance(1e-9));
    // The static deflection at the midspan node (label 1006, index 5): K u = F.
    const FeModel& m = s.model.structure;
    const Eigen::VectorXd F = gravityLoad(m, Eigen::Vector3d(0, -9.81, 0));
    const Eigen::VectorXd u = Eigen::MatrixXd(m.K).ldlt().solve(F);
    const double w = u(m.dof(5, Uy));
    const double exact = -5 * 9810.0 * std::pow(20.0, 4) / (384 * 2.1e9);
    // 10 printed digits of K and of the PAX load (DMIG), times the condition of this solve
    // for the deflection (a sum of positive contributions: no cancellation), 1e-8.
    BOOST_TEST(w == exact, boost::test_tools::tolerance(1e-8));
  }
}


BOOST_AUTO_TEST_CASE(rail_beam_on_a_model_without_rotations) {
  const std::string dir = tempDir();
  // Bar stiffness EA [N] and shear stiffness k h [N] (2 m elements), lumped mass per node and
  // direction [kg].
  const double EAs = 1e9, kys = 2e8, ms = 50;
  std::ostringstream k, m, inp;
  inp << "*NODE\n";
  for (int n = 1; n <= 11; ++n) {
    inp << n << ", " << 2.0 * (n - 1) << ", 0.\n";
    for (int c = 1; c <= 2; ++c) m << n << "," << c << "," << n << "," << c << ", " << ms << "\n";
    const double diag = (n == 1 || n == 11 ? 1 : 2) * EAs / 2.0;
    k << n << ",1," << n << ",1, " << diag << "\n";
    k << n << ",2," << n << ",2, " << diag * kys / EAs << "\n";
    if (n > 1) k << n << ",1," << n - 1 << ",1, " << -EAs / 2.0 << "\n";
    if (n > 1) k << n << ",2," << n - 1 << ",2, " << -kys / 2.0 << "\n";
  }
  writeFile(dir + "solid_K.mtx", k.str());
  writeFile(dir + "solid_M.mtx", m.str());
  writeFile(dir + "solid.inp", inp.str());
  json j = importedScene(abaqus(dir + "solid_K.mtx", dir + "solid_M.mtx", dir + "solid.inp"));
  j["structure"]["supports"] = json::array({{{"node", 1}, {"fix", {"Ux", "Uy"}}}, {{"node", 11}, {"fix", {"Uy"}}}});
  json path = json::array();
  for (int n = 1; n <= 11; ++n) path.push_back(n);
  j["rails"] = json::array({{{"path", path},
                             {"beam", {{"E", 2.1e11}, {"A", 0.1}, {"I", 0.01}, {"mass_per_length", 1000.0}}}}});
  const Scene imported = parseScene(j.dump(), dir + "scene.json");
  const FeModel& mi = imported.model.structure;

  // Expected: built-in beam + solid.
  const Scene builtin = parse(builtinScene());
  FeModel expected = builtin.model.structure;
  Eigen::MatrixXd K(expected.K), M(expected.M);
  Eigen::MatrixX3d load = expected.rigid_load;
  for (int n = 0; n < 11; ++n) {
    for (int c = 0; c < 2; ++c) {
      const int d = expected.dof(n, c);
      if (d < 0) continue;
      M(d, d) += ms;
      load(d, c) += ms;  // lumped: no coupling
    }
    for (int c = 0; c < 2 && n < 10; ++c) {  // bar (Ux) and shear spring (Uy) n -> n + 1
      const double kk = (c == 0 ? EAs : kys) / 2.0;
      const int u = expected.dof(n, c), v = expected.dof(n + 1, c);
      if (u >= 0) K(u, u) += kk;
      if (v >= 0) K(v, v) += kk;
      if (u >= 0 && v >= 0) K(u, v) += -kk, K(v, u) += -kk;
    }
  }
  expected.K = K.sparseView();
  expected.M = M.sparseView();
  expected.rigid_load = load;
  // The two sums differ only in their order: 1 ulp of an entry (no cancellation: the beam's
  // and the bar's axial terms have the same signs).
  const double eps = 1e-15;
  BOOST_TEST(worstEntry(mi.K, mi, expected.K, expected) <= eps);
  BOOST_TEST(worstEntry(mi.M, mi, expected.M, expected) <= eps);
  BOOST_TEST(imported.scales.structure_mass == 20000.0 + 11 * ms, boost::test_tools::tolerance(1e-12));

  writeFeModel(expected, dir + "exp_M.mtx", dir + "exp_K.mtx", dir + "exp_mesh.json");
  Eigen::SparseMatrix<double> L = Eigen::MatrixXd(load.leftCols(2)).sparseView();
  writeMatrixMarket(dir + "exp_g.mtx", L);
  json r = builtinScene();
  r["structure"] = {{"type", "matrix_market"}, {"mass", "exp_M.mtx"}, {"stiffness", "exp_K.mtx"},
                    {"mesh", "exp_mesh.json"}, {"gravity_load", "exp_g.mtx"}, {"rho_l", 20000.0 + 11 * ms},
                    {"modes", 6}, {"damping", {{"modal_ratio", 0.01}}}};
  r["rails"] = json::array({{{"nodes", {0, 10}}}});
  const Scene reference = parseScene(r.dump(), dir + "reference.json");
  compareScenes(imported, reference, eps, {"midspan", "quarter", "F_w"}, 6);
}
