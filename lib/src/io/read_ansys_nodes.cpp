// Node coordinates of an ANSYS input: NBLOCK blocks (what CDWRITE writes to the .cdb file) and
// N commands (read_ansys_hbmat.cpp cites the layouts; fortran_format.hpp reads the fields).

#include <cctype>
#include <fstream>

#include "io/fe_labelled.hpp"
#include "flextrack/common/errors.hpp"
#include "io/fortran_format.hpp"
#include "common/text_detail.hpp"

namespace flextrack::detail {

namespace {

// A command line without its "!" comment.
std::string command(const std::string& l) { return trim(l.substr(0, l.find('!'))); }

void addNode(NodeTable& nodes, long long label, const Eigen::Vector3d& x, const std::string& path, int line) {
  const auto [it, fresh] = nodes.try_emplace(label, NodeCoordinates{x, path, line});
  if (!fresh && (it->second.x - x).norm() != 0)
    failAtLine(path, line, "node " + std::to_string(label) + " is defined again with other coordinates (first on line " +
                         std::to_string(it->second.line) + ")");
}

void checkRotations(const double th[3], long long label, const std::string& path, int line) {
  static const char* const names[3] = {"THXY", "THYZ", "THZX"};
  for (int k = 0; k < 3; ++k)
    if (th[k] != 0)
      failAtLine(path, line, "node " + std::to_string(label) + " has " + names[k] + " = " + num(th[k]) +
                           ": a rotated nodal coordinate system, in which its DOFs (UX ... ROTZ) of the matrices are "
                           "given; only nodes in the global Cartesian directions are read (NROTAT them back before "
                           "WRFULL)");
}

// NBLOCK starting at lines[k] (the NBLOCK command); returns the index of the line after it.
std::size_t readNblock(const std::vector<std::string>& L, std::size_t k, const std::string& path, NodeTable& nodes) {
  const int cmd_line = static_cast<int>(k) + 1;
  const std::vector<std::string> a = splitCommas(command(L[k]));
  long long ndsel = -1;
  if (a.size() > 4 && !a[4].empty() && fortranInteger(a[4], ndsel) != FieldRead::Ok)
    failAtLine(path, cmd_line, "NBLOCK field 5 (NDSEL, the number of nodes written) is '" + a[4] + "'; expected an integer");
  if (k + 1 >= L.size()) failAtLine(path, cmd_line, "NBLOCK without its format line");
  const FortranFormat fmt = parseFortranFormat(trim(L[k + 1]), path, cmd_line + 1, "the NBLOCK format");
  // The leading integer fields (node, and with Solkey = SOLID the solid entity and line
  // location), then up to six reals X, Y, Z, THXY, THYZ, THZX.
  std::vector<const FortranField*> vf;
  for (const FortranField& f : fmt.fields)
    if (f.kind != FortranField::Kind::Skip) vf.push_back(&f);
  std::size_t ints = 0;
  while (ints < vf.size() && vf[ints]->kind == FortranField::Kind::Integer) ++ints;
  const std::size_t reals = vf.size() - ints;
  if (ints < 1 || reals < 1 || reals > 6 || ints > 3)
    failAtLine(path, cmd_line + 1, "the NBLOCK format '" + fmt.text +
                                 "' has " + std::to_string(ints) + " integer and " + std::to_string(reals) +
                                 " real fields; expected 1 or 3 integers (node[, solid entity, line location]) then "
                                 "X, Y, Z[, THXY, THYZ, THZX], e.g. (3i9,6e21.13e3)");
  long long count = 0;
  std::size_t i = k + 2;
  for (; i < L.size(); ++i) {
    const int ln = static_cast<int>(i) + 1;
    const std::string t = upper(trim(L[i]));
    if (t.rfind("N,", 0) == 0) {  // "N,R5.3,LOC,       -1," ends the block
      ++i;
      break;
    }
    const std::vector<std::string> f = recordFields(L[i], fmt);
    long long label = 0;
    const FieldRead r = fortranInteger(f[0], label);
    if (r != FieldRead::Ok)
      failAtLine(path, ln, "the NBLOCK node number (field 1, " + fmt.text + ") is '" + trim(f[0]) +
                         "'; expected an integer (or -1 to end the block)");
    if (label == -1) {
      ++i;
      break;
    }
    if (label < 1) failAtLine(path, ln, "the NBLOCK node number is " + std::to_string(label) + "; expected >= 1");
    if (hasTextPastRecord(L[i], fmt))
      failAtLine(path, ln, "text past column " + std::to_string(fmt.recordWidth()) + " of the NBLOCK format " + fmt.text);
    double v[6] = {0, 0, 0, 0, 0, 0};
    static const char* const names[6] = {"X", "Y", "Z", "THXY", "THYZ", "THZX"};
    for (std::size_t c = 0; c < reals; ++c) {
      const std::string& s = f[ints + c];
      if (fortranReal(s, *vf[ints + c], v[c]) == FieldRead::Bad)
        failAtLine(path, ln, std::string("node ") + std::to_string(label) + ": " + names[c] + " (field " +
                           std::to_string(ints + c + 1) + " of " + fmt.text + ") is '" + trim(s) +
                           "'; expected a real");
    }
    checkRotations(v + 3, label, path, ln);
    addNode(nodes, label, Eigen::Vector3d(v[0], v[1], v[2]), path, ln);
    ++count;
  }
  if (ndsel >= 0 && count != ndsel)
    failAtLine(path, cmd_line, "NBLOCK gives NDSEL = " + std::to_string(ndsel) + " nodes but " + std::to_string(count) +
                             " node records follow; expected the counts to agree");
  return i;
}

}  // namespace

void readAnsysNodes(const std::string& path, NodeTable& nodes) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the file for reading");
  std::vector<std::string> L;
  for (std::string l; std::getline(in, l);) L.push_back(l);
  std::string active_csys = "0";
  int csys_line = 0;
  for (std::size_t k = 0; k < L.size();) {
    const std::string c = command(L[k]);
    const std::vector<std::string> a = splitCommas(c);
    const std::string name = upper(a[0]);
    const int ln = static_cast<int>(k) + 1;
    if (name == "NBLOCK") {
      k = readNblock(L, k, path, nodes);
      continue;
    }
    if (name == "CSYS") {
      active_csys = a.size() > 1 && !a[1].empty() ? a[1] : "0";
      csys_line = ln;
    } else if (name == "LOCAL" || name == "CLOCAL" || name == "CS" || name == "CSKP" || name == "CSWPLA") {
      active_csys = a.size() > 1 && !a[1].empty() ? a[1] : "(a new local system)";  // these activate their system
      csys_line = ln;
    } else if (name == "N") {
      long long label = 0;
      if (a.size() < 2 || fortranInteger(a[1], label) != FieldRead::Ok || label < 1)
        failAtLine(path, ln, "N command '" + c + "': NODE (field 2) is '" + (a.size() > 1 ? a[1] : "") +
                           "'; expected a node number >= 1 (numbers only: parameters and expressions are not "
                           "evaluated)");
      if (active_csys != "0")
        failAtLine(path, ln, "N " + std::to_string(label) + " is given in the active coordinate system " + active_csys +
                           " (set on line " + std::to_string(csys_line) +
                           "); only global Cartesian coordinates (CSYS,0) are read");
      if (a.size() > 8) failAtLine(path, ln, "N command '" + c + "' has more than 8 fields");
      double v[6] = {0, 0, 0, 0, 0, 0};
      static const char* const names[6] = {"X", "Y", "Z", "THXY", "THYZ", "THZX"};
      const FortranField free_field{FortranField::Kind::Real, 0, 0, 0, 1};
      for (std::size_t f = 2; f < a.size(); ++f)
        if (fortranReal(a[f], free_field, v[f - 2]) == FieldRead::Bad)
          failAtLine(path, ln, "N " + std::to_string(label) + ": " + names[f - 2] + " (field " + std::to_string(f + 1) +
                             ") is '" + a[f] + "'; expected a number (parameters and expressions are not evaluated)");
      checkRotations(v + 3, label, path, ln);
      addNode(nodes, label, Eigen::Vector3d(v[0], v[1], v[2]), path, ln);
    }
    ++k;
  }
}

}  // namespace flextrack::detail
