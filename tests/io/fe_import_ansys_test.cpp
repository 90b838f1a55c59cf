// Models from ANSYS (structure.type "ansys_hbmat"; docs/scene-format.md): the 10-element pinned
// beam of tools/dev/fe_code_fixtures.py as HBMAT writes it (Harwell-Boeing RSA stiffness in HBMAT's
// (I14) (I14) (d25.15), mass in (16I5) (16I5) (1P,3E26.16), both in a solver equation order that
// is not the node order, the mapping files, the NBLOCK of a .cdb file), against flextrack's
// built-in beam it was written from, as fe_import_test.cpp does for NASTRAN and Abaqus:
//   - the matrices entry by entry, to the precision of the printed digits,
//   - the lowest modes, to a first-order perturbation bound of those digits,
//   - the crossing (probe and wheel-force histories), to the phase drift that bound allows;
// the built-in model written here in other Fortran formats (a scale factor with F editing, no
// comma after 1P) and its nodes as N commands; the box truss's gravity load from the stiffness
// file's right-hand side (gravity_load {"rhs": g}); then each malformed input (a bad Fortran format,
// counts that disagree, an unsymmetric type, an entry above the diagonal, a bad value, a missing
// mapping equation, an unknown DOF label, mappings that disagree, NBLOCK errors, a rotated node).
#include <boost/test/unit_test.hpp>

#include "common/fe_import_common.hpp"

using namespace fe_import;

namespace {

// The stiffness is printed in D25.15, "0.105000000000000D+11": 15 significant digits of a
// mantissa in [0.1, 1), so half a unit of the 15th digit is at most 0.5e-15 / 0.1 = 5e-15 of the
// value; plus the rounding of the decimal to a double when read (2^-53 = 1.1e-16). The mass is
// printed with 17 significant digits (1PE26.16): the double itself, as the Abaqus fixture
// (kExactDigits). The larger of the two bounds both.
constexpr double kHbmatDigits = 5e-15 + 1.2e-16;

json ansys(const std::string& k = "beam_stiff.matrix", const std::string& m = "beam_mass.matrix",
           const std::string& input = "beam.cdb", const std::string& mapping = "") {
  json j = {{"type", "ansys_hbmat"}, {"stiffness", k}, {"mass", m}, {"input", input}, {"supports", kPinned}};
  if (!mapping.empty()) j["mapping"] = mapping;
  return j;
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

namespace {

// The error of a scene with the stiffness `k` (and its mapping given explicitly: a patched
// copy has no Fname.mapping next to it).
std::string errorWithK(const std::string& k) {
  return errorOf(importedScene(ansys(k, "beam_mass.matrix", "beam.cdb", kFixtures + "beam_stiff.mapping")));
}

}  // namespace

BOOST_AUTO_TEST_CASE(hbmat_matches_the_builtin_beam) {
  // Default mappings: beam_stiff.mapping and beam_mass.mapping, next to their matrices.
  compareWithBuiltin(parse(importedScene(ansys())), kHbmatDigits);
}

// ---------------------------------------------------------------- other Fortran formats

namespace {

// Column-compressed lower triangle of A (1-based pointers and row indices).
void lowerCsc(const Eigen::MatrixXd& A, std::vector<long long>& ptr, std::vector<long long>& ind,
              std::vector<double>& val) {
  ptr = {1};
  ind.clear();
  val.clear();
  for (int j = 0; j < A.cols(); ++j) {
    for (int i = j; i < A.rows(); ++i)
      if (A(i, j) != 0) {
        ind.push_back(i + 1);
        val.push_back(A(i, j));
      }
    ptr.push_back(static_cast<long long>(ind.size()) + 1);
  }
}

template <class W>
std::vector<std::string> lines(std::size_t n, int per, W w) {
  std::vector<std::string> out;
  for (std::size_t k = 0; k < n; k += static_cast<std::size_t>(per)) {
    std::string l;
    for (std::size_t c = k; c < std::min(n, k + static_cast<std::size_t>(per)); ++c) l += w(c);
    out.push_back(l);
  }
  return out;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// A as an RSA file: integers in (8I10); values by `value` (per per line) under VALFMT `valfmt`.
// Returns the largest relative difference between the value read back as the text says (the
// caller's `exact`) and A.
template <class V>
void writeHb(const std::string& path, const Eigen::MatrixXd& A, const std::string& valfmt, int per, V value) {
  std::vector<long long> ptr, ind;
  std::vector<double> val;
  lowerCsc(A, ptr, ind, val);
  auto i10 = [](long long v) {
    char b[16];
    std::snprintf(b, sizeof b, "%10lld", v);
    return std::string(b);
  };
  const auto pl = lines(ptr.size(), 8, [&](std::size_t k) { return i10(ptr[k]); });
  const auto il = lines(ind.size(), 8, [&](std::size_t k) { return i10(ind[k]); });
  const auto vl = lines(val.size(), per, [&](std::size_t k) { return value(val[k]); });
  char b[256];
  std::ostringstream out;
  out << "written by fe_import_ansys_test\n";
  std::snprintf(b, sizeof b, "%14zu%14zu%14zu%14zu%14d\n", pl.size() + il.size() + vl.size(), pl.size(), il.size(),
                vl.size(), 0);
  out << b;
  std::snprintf(b, sizeof b, "RSA%11s%14d%14d%14zu%14d\n", "", static_cast<int>(A.rows()), static_cast<int>(A.cols()),
                val.size(), 0);
  out << b;
  std::snprintf(b, sizeof b, "%-16s%-16s%-20s%-20s\n", "(8I10)", "(8I10)", valfmt.c_str(), valfmt.c_str());
  out << b;
  for (const auto* block : {&pl, &il, &vl})
    for (const std::string& l : *block) out << l << "\n";
  writeFile(path, out.str());
}

}  // namespace

BOOST_AUTO_TEST_CASE(other_fortran_formats_and_n_commands) {
  // The built-in beam (its free DOFs: the supported model) with labels 1001 + node and the
  // equations in flextrack's own order; the stiffness in (1P4D20.12) (13 significant digits,
  // no comma after the scale factor), the mass in (1P,3F25.10): on output 1P multiplies an F
  // value by 10, on input a value without an exponent is divided by 10 (Fortran 2008, 10.8.5).
  const Scene b = parse(builtinScene());
  const FeModel& mb = b.model.structure;
  const std::string dir = tempDir();
  double eps = 0;  // the largest relative rounding of a written value, measured from the text
  writeHb(dir + "k.matrix", Eigen::MatrixXd(mb.K), "(1P4D20.12)", 4, [&](double v) {
    std::string s = fmt("%20.12E", v);
    eps = std::max(eps, std::abs(std::stod(s) - v) / std::abs(v));
    s[s.find('E')] = 'D';
    return s;
  });
  writeHb(dir + "m.matrix", Eigen::MatrixXd(mb.M), "(1P,3F25.10)", 3, [&](double v) {
    const std::string s = fmt("%25.10f", 10 * v);
    eps = std::max(eps, std::abs(std::stod(s + "e-1") - v) / std::abs(v));  // one rounding, as read
    return s;
  });
  BOOST_TEST_MESSAGE("other formats: largest relative rounding of a value " << eps);
  // 13 significant digits of K, d.dddddddddddd: 0.5e-12 of a mantissa >= 1; M's smallest
  // entry, 57.1 kg m^2, has 14 in F25.10 after the 1P factor 10 (5e-11 / 571).
  BOOST_TEST(eps <= 5e-13);
  std::ostringstream map, n;
  map << "    Matrix Eqn          Node    DOF     \n";
  const char* names[6] = {"UX", "UY", "UZ", "ROTX", "ROTY", "ROTZ"};
  n << "/PREP7\n! the nodes as N commands\nCSYS,0\n";
  for (int k = 0; k < mb.numNodes(); ++k) {
    n << "N," << 1001 + k << "," << fmt("%.17g", mb.nodes(k, 0)) << "," << fmt("%.17g", mb.nodes(k, 1)) << "  ! node\n";
    for (int c = 0; c < 6; ++c)
      if (mb.dof(k, c) >= 0) map << fmt("%14.0f", mb.dof(k, c) + 1.0) << fmt("%14.0f", 1001.0 + k) << "    " << names[c] << "\n";
  }
  writeFile(dir + "km.mapping", map.str());
  writeFile(dir + "nodes.mac", n.str());
  json j = importedScene(ansys("k.matrix", "m.matrix", "nodes.mac", "km.mapping"));
  j["structure"].erase("supports");  // the supported model: its fixed DOFs are not in the files
  j["structure"]["rho_l"] = b.scales.structure_mass;
  const Scene s = parseScene(j.dump(), dir + "scene.json");
  const FeModel& mi = s.model.structure;
  // Each entry rounded by at most eps of itself; the modes within the bound that follows.
  checkSameMatricesAndModes(mi, mb, eps, 6);
}

// HBMAT's default, Rhs = YES, adds line 5 (RHSTYP F, NRHS 1) and the right-hand side (NROW
// values in RHSFMT) after the values: read past, checked against its layout, not used.
BOOST_AUTO_TEST_CASE(right_hand_side_block) {
  std::istringstream in(readText(kFixtures + "beam_stiff.matrix"));
  std::ostringstream out;
  int k = 0;
  for (std::string l; std::getline(in, l);) {
    ++k;
    if (k == 2) l = "           237            34            85            85            33";
    out << l << "\n";
    if (k == 4) out << "F                          1             0\n";
  }
  for (int i = 0; i < 33; ++i) out << "   -0.981000000000000D+01\n";
  const std::string dir = tempDir();
  writeFile(dir + "rhs.matrix", out.str());
  const std::string map = kFixtures + "beam_stiff.mapping";
  const Scene s = parse(importedScene(ansys(dir + "rhs.matrix", "beam_mass.matrix", "beam.cdb", map)));
  const Scene r = parse(importedScene(ansys()));
  BOOST_TEST(worstEntry(s.model.structure.K, s.model.structure, r.model.structure.K, r.model.structure) == 0);
  // Another RHSTYP, and a right-hand side one line short.
  std::string t = out.str();
  t.replace(t.find("F                          1"), 1, "M");
  writeFile(dir + "rhs_m.matrix", t);
  BOOST_TEST(contains(errorWithK(dir + "rhs_m.matrix"), dir + "rhs_m.matrix:line 5: RHSTYP is 'M'"));
  t = out.str();
  t.replace(t.find("           237            34            85            85            33"), 70,
            "           236            34            85            85            32");
  writeFile(dir + "rhs_short.matrix", t);
  BOOST_TEST(contains(errorWithK(dir + "rhs_short.matrix"),
                      "RHSCRD = 32 lines, but 33 right-hand-side values in (d25.15) (1 per line) take 33 lines"));
}

// The example scene shipped with the fixtures runs example 1 on the HBMAT files and gives the
// built-in beam's first frequency and its static midspan deflection under self-weight, 5 q l^4 /
// (384 EI) = 0.00973214 m (exact at the nodes for Hermite elements with the consistent load; see
// fe_import_test.cpp shipped_example_scenes).
BOOST_AUTO_TEST_CASE(shipped_example_scene) {
  const Scene builtin = parse(builtinScene());
  const std::string path = kFixtures + "example1_ansys.json";
  const Scene s = parseScene(readText(path), path);
  // omega_1^2 to the first-order bound of the printed digits plus the two solves' tolerance
  // (compareScenes); omega_1 to half of it.
  const FeModel& mb = builtin.model.structure;
  const double bound = eigenBound(mb, lowestModes(mb, 6), kHbmatDigits) + kSolverTol;
  BOOST_TEST(s.scales.omega1 == builtin.scales.omega1, boost::test_tools::tolerance(bound));
  BOOST_TEST(s.scales.structure_mass == 20000.0, boost::test_tools::tolerance(1e-12));
  const FeModel& m = s.model.structure;
  const Eigen::VectorXd F = gravityLoad(m, Eigen::Vector3d(0, -9.81, 0));
  const Eigen::VectorXd u = Eigen::MatrixXd(m.K).ldlt().solve(F);
  const double w = u(m.dof(5, Uy));
  const double exact = -5 * 9810.0 * std::pow(20.0, 4) / (384 * 2.1e9);
  BOOST_TEST_MESSAGE("midspan deflection " << w << " m, relative difference " << std::abs(w / exact - 1));
  // K to 5e-15 per entry, the deflection a sum of positive contributions (no cancellation); the
  // LDLT solve's round-off (condition number of K times 2.2e-16) dominates: the 1e-8 of
  // fe_import_test's shipped_example_scenes.
  BOOST_TEST(w == exact, boost::test_tools::tolerance(1e-8));
}

// ---------------------------------------------------------------- a 3D model

namespace {

// D25.15 as HBMAT writes it: "    0.261306980057003D+11".
std::string d25(double v) {
  if (v == 0) return std::string(4, ' ') + "0.000000000000000D+00";
  char b[48];
  std::snprintf(b, sizeof b, "%.14E", std::abs(v));
  const std::string s(b);
  const auto e = s.find('E');
  std::snprintf(b, sizeof b, "%25s",
                ((v < 0 ? "-0." : "0.") + s.substr(0, 1) + s.substr(2, e - 2) + "D" +
                 fmt("%+03.0f", std::stod(s.substr(e + 1)) + 1))
                    .c_str());
  return b;
}

// The model (its free DOFs) as HBMAT would write it, the equations in reverse node order (a
// solver order, not the labels'), its mapping and its nodes as N commands; the gravity load
// as Matrix Market in the imported DOF order (ascending label, then component: the built-in
// order, node-major). With `rhs_g`, the stiffness file has the right-hand side HBMAT writes
// after a solve under that gravity (Rhs = YES): line 5 "F  NRHS 1", then the load
// rigid_load g in equation order, in RHSFMT (d25.15).
void writeHbmatModel(const FeModel& m, const std::string& dir, const Eigen::Vector3d* rhs_g = nullptr) {
  const auto label = labelsOf(m);
  for (int i = 1; i < m.numDofs(); ++i) BOOST_REQUIRE(label[i - 1] < label[i]);
  std::vector<int> order;  // equation e -> DOF
  for (int k = m.numNodes() - 1; k >= 0; --k)
    for (int c = 0; c < 6; ++c)
      if (m.dof(k, c) >= 0) order.push_back(m.dof(k, c));
  Eigen::PermutationMatrix<Eigen::Dynamic> P(static_cast<int>(order.size()));
  for (std::size_t e = 0; e < order.size(); ++e) P.indices()(order[e]) = static_cast<int>(e);
  for (const auto& [name, A] : {std::pair<std::string, const Eigen::SparseMatrix<double>*>{"k", &m.K}, {"m", &m.M}}) {
    const Eigen::MatrixXd D(*A);
    const Eigen::MatrixXd B = P * D * P.transpose();  // B(e, f) = D(order[e], order[f])
    std::vector<long long> ptr, ind;
    std::vector<double> val;
    lowerCsc(B, ptr, ind, val);
    std::ostringstream out;
    char h[256];
    const bool rhs = rhs_g && name == "k";
    const std::size_t nr = rhs ? static_cast<std::size_t>(m.numDofs()) : 0;
    const std::size_t n = ptr.size() + 2 * ind.size() + nr;
    out << "written by fe_import_ansys_test: the box truss, " << name << "\n";
    std::snprintf(h, sizeof h, "%14zu%14zu%14zu%14zu%14zu\nRSA%11s%14d%14d%14zu%14d\n", n, ptr.size(), ind.size(),
                  ind.size(), nr, "", m.numDofs(), m.numDofs(), ind.size(), 0);
    out << h << "(I14)           (I14)           (d25.15)            (d25.15)            \n";
    if (rhs) out << "F                          1             0\n";
    for (long long v : ptr) out << fmt("%14.0f", static_cast<double>(v)) << "\n";
    for (long long v : ind) out << fmt("%14.0f", static_cast<double>(v)) << "\n";
    for (double v : val) out << d25(v) << "\n";
    if (rhs) {
      const Eigen::VectorXd F = m.rigid_load * (*rhs_g);
      for (int e : order) out << d25(F(e)) << "\n";
    }
    writeFile(dir + "truss_" + name + ".matrix", out.str());
  }
  const char* names[6] = {"UX", "UY", "UZ", "ROTX", "ROTY", "ROTZ"};
  std::ostringstream map;
  map << "    Matrix Eqn          Node    DOF     \n";
  for (std::size_t e = 0; e < order.size(); ++e)
    map << fmt("%14.0f", e + 1.0) << fmt("%14.0f", static_cast<double>(label[order[e]].first)) << "    "
        << names[label[order[e]].second - 1] << "\n";
  writeFile(dir + "truss.mapping", map.str());
  std::ostringstream nodes;
  for (int k = 0; k < m.numNodes(); ++k)
    nodes << "N," << 1001 + k << "," << fmt("%.17g", m.nodes(k, 0)) << "," << fmt("%.17g", m.nodes(k, 1)) << ","
          << fmt("%.17g", m.nodes(k, 2)) << "\n";
  writeFile(dir + "truss.mac", nodes.str());
  std::ostringstream l;
  l << "%%MatrixMarket matrix array real general\n" << m.numDofs() << " " << m.dim << "\n";
  for (int c = 0; c < m.dim; ++c)
    for (int i = 0; i < m.numDofs(); ++i) l << fmt("%.17g", m.rigid_load(i, c)) << "\n";
  writeFile(dir + "truss_g.mtx", l.str());
}

}  // namespace

// The transporter's box truss (6 DOFs per node, the supports applied: a constrained export,
// whose fixed DOFs HBMAT leaves out) through HBMAT with UZ, ROTX, ROTY in the mapping, its
// gravity load as a Matrix Market file: the same crossing as the built-in scene.
BOOST_AUTO_TEST_CASE(box_truss_3d_through_hbmat) {
  const std::string dir = tempDir();
  const Scene builtin =
      parseScene(transporterScene().dump(), std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/t.json");
  const FeModel& m = builtin.model.structure;
  writeHbmatModel(m, dir);
  json st = {{"type", "ansys_hbmat"},   {"stiffness", "truss_k.matrix"}, {"mass", "truss_m.matrix"},
             {"mapping", "truss.mapping"}, {"input", "truss.mac"},
             {"gravity_load", {{"matrix_market", "truss_g.mtx"}}}};
  compareScenes(parseScene(importedTransporter(builtin, st).dump(), dir + "t.json"), builtin, kHbmatDigits,
                {"truss_midspan_left_uz", "truss_mid_bottom_uz", "payload_ux", "F_w"}, 10);
}

// The box truss's gravity load from the HBMAT right-hand side (gravity_load {"rhs": g}): the
// load of the scene's gravity, rigid_load g with the coupling to the supports that M r of the
// constrained M lacks. Column z of the imported unit-acceleration loads is that load / gz, to
// the 15 digits of D25.15 (kHbmatDigits relative, of the largest load); columns x, y are M r of
// the imported M (they are not in the file). The crossing under gravity along z uses column z
// only: against the built-in scene with its x, y columns set to the imported ones, the same
// crossing; and the static deflection (initial.type "static") with it.
BOOST_AUTO_TEST_CASE(box_truss_gravity_from_the_hbmat_right_hand_side) {
  const std::string dir = tempDir() + "rhs_truss/";
  std::filesystem::create_directories(dir);
  const Scene builtin =
      parseScene(transporterScene().dump(), std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/t.json");
  const FeModel& m = builtin.model.structure;
  const Eigen::Vector3d g(0, 0, -9.81);
  BOOST_REQUIRE((builtin.model.gravity - g).norm() == 0);
  writeHbmatModel(m, dir, &g);
  json st = {{"type", "ansys_hbmat"},   {"stiffness", "truss_k.matrix"}, {"mass", "truss_m.matrix"},
             {"mapping", "truss.mapping"}, {"input", "truss.mac"}, {"gravity_load", {{"rhs", {0, 0, -9.81}}}}};
  const Scene s = parseScene(importedTransporter(builtin, st).dump(), dir + "t.json");
  st.erase("gravity_load");
  const Scene plain = parseScene(importedTransporter(builtin, st).dump(), dir + "t.json");
  const Eigen::MatrixX3d& Li = s.model.structure.rigid_load;
  const double scale = m.rigid_load.col(2).cwiseAbs().maxCoeff();
  const double dz = (Li.col(2) - m.rigid_load.col(2)).cwiseAbs().maxCoeff();
  BOOST_TEST_MESSAGE("column z: max |difference| / max |load| = " << dz / scale);
  BOOST_TEST(dz <= kHbmatDigits * scale);
  // Without the right-hand side column z is M r, which lacks the supports' coupling: the test
  // above would not see a reader that ignored the file's load.
  BOOST_TEST((plain.model.structure.rigid_load.col(2) - m.rigid_load.col(2)).cwiseAbs().maxCoeff() > 1e-3 * scale);
  BOOST_TEST((Li.leftCols(2) - plain.model.structure.rigid_load.leftCols(2)).cwiseAbs().maxCoeff() == 0);
  Scene b = builtin;
  b.model.structure.rigid_load.leftCols(2) = Li.leftCols(2);
  compareScenes(s, b, kHbmatDigits, {"truss_midspan_left_uz", "truss_mid_bottom_uz", "payload_ux", "F_w"}, 10);
}

BOOST_AUTO_TEST_CASE(hbmat_right_hand_side_errors) {
  // A gravity not along one axis; a file without a right-hand side.
  json st = ansys();
  st["gravity_load"] = {{"rhs", {1.0, -9.81}}};
  BOOST_TEST(contains(errorOf(importedScene(st)), "structure.gravity_load.rhs"));
  BOOST_TEST(contains(errorOf(importedScene(st)), "along one axis"));
  st["gravity_load"] = {{"rhs", {0.0, -9.81}}};
  BOOST_TEST(contains(errorOf(importedScene(st)), kFixtures + "beam_stiff.matrix:line 2: RHSCRD = 0: the file has no "
                                                              "right-hand side"));
}

// ---------------------------------------------------------------- malformed input


BOOST_AUTO_TEST_CASE(bad_fortran_formats) {
  struct Case {
    std::string line4, expect;
  } cases[] = {
      {"(I14)           (I14)           (d25)               (d25.15)", "VALFMT (columns 33-52) is '(d25)': 'D25': a real descriptor needs w.d"},
      {"(I14)           (I14)           (3Q26.16)           (d25.15)", "VALFMT (columns 33-52) is '(3Q26.16)': unsupported edit descriptor 'Q'"},
      {"(I14)           (I14)           (2(E26.16))         (d25.15)", "is '(2(E26.16))': a nested group"},
      {"(14)            (I14)           (d25.15)            (d25.15)", "PTRFMT (columns 1-16) is '(14)': unsupported edit descriptor"},
      {"(I14)           (E14.2)         (d25.15)            (d25.15)", "INDFMT is '(E14.2)'; expected an integer format"},
      {"(I14)           (I14)           (I25)               (d25.15)", "VALFMT is '(I25)'; expected a real format"},
  };
  for (const Case& c : cases) {
    const std::string p = patched("beam_stiff.matrix", 4, c.line4);
    const std::string e = errorWithK(p);
    BOOST_TEST(contains(e, p + ":line 4: "));
    BOOST_TEST(contains(e, c.expect));
  }
}

BOOST_AUTO_TEST_CASE(counts_that_disagree) {
  struct Case {
    int line;
    std::string text, expect;
  } cases[] = {
      {2, "           204            33            85            85             0",
       "TOTCRD = 204 but PTRCRD + INDCRD + VALCRD + RHSCRD = 203"},
      {2, "           203            33            85            85             0",
       "PTRCRD = 33 lines, but 34 column pointers in (I14) (1 per line) take 34 lines"},
      {208, "", "line 208: value 85 (field 1 of (d25.15)) is ''; expected a finite real"},
      {208, "    0.420000000000000D+10\n    0.100000000000000D+01",
       "line 209: more data than TOTCRD = 204 lines after the 4-line header"},
      {3, "RSA                       33            33            84             0",
       "INDCRD = 85 lines, but 84 row indices"},
      {3, "RSA                       33            32            85             0", "NROW = 33, NCOL = 32"},
      {3, "RSA                       33            33            85             4", "NELTVL = 4; expected 0"},
  };
  for (const Case& c : cases) {
    const std::string p = patched("beam_stiff.matrix", c.line, c.text);
    const std::string e = errorWithK(p);
    BOOST_TEST(contains(e, p + ":line "));
    BOOST_TEST(contains(e, c.expect));
  }
  // The file one line short.
  std::string text = readText(kFixtures + "beam_stiff.matrix");
  text.erase(text.rfind('\n', text.size() - 2) + 1);
  writeFile(tempDir() + "short.matrix", text);
  BOOST_TEST(contains(errorWithK(tempDir() + "short.matrix"),
                      tempDir() + "short.matrix:line 207: the file ends inside the values (line 85 of 85); expected "
                                  "TOTCRD = 204 data lines after the 4-line header"));
  // The pointers against NNZERO: the last pointer 86 with 85 entries.
  const int last_ptr = lineOf("beam_stiff.matrix", "            86");
  BOOST_REQUIRE(last_ptr == 38);
  const std::string p = patched("beam_stiff.matrix", last_ptr, "            87");
  BOOST_TEST(contains(errorWithK(p), "the last column pointer is 87 but NNZERO + 1 = 86"));
}

BOOST_AUTO_TEST_CASE(unsymmetric_and_other_types) {
  for (const auto& [type, expect] :
       std::vector<std::pair<std::string, std::string>>{{"RUA", "MXTYPE is 'RUA': an unsymmetric matrix"},
                                                        {"CSA", "MXTYPE is 'CSA': complex values"},
                                                        {"PSA", "MXTYPE is 'PSA': a pattern without values"},
                                                        {"RSE", "MXTYPE is 'RSE': elemental"}}) {
    const std::string p =
        patched("beam_stiff.matrix", 3, type + "                       33            33            85             0");
    const std::string e = errorWithK(p);
    BOOST_TEST(contains(e, p + ":line 3: "));
    BOOST_TEST(contains(e, expect));
  }
}

BOOST_AUTO_TEST_CASE(bad_entries) {
  // Line 42: the first row index of column 2 (2, the diagonal); 1 is above it.
  std::string p = patched("beam_stiff.matrix", 42, "             1");
  BOOST_TEST(contains(errorWithK(p), p + ":line 42: row index 4 is 1 in column 2: above the diagonal"));
  p = patched("beam_stiff.matrix", 42, "            34");
  BOOST_TEST(contains(errorWithK(p), "row index 4 is 34; expected 1..NROW = 33"));
  p = patched("beam_stiff.matrix", 42, "           2.0");
  BOOST_TEST(contains(errorWithK(p), p + ":line 42: row index 4 (field 1) is '2.0'; expected an integer"));
  const int v = lineOf("beam_stiff.matrix", "   -0.315000000000000D+10");
  p = patched("beam_stiff.matrix", v, "   -0.31500000000X000D+10");
  BOOST_TEST(contains(errorWithK(p), p + ":line " + std::to_string(v) + ": value " + std::to_string(v - 123) +
                                         " (field 1 of (d25.15)) is '-0.31500000000X000D+10'; expected a finite real"));
  p = patched("beam_stiff.matrix", v, "   -0.315000000000000D+10   -0.3D+1");
  BOOST_TEST(contains(errorWithK(p), p + ":line " + std::to_string(v) + ": text past column 25"));
  // The same entry twice (column 1 lists row 1 again in place of row 4): fe_labelled names it.
  p = patched("beam_stiff.matrix", 40, "             1");
  BOOST_TEST(contains(errorWithK(p), "stiffness: entry (1006 Ux, 1006 Ux) = "));
  BOOST_TEST(contains(errorWithK(p), "is given again (first on line 124)"));
}

BOOST_AUTO_TEST_CASE(bad_mappings) {
  const std::string k = kFixtures + "beam_stiff.matrix";
  auto withMapping = [&](const std::string& map) {
    return errorOf(importedScene(ansys(k, "beam_mass.matrix", "beam.cdb", map)));
  };
  // Equation 17 missing; equation 33, the last, missing (the file then maps 1..32 only).
  std::string p = patched("beam_stiff.mapping", 18, "");
  BOOST_TEST(contains(withMapping(p), p + ": equation 17 is missing (the file numbers its equations up to 33, line "
                                          "34); expected one line 'equation node DOF' for each of equations 1..33"));
  p = patched("beam_stiff.mapping", 34, "");
  BOOST_TEST(contains(withMapping(p), p + ": equation 33 (a row of " + k + ", NROW = 33) is missing"));
  p = patched("beam_stiff.mapping", 18, "    2000000000          1003    UY");
  BOOST_TEST(contains(withMapping(p), p + ": equation 17 is missing (the file numbers its equations up to "
                                          "2000000000, line 18)"));
  // An unknown DOF label.
  p = patched("beam_stiff.mapping", 4, "             3          1006    TEMP");
  BOOST_TEST(contains(withMapping(p), p + ":line 4: the DOF label of equation 3 (node 1006) is 'TEMP'"));
  // An equation past NROW, an equation twice, a DOF twice, the header.
  p = patched("beam_stiff.mapping", 34, "            33          1011    ROTZ\n            34          1012    UX");
  BOOST_TEST(contains(withMapping(p), p + ":line 35: equation 34 is past NROW = 33"));
  p = patched("beam_stiff.mapping", 4, "             2          1006    ROTZ");
  BOOST_TEST(contains(withMapping(p), "equation 2 is given again (first on line 3)"));
  p = patched("beam_stiff.mapping", 4, "             3          1006    UY");
  BOOST_TEST(contains(withMapping(p), "node 1006 UY is equation 3 and also the equation on line 3"));
  p = patched("beam_stiff.mapping", 1, "    Eqn   Node   DOF");
  BOOST_TEST(contains(withMapping(p), p + ":line 1: 'Eqn   Node   DOF': expected the header line"));
  p = patched("beam_stiff.mapping", 4, "             3          1006");
  BOOST_TEST(contains(withMapping(p), "has 2 fields; expected 3: equation, node, DOF label"));
  // A 3D DOF in a planar model.
  p = patched("beam_stiff.mapping", 4, "             3          1006    UZ");
  BOOST_TEST(contains(withMapping(p), "has DOF 1006 Uz; a planar model (structure.dim 2) has only Ux, Uy and Rz"));
  // The mass's own mapping (the default: Fname.mapping next to it) disagrees with the stiffness's.
  const std::string dir = tempDir();
  std::filesystem::copy_file(kFixtures + "beam_mass.matrix", dir + "m2.matrix",
                             std::filesystem::copy_options::overwrite_existing);
  std::string map = readText(kFixtures + "beam_mass.mapping");
  const auto a = map.find("1006    UX"), b = map.find("1006    UY");
  map.replace(b, 10, "1006    UX");
  map.replace(a, 10, "1006    UY");
  writeFile(dir + "m2.mapping", map);
  const std::string e = errorOf(importedScene(ansys(k, dir + "m2.matrix")));
  BOOST_TEST(contains(e, dir + "m2.mapping:line 2: equation 1 is node 1006 Uy but in " + kFixtures +
                             "beam_stiff.mapping (line 2) node 1006 Ux"));
}

BOOST_AUTO_TEST_CASE(bad_node_files) {
  auto withInput = [&](const std::string& input) {
    return errorOf(importedScene(ansys(kFixtures + "beam_stiff.matrix", "beam_mass.matrix", input)));
  };
  const int l1006 = lineOf("beam.cdb", "     1006");
  BOOST_REQUIRE(l1006 > 0);
  // A node missing: fe_labelled names the matrix entry and the node file.
  std::string p = patched("beam.cdb", l1006, "     1012        0        0 3.0000000000000E+001");
  std::string e = withInput(p);
  BOOST_TEST(contains(e, "names node 1006, which has no coordinates in the NBLOCK or N commands of " + p));
  // The count of nodes (NDSEL) against the records.
  const int nb = lineOf("beam.cdb", "NBLOCK");
  p = patched("beam.cdb", nb, "NBLOCK,6,SOLID,      1011,        12");
  BOOST_TEST(contains(withInput(p), p + ":line " + std::to_string(nb) + ": NBLOCK gives NDSEL = 12 nodes but 11"));
  // A bad coordinate, a rotated node, a bad format.
  p = patched("beam.cdb", l1006, "     1006        0        0 1.00000000000x0E+001");
  BOOST_TEST(contains(withInput(p), p + ":line " + std::to_string(l1006) + ": node 1006: X (field 4 of (3i9,6e21.13e3)) is '1.00000000000x0E+001'"));
  p = patched("beam.cdb", l1006,
              "     1006        0        0 1.0000000000000E+001 0.0000000000000E+000 0.0000000000000E+000 3.0000000000000E+001");
  BOOST_TEST(contains(withInput(p), "node 1006 has THXY = 30: a rotated nodal coordinate system"));
  p = patched("beam.cdb", nb + 1, "(3i9,6a21)");
  BOOST_TEST(contains(withInput(p), p + ":line " + std::to_string(nb + 1) + ": the NBLOCK format is '(3i9,6a21)': unsupported edit descriptor 'A'"));
  // N commands: an expression, a local coordinate system.
  const std::string dir = tempDir();
  writeFile(dir + "n1.mac", "/PREP7\nN,1001,0,0\nN,1002,L/10,0\n");
  BOOST_TEST(contains(withInput(dir + "n1.mac"), dir + "n1.mac:line 3: N 1002: X (field 3) is 'L/10'"));
  writeFile(dir + "n2.mac", "/PREP7\nLOCAL,11,1,0,0,0\nN,1001,1,0\n");
  BOOST_TEST(contains(withInput(dir + "n2.mac"), "N 1001 is given in the active coordinate system 11 (set on line 2)"));
}
