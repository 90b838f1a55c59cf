// Abaqus *MATRIX GENERATE output reader (fe_labelled.hpp, readAbaqusMatrices).
//
// *MATRIX GENERATE, STIFFNESS, MASS then *MATRIX OUTPUT, STIFFNESS, MASS (FORMAT=MATRIX INPUT,
// the default) writes jobname_STIFn.mtx and jobname_MASSn.mtx in the text format that
// *MATRIX INPUT reads back (Abaqus Keywords Reference Guide, "*MATRIX INPUT", data lines):
//   row node, row DOF, column node, column DOF, value
// one non-zero per line; a symmetric matrix in lower-triangular, upper-triangular or square
// form ("for a square matrix to be symmetric, corresponding entries above and below the
// diagonal must have exactly the same values"). "**" lines are comments. DOFs 1-3 are the
// translations, 4-6 the rotations (a planar beam: 1, 2, 6); others (7 warping, 8 pore
// pressure, 11 temperature, ...) are not structural DOFs flextrack reads. Internal nodes
// (Lagrange multipliers of hybrid, connector and distributing-coupling elements) are written
// with negative labels: they have no coordinates and no mass, and are an error here (export
// a model without them: non-hybrid elements, kinematic instead of distributing couplings).
// Node coordinates: the data lines "label, x, y[, z]" of the *NODE blocks of the input file
// (Keywords Reference, "*NODE"; SYSTEM=R, the default, only).

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "io/fe_labelled.hpp"
#include "flextrack/common/errors.hpp"
#include "common/text_detail.hpp"

namespace flextrack::detail {

namespace {

// splitCommas into `out`, reusing its strings.
void splitCommasInto(const std::string& l, std::vector<std::string>& out) {
  std::size_t n = 0, start = 0;
  while (true) {
    const auto comma = l.find(',', start);
    const std::size_t end = comma == std::string::npos ? l.size() : comma;
    std::size_t a = start, b = end;
    auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };  // as trim()
    while (a < b && blank(l[a])) ++a;
    while (b > a && blank(l[b - 1])) --b;
    if (n == out.size()) out.emplace_back();
    out[n++].assign(l, a, b - a);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  out.resize(n);
}

long long integerField(const std::string& f, const std::string& file, int line, const std::string& what) {
  long long v = 0;
  std::size_t used = 0;
  bool ok = !f.empty();
  try {
    if (ok) v = std::stoll(f, &used);
  } catch (const std::exception&) {
    ok = false;
  }
  if (!ok || used != f.size()) failAtLine(file, line, what + " is '" + f + "'; expected an integer");
  return v;
}

double realField(const std::string& f, const std::string& file, int line, const std::string& what) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(f.c_str(), &end);
  if (f.empty() || errno != 0 || end != f.c_str() + f.size() || !std::isfinite(v))
    failAtLine(file, line, what + " is '" + f + "'; expected a finite number");
  return v;
}

LabelledMatrix readMatrixInput(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the file for reading");
  LabelledMatrix A;
  A.file = path;
  A.name = what;
  int line_no = 0;
  // The line, its trimmed text and its fields reuse their storage from line to line (no
  // allocation per entry: a 1e6-DOF matrix has 1e7 lines).
  std::string t;
  std::vector<std::string> f;
  for (std::string l; std::getline(in, l);) {
    ++line_no;
    const std::size_t a = l.find_first_not_of(" \t\r");
    if (a == std::string::npos) continue;
    t.assign(l, a, l.find_last_not_of(" \t\r") - a + 1);
    if (t.rfind("**", 0) == 0) continue;
    if (t[0] == '*')
      failAtLine(path, line_no, "a keyword line '" + t + "'; expected data lines only (node, DOF, node, DOF, value)");
    splitCommasInto(t, f);
    if (f.size() == 6 && f[5].empty()) f.pop_back();  // a trailing comma
    if (f.size() != 5)
      failAtLine(path, line_no, "'" + t + "' has " + std::to_string(f.size()) +
                              " fields; expected 5: row node, row DOF, column node, column DOF, value");
    LabelledEntry e;
    e.line = line_no;
    for (int s = 0; s < 2; ++s) {
      const std::string side = s == 0 ? "row" : "column";
      DofLabel& d = s == 0 ? e.row : e.col;
      d.node = integerField(f[2 * s], path, line_no, side + " node");
      if (d.node <= 0)
        failAtLine(path, line_no, side + " node " + std::to_string(d.node) +
                                ": an internal node (a Lagrange multiplier or an element-internal DOF, "
                                "written with a non-positive label), which has no coordinates; flextrack reads "
                                "nodal DOFs only: export the model without them (no hybrid elements, kinematic "
                                "couplings)");
      const long long dof = integerField(f[2 * s + 1], path, line_no, side + " DOF");
      if (dof < 1 || dof > 6)
        failAtLine(path, line_no, side + " DOF " + std::to_string(dof) + " of node " + std::to_string(d.node) +
                                ": an unknown DOF code; expected 1-6 (1-3 translations, 4-6 rotations)");
      d.component = static_cast<int>(dof - 1);
    }
    e.value = realField(f[4], path, line_no, "the value");
    A.entries.push_back(e);
  }
  return A;
}

// The parameter `key` of a keyword line ("*NODE, NSET=ALL, SYSTEM=R"), upper case, or "".
std::string parameter(const std::string& keyword_line, const std::string& key) {
  const std::vector<std::string> f = splitCommas(keyword_line);
  for (std::size_t k = 1; k < f.size(); ++k) {
    const auto eq = f[k].find('=');
    if (upper(trim(f[k].substr(0, eq))) == key) return eq == std::string::npos ? "?" : upper(trim(f[k].substr(eq + 1)));
  }
  return "";
}

void readNodes(const std::string& path, NodeTable& nodes) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the file for reading");
  bool in_node = false;
  int line_no = 0;
  for (std::string l; std::getline(in, l);) {
    ++line_no;
    const std::string t = trim(l);
    if (t.empty() || t.rfind("**", 0) == 0) continue;
    if (t[0] == '*') {
      const std::string kw = upper(trim(splitCommas(t)[0]));
      in_node = kw == "*NODE";
      if (in_node) {
        const std::string sys = parameter(t, "SYSTEM");
        if (!sys.empty() && sys != "R")
          failAtLine(path, line_no, "*NODE with SYSTEM=" + sys + ": only rectangular coordinates (SYSTEM=R) are read");
        if (!parameter(t, "INPUT").empty())
          failAtLine(path, line_no, "*NODE with INPUT=: give the file holding the node lines as structure.input");
      }
      continue;
    }
    if (!in_node) continue;
    std::vector<std::string> f = splitCommas(t);
    while (!f.empty() && f.back().empty() && f.size() > 4) f.pop_back();
    if (f.size() < 2 || f.size() > 4)
      failAtLine(path, line_no, "*NODE line '" + t + "': expected label, x, y[, z]");
    const long long label = integerField(f[0], path, line_no, "the node label");
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (std::size_t k = 1; k < f.size(); ++k)
      if (!f[k].empty())
        x(static_cast<int>(k) - 1) = realField(f[k], path, line_no, std::string("coordinate ") + "xyz"[k - 1]);
    const auto [it, fresh] = nodes.try_emplace(label, NodeCoordinates{x, path, line_no});
    if (!fresh)
      failAtLine(path, line_no, "node " + std::to_string(label) + " is defined again (first on line " +
                              std::to_string(it->second.line) +
                              "); an input file with parts repeats labels: use a flat input file (no *PART), "
                              "as the matrix output numbers the nodes");
  }
}

}  // namespace

}  // namespace flextrack::detail

namespace flextrack {

LabelledModel readAbaqusMatrices(const std::string& stiffness, const std::string& mass, const std::string& input,
                                 int dim) {
  using namespace detail;  // the reader's helpers (fe_labelled.hpp and this file)
  const LabelledMatrix K = readMatrixInput(stiffness, "stiffness");
  const LabelledMatrix M = readMatrixInput(mass, "mass");
  NodeTable nodes;
  readNodes(input, nodes);
  return assembleLabelled(dim, K, M, nodes, "the *NODE blocks of " + input);
}

}  // namespace flextrack
