#pragma once
// Helpers of the FE-code import tests (fe_import_test.cpp, fe_import_errors_test.cpp): the
// fixture scenes of tests/fixtures/fe_codes/, the comparison of an imported scene with the
// built-in model it was written from, and file patching for malformed inputs. Include after
// <boost/test/unit_test.hpp>.

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "flextrack/common/errors.hpp"
#include "flextrack/io/matrix_market.hpp"
#include "flextrack/reduction/modal.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

namespace fe_import {

using namespace flextrack;
using json = nlohmann::json;


inline const std::string kFixtures = std::string(FLEXTRACK_SOURCE_DIR) + "/tests/fixtures/fe_codes/";

// Relative rounding of the 10 significant digits of a DMIG* value ("-1.866666647D+07"): half
// a unit of the 10th digit.
constexpr double kLargeFieldDigits = 5e-10;
// Abaqus values are written with 17 significant digits (the Python double exactly); they differ
// from flextrack's own assembly only by the rounding of the element sums (a few ulps of the
// largest contribution to an entry): 1e-15 of the entry (0 is measured: the same sums).
constexpr double kExactDigits = 1e-15;
// Spectra's convergence tolerance in lowestModes (modal.cpp, 1e-12 on the shift-inverted
// eigenvalue): the relative accuracy of each computed eigenvalue; two solves are compared.
constexpr double kSolverTol = 2e-12;

inline json readJson(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return json::parse(ss.str());
}

// Example 1 (reference_models/example1.json) on the fixture's 10-element beam, shorter run.
inline json builtinScene() {
  json j = readJson(std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/example1.json");
  j["structure"]["elements"] = 10;
  j["structure"]["modes"] = 6;
  j["integrator"]["steps"] = 800;
  j["output"]["samples"] = 80;
  j["output"]["energy"] = false;
  return j;
}

inline json importedScene(const json& structure) {
  json j = builtinScene();
  j["structure"] = structure;
  j["structure"]["dim"] = 2;
  j["structure"]["modes"] = 6;
  j["structure"]["damping"] = {{"modal_ratio", 0.01}};
  json path = json::array();
  for (int k = 0; k <= 10; ++k) path.push_back(1001 + k);
  j["rails"] = json::array({{{"path", path}}});
  return j;
}

inline const json kPinned = json::array({{{"node", 1001}, {"fix", {"Ux", "Uy"}}}, {{"node", 1011}, {"fix", {"Uy"}}}});

inline Scene parse(const json& j) { return parseScene(j.dump(), kFixtures + "scene.json"); }

// |imported - built-in| entry by entry over the same (node, component) pairs.
inline double worstEntry(const Eigen::SparseMatrix<double>& Ai, const FeModel& mi, const Eigen::SparseMatrix<double>& Ab,
                  const FeModel& mb) {
  BOOST_REQUIRE_EQUAL(mi.numNodes(), mb.numNodes());
  BOOST_REQUIRE_EQUAL(mi.numDofs(), mb.numDofs());
  std::vector<int> to_b(mi.numDofs(), -1);
  for (int k = 0; k < mi.numNodes(); ++k)
    for (int c = 0; c < 6; ++c) {
      BOOST_REQUIRE_EQUAL(mi.dof(k, c) >= 0, mb.dof(k, c) >= 0);
      if (mi.dof(k, c) >= 0) to_b[mi.dof(k, c)] = mb.dof(k, c);
    }
  // Relative to each entry (an entry of zero must be read as zero: relative difference
  // infinite otherwise).
  const Eigen::MatrixXd Di(Ai), Db(Ab);
  double worst = 0;
  for (int i = 0; i < mi.numDofs(); ++i)
    for (int j = 0; j < mi.numDofs(); ++j) {
      const double a = Di(i, j), b = Db(to_b[i], to_b[j]);
      if (a != b) worst = std::max(worst, b == 0 ? INFINITY : std::abs(a - b) / std::abs(b));
    }
  return worst;
}

// First-order bound of the eigenvalue change for entries each perturbed by at most eps of
// itself: dlambda = phi^T (dK - lambda dM) phi with phi M-normalised, so |dlambda| <= eps
// (|phi|^T |K| |phi| + lambda |phi|^T |M| |phi|). Returns max over modes of that bound / lambda.
inline double eigenBound(const FeModel& m, const Modes& modes, double eps) {
  const Eigen::MatrixXd K = Eigen::MatrixXd(m.K).cwiseAbs(), M = Eigen::MatrixXd(m.M).cwiseAbs();
  double worst = 0;
  for (int i = modes.rigid; i < modes.lambda.size(); ++i) {
    const Eigen::VectorXd p = modes.phi.col(i).cwiseAbs();
    const double lam = modes.lambda(i);
    const double b = eps * (p.dot(K * p) + lam * p.dot(M * p));
    worst = std::max(worst, b / lam);
  }
  return worst;
}

// K and M entry by entry within eps of themselves (unless `check_entries` is false: the caller
// checked them against its own bound), and the lowest nm eigenvalues within the first-order
// bound of that perturbation (eigenBound) plus the eigen-solver's tolerance. Returns that
// bound; `builtin_modes`, if given, receives mb's modes.
inline double checkSameMatricesAndModes(const FeModel& mi, const FeModel& mb, double eps, int nm,
                                        Modes* builtin_modes = nullptr, bool check_entries = true) {
  if (check_entries) {
    const double dK = worstEntry(mi.K, mi, mb.K, mb), dM = worstEntry(mi.M, mi, mb.M, mb);
    BOOST_TEST_MESSAGE("max |dK_ij / K_ij| = " << dK << ", max |dM_ij / M_ij| = " << dM);
    BOOST_TEST(dK <= eps);
    BOOST_TEST(dM <= eps);
  }
  const Modes a = lowestModes(mi, nm), b = lowestModes(mb, nm);
  const double bound = eigenBound(mb, b, eps) + kSolverTol;
  double worst = 0;
  for (int i = 0; i < nm; ++i) worst = std::max(worst, std::abs(a.lambda(i) - b.lambda(i)) / b.lambda(i));
  BOOST_TEST_MESSAGE("lambda: max relative difference " << worst << ", bound " << bound << "; omega_1 = "
                                                        << std::sqrt(b.lambda(0)) << " rad/s");
  BOOST_TEST(worst <= bound);
  if (builtin_modes) *builtin_modes = b;
  return bound;
}

// The imported scene against the built-in one: matrices, modes, crossing.
inline void compareScenes(const Scene& imported, const Scene& builtin, double eps,
                   const std::vector<std::string>& compared_columns, int modes_count, bool check_entries = true);

inline void compareWithBuiltin(const Scene& imported, double eps) {
  compareScenes(imported, parse(builtinScene()), eps, {"midspan", "quarter", "F_w"}, 6);
}

inline void compareScenes(const Scene& imported, const Scene& builtin, double eps,
                   const std::vector<std::string>& compared_columns, int modes_count, bool check_entries) {
  const FeModel& mi = imported.model.structure;
  const FeModel& mb = builtin.model.structure;
  const int nm = modes_count;
  Modes b;
  const double bound = checkSameMatricesAndModes(mi, mb, eps, nm, &b, check_entries);
  // The gravity load: from the unconstrained M (shared code) or the PAX columns.
  BOOST_REQUIRE_EQUAL(mi.rigid_load.rows(), mb.rigid_load.rows());
  double dload = 0;  // row by row over the same (node, component)
  for (int k = 0; k < mi.numNodes(); ++k)
    for (int c = 0; c < 6; ++c)
      if (mi.dof(k, c) >= 0)
        dload = std::max(dload, (mi.rigid_load.row(mi.dof(k, c)) - mb.rigid_load.row(mb.dof(k, c))).cwiseAbs().maxCoeff());
  BOOST_TEST(dload <= eps * mb.rigid_load.cwiseAbs().maxCoeff());

  BOOST_TEST(imported.scales.omega1 == builtin.scales.omega1, boost::test_tools::tolerance(bound));
  BOOST_TEST(imported.scales.structure_mass == builtin.scales.structure_mass, boost::test_tools::tolerance(eps));

  // Crossing. Each mode's frequency may differ by (bound / 2) omega_i: over the run T a phase
  // drift of at most (bound / 2) omega_max T per mode, m = 6 modes; the static part by bound;
  // the loads by eps. Relative to the column's largest value; for the wheel forces the largest
  // of any wheel-force column (the x components are round-off about zero on a straight beam).
  const RunResult ri = simulate(ReducedModel(imported.model), imported.run);
  const RunResult rb = simulate(ReducedModel(builtin.model), builtin.run);
  BOOST_REQUIRE(ri.ok);
  BOOST_REQUIRE(rb.ok);
  BOOST_REQUIRE(ri.columns == rb.columns);
  BOOST_REQUIRE_EQUAL(ri.rows.size(), rb.rows.size());
  const double T = rb.rows.back()(0) - rb.rows.front()(0);
  const double tol = eps + bound * (1 + nm * std::sqrt(b.lambda(nm - 1)) * T / 2);
  int compared = 0;
  double force_scale = 0;
  for (std::size_t c = 0; c < rb.columns.size(); ++c)
    if (rb.columns[c].rfind("F_w", 0) == 0)
      for (const Eigen::VectorXd& row : rb.rows) force_scale = std::max(force_scale, std::abs(row(c)));
  for (std::size_t c = 0; c < rb.columns.size(); ++c) {
    const std::string& name = rb.columns[c];
    const bool force = name.rfind("F_w", 0) == 0;
    bool wanted = false;
    for (const std::string& w : compared_columns) wanted = wanted || name.rfind(w, 0) == 0;
    if (!wanted) continue;
    double scale = force ? force_scale : 0, diff = 0;
    for (std::size_t r = 0; r < rb.rows.size(); ++r) {
      scale = std::max(scale, std::abs(rb.rows[r](c)));
      diff = std::max(diff, std::abs(ri.rows[r](c) - rb.rows[r](c)));
    }
    BOOST_TEST_MESSAGE(name << ": max |difference| / max |value| = " << diff / scale << " (tolerance " << tol << ")");
    BOOST_TEST(diff <= tol * scale, name);
    ++compared;
  }
  BOOST_TEST(compared >= static_cast<int>(compared_columns.size()));
}

// The message of the InputError parseScene throws.
inline std::string errorOf(const json& j) {
  try {
    parse(j);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

inline std::string tempDir() {
  // One directory per test process (the two test programs may run at once).
  const auto d = std::filesystem::temp_directory_path() / ("flextrack_fe_import_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d.string() + "/";
}

inline void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

// A copy of a fixture with line `line` (1-based) replaced.
inline std::string patched(const std::string& fixture, int line, const std::string& text) {
  std::ifstream in(kFixtures + fixture);
  std::ostringstream out;
  int k = 0;
  for (std::string l; std::getline(in, l);) out << (++k == line ? text : l) << "\n";
  const std::string path = tempDir() + "patched_" + std::to_string(line) + "_" + fixture;
  writeFile(path, out.str());
  return path;
}

inline int lineOf(const std::string& fixture, const std::string& starts_with, int nth = 1) {
  std::ifstream in(kFixtures + fixture);
  int k = 0;
  for (std::string l; std::getline(in, l);) {
    ++k;
    if (l.rfind(starts_with, 0) == 0 && --nth == 0) return k;
  }
  return -1;
}

inline bool contains(const std::string& s, const std::string& part) {
  if (s.find(part) != std::string::npos) return true;
  BOOST_TEST_MESSAGE("'" << part << "' not in: " << s);
  return false;
}

inline json dmigG(const std::string& punch = "beam_g.pch", const std::string& bulk = "beam.bdf") {
  return {{"type", "nastran_dmig"}, {"punch", punch}, {"bulk", bulk}, {"supports", kPinned}};
}

inline json abaqus(const std::string& k = "beam_STIF1.mtx", const std::string& m = "beam_MASS1.mtx",
            const std::string& inp = "beam.inp") {
  return {{"type", "abaqus_matrix"}, {"stiffness", k}, {"mass", m}, {"input", inp}, {"supports", kPinned}};
}


// ---------------------------------------------------------------- a 3D model (the box truss)

// The transporter scene (reference_models/transporter3d.json: a 3D box truss, frame vehicle)
// made smaller: 4 bays, 10 modes, a coarser step.
inline json transporterScene() {
  json j = readJson(std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/transporter3d.json");
  j["structure"]["bays"] = 4;
  // The supports at the two ends of longerons 0 and 1: node j (bays + 1) + i, i = 0 or bays.
  for (json& sup : j["structure"]["supports"]) {
    const int n = sup["node"], lon = n / 11, i = n % 11;
    sup["node"] = lon * 5 + (i == 0 ? 0 : 4);
  }
  j["structure"]["modes"] = 10;
  j["integrator"]["dt"] = 0.005;
  j["output"]["energy"] = false;
  j["output"]["probes"][1]["node"] = 2;
  return j;
}

// DOF labels of a model: node k -> 1001 + k, component c -> code c + 1.
inline std::vector<std::pair<long long, int>> labelsOf(const FeModel& m) {
  std::vector<std::pair<long long, int>> label(m.numDofs());
  for (int k = 0; k < m.numNodes(); ++k)
    for (int c = 0; c < 6; ++c)
      if (m.dof(k, c) >= 0) label[m.dof(k, c)] = {1001 + k, c + 1};
  return label;
}

// The transporter scene on an imported `structure` (its labels 1001 + node index), with
// the built-in scene's rho l, rails on longerons 3 and 2 by label.
inline json importedTransporter(const Scene& builtin, json structure) {
  json j = transporterScene();
  for (const char* key : {"modes", "damping"}) structure[key] = j["structure"][key];
  structure["rho_l"] = builtin.scales.structure_mass;
  structure["rigid_body_modes"] = 0;
  j["structure"] = structure;
  const int bays = 4;
  j["rails"] = json::array();
  for (int lon : {3, 2}) {
    json path = json::array();
    for (int i = 0; i <= bays; ++i) path.push_back(1001 + lon * (bays + 1) + i);
    j["rails"].push_back({{"path", path}});
  }
  j["output"]["probes"][1]["node"] = 1001 + 2;
  return j;
}

// ---------------------------------------------------------------- DMIG* writing

inline std::string i16(long long v) {
  char b[32];
  std::snprintf(b, sizeof b, "%16lld", v);
  return b;
}

inline std::string d16(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%16.9E", v);
  std::string s(b);
  s[s.find('E')] = 'D';
  return s;
}

// The model (its free DOFs: the a-set) as a large-field DMIG punch with PAX = rigid_load, and
// its nodes as GRID* cards of a bulk file.
inline void writeDmigA(const FeModel& m, const std::string& punch, const std::string& bulk) {
  const auto label = labelsOf(m);
  std::ostringstream out;
  auto header = [&](const std::string& name, int ifo, int ncol) {
    out << "DMIG*   " << (name + std::string(16, ' ')).substr(0, 16) << i16(0) << i16(ifo) << i16(2) << "\n"
        << "*       " << i16(0) << std::string(32, ' ') << i16(ncol) << "\n";
  };
  for (const auto& [name, A] : {std::pair<std::string, const Eigen::SparseMatrix<double>*>{"KAAX", &m.K},
                                {"MAAX", &m.M}}) {
    header(name, 6, m.numDofs());
    const Eigen::MatrixXd D(*A);
    for (int j = 0; j < m.numDofs(); ++j) {
      out << "DMIG*   " << (name + std::string(16, ' ')).substr(0, 16) << i16(label[j].first) << i16(label[j].second)
          << "\n";
      for (int i = 0; i <= j; ++i)
        if (D(i, j) != 0) out << "*       " << i16(label[i].first) << i16(label[i].second) << d16(D(i, j)) << "\n";
    }
  }
  header("PAX", 9, m.dim);
  for (int c = 0; c < m.dim; ++c) {
    out << "DMIG*   PAX             " << i16(c + 1) << "\n";
    for (int i = 0; i < m.numDofs(); ++i)
      if (m.rigid_load(i, c) != 0)
        out << "*       " << i16(label[i].first) << i16(label[i].second) << d16(m.rigid_load(i, c)) << "\n";
  }
  writeFile(punch, out.str());
  std::ostringstream g;
  g << "BEGIN BULK\n";
  for (int k = 0; k < m.numNodes(); ++k) {
    char b[128];
    std::snprintf(b, sizeof b, "GRID*   %-16d%16s%16.9E%16.9E\n*       %16.9E\n", 1001 + k, "", m.nodes(k, 0),
                  m.nodes(k, 1), m.nodes(k, 2));
    g << b;
  }
  g << "ENDDATA\n";
  writeFile(bulk, g.str());
}

}  // namespace fe_import
