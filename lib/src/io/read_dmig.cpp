// NASTRAN DMIG punch reader (fe_labelled.hpp, readNastranDmig).
//
// What PARAM,EXTOUT,DMIGPCH (or EXTSEOUT(DMIGPCH)) writes to the .pch file, and the layout of
// the DMIG entry (MSC Nastran Quick Reference Guide, Bulk Data "DMIG"; NX/Simcenter Nastran
// QRG the same):
//   header   DMIG  NAME  "0"  IFO  TIN  TOUT  POLAR  (blank)  NCOL
//   column   DMIG  NAME  GJ   CJ   (blank)  G1 C1 A1 B1
//                  G2 C2 A2 B2  G3 C3 A3 B3 ...       (continuations)
// One column card per column (GJ grid, CJ component); its rows are the triples (Gi, Ci, Ai)
// (Bi: the imaginary part, blank for real TIN 1, 2). IFO 6: symmetric, one triangle (the punch
// writes the upper one: rows Gi Ci up to the column); IFO 1: square (both triangles); IFO 2
// or 9: rectangular (9: NCOL columns, GJ the column number, CJ 0). TIN 1 real single, 2 real
// double (values with D exponents: -1.866666647D+07). Components: 1-6 for grid points (T1 T2
// T3 R1 R2 R3 in the grid's displacement system), 0 for a scalar point. The punch writes
// DMIG* large-field cards (16-column fields) for double precision, as in the DMIG* KAAX
// examples of pyNastran's issue-tracker and of ANSYS's *DMAT documentation:
//   DMIG*   KAAX                           2               1
//   *                      1               1-1.866666647D+07
// Names: KAAX, MAAX, BAAX, K4AX (stiffness, mass, viscous, structural damping of the a-set)
// and PAX (loads, one column per load case).
// GRID (QRG "GRID"): GRID ID CP X1 X2 X3 CD PS SEID, with the coordinate systems of
// CORD1R/C/S and CORD2R/C/S cards (nastran_coords.hpp): positions in system CP, the DOFs of the
// DMIG matrices (components 1-6 of a grid) and of the load along the axes of system CD at the
// grid, rotated here to the basic system (assembleLabelled, fe_labelled.hpp).

#include <map>
#include <set>

#include "io/fe_labelled.hpp"
#include "flextrack/common/errors.hpp"
#include "io/nastran_cards.hpp"
#include "io/nastran_coords.hpp"

namespace flextrack::detail {

namespace {

struct Dmig {
  int ifo = 0, tin = 0, ncol = 0;
  int header_line = 0;
  std::vector<LabelledEntry> entries;
};

// Component code -> 0..5, or an InputError naming the card.
int component(const NastranCard& c, std::size_t k, const std::string& what) {
  const long long v = c.integer(k, what, true, 0);
  if (v >= 1 && v <= 6) return static_cast<int>(v - 1);
  if (v == 0)
    c.fail(k, what + " is 0 (blank): a scalar point (SPOINT, or a modal coordinate of a superelement); "
                     "flextrack reads grid-point DOFs only (components 1-6)");
  c.fail(k, what + " is " + std::to_string(v) + ": an unknown DOF code; expected 1-6 (T1 T2 T3 R1 R2 R3)");
}

// The DMIG matrices `names` of the punch, card by card as they are read; the punch's GRID and
// CORD cards go to `grid_cards`.
std::map<std::string, Dmig> readDmigs(const std::string& path, const std::set<std::string>& names,
                                      std::vector<NastranCard>& grid_cards) {
  std::map<std::string, Dmig> out;
  std::vector<std::string> wanted = nastranGridCardNames();
  wanted.push_back("DMIG");
  forEachNastranCard(path, wanted, [&](const NastranCard& c) {
    if (c.name != "DMIG") {
      NastranCard copy = c;
      copy.fields.resize(c.size());
      copy.lines.resize(c.size());
      grid_cards.push_back(std::move(copy));
      return;
    }
    const std::string& name = c.at(0);
    if (name.empty()) c.fail(0, "NAME (field 2) is blank");
    if (!names.count(name)) return;
    const long long gj = c.integer(1, "GJ (column grid, 0 on the header)");
    if (gj == 0) {
      Dmig& d = out[name];
      if (d.header_line)
        c.fail(1, "a second header for DMIG " + name + " (first on line " + std::to_string(d.header_line) + ")");
      d.header_line = c.line;
      d.ifo = static_cast<int>(c.integer(2, "IFO (matrix form)"));
      d.tin = static_cast<int>(c.integer(3, "TIN (type of the values)"));
      if (d.tin != 1 && d.tin != 2)
        c.fail(3, "TIN = " + std::to_string(d.tin) + ": complex values; expected a real matrix (TIN 1 or 2)");
      d.ncol = static_cast<int>(c.integer(7, "NCOL", true, 0));
      return;
    }
    auto it = out.find(name);
    if (it == out.end() || !it->second.header_line)
      c.fail(1, "a column of DMIG " + name + " before its header (the DMIG card with GJ = 0)");
    Dmig& d = it->second;
    const bool rectangular = d.ifo == 9 || d.ifo == 2;
    DofLabel col;
    col.node = gj;
    col.component = rectangular ? -1 : component(c, 2, "CJ (column component)");
    if (rectangular && c.integer(2, "CJ", true, 0) != 0)
      c.fail(2, "CJ is not 0; a load matrix (IFO " + std::to_string(d.ifo) +
                    ") numbers its columns by GJ with CJ = 0 or blank");
    if (!c.at(3).empty()) c.fail(3, "field 5 is '" + c.at(3) + "'; expected blank");
    std::size_t rows = 0;
    for (std::size_t k = 4; k < c.size(); k += 4) {
      if (c.at(k).empty() && c.at(k + 1).empty() && c.at(k + 2).empty() && c.at(k + 3).empty()) continue;
      LabelledEntry e;
      e.col = col;
      e.row.node = c.integer(k, "G (row grid)");
      e.row.component = component(c, k + 1, "C (row component)");
      e.value = c.real(k + 2, "A (value)");
      if (!c.at(k + 3).empty())
        c.fail(k + 3, "B (imaginary part) is '" + c.at(k + 3) + "'; expected blank for a real matrix");
      e.line = c.lineOf(k + 2);
      d.entries.push_back(e);
      ++rows;
    }
    if (rows == 0) c.fail(4, "DMIG " + name + " column " + std::to_string(gj) + " has no rows");
  });
  return out;
}

const Dmig& need(const std::map<std::string, Dmig>& d, const std::string& name, const std::string& path) {
  const auto it = d.find(name);
  if (it == d.end()) throw InputError(path, "", "no DMIG matrix named " + name + " in the file");
  return it->second;
}

LabelledMatrix symmetric(const Dmig& d, const std::string& name, const std::string& path) {
  if (d.ifo != 6 && d.ifo != 1)
    throw InputError(path, "line " + std::to_string(d.header_line),
                     "DMIG " + name + " has IFO = " + std::to_string(d.ifo) +
                         "; expected a symmetric (6) or square (1) matrix for a stiffness or mass");
  LabelledMatrix A;
  A.file = path;
  A.name = "DMIG " + name;
  A.storage = d.ifo == 1 ? LabelledMatrix::Storage::Square : LabelledMatrix::Storage::Triangle;
  A.entries = d.entries;
  return A;
}

}  // namespace

}  // namespace flextrack::detail

namespace flextrack {

LabelledModel readNastranDmig(const std::string& punch, const std::vector<std::string>& grid_files,
                              const std::string& k_name, const std::string& m_name, const std::string& load_name,
                              int dim) {
  using namespace detail;  // the reader's helpers (fe_labelled.hpp and this file)
  std::set<std::string> names{k_name, m_name};
  if (!load_name.empty()) names.insert(load_name);
  std::vector<std::vector<NastranCard>> grid_cards(1);
  const std::map<std::string, Dmig> d = readDmigs(punch, names, grid_cards[0]);
  std::string source = punch;
  for (const std::string& f : grid_files) {
    source += " or " + f;
    grid_cards.push_back(readNastranCards(f, nastranGridCardNames()));
  }
  NodeTable nodes;
  for (const auto& [id, g] : resolveNastranGrids(std::move(grid_cards), source)) {
    NodeCoordinates& c = nodes[id];
    c.x = g.x;
    c.file = g.file;
    c.line = g.line;
    c.axes = g.axes;
    c.frame = g.cd;
  }
  LabelledModel lm = assembleLabelled(dim, symmetric(need(d, k_name, punch), k_name, punch),
                                      symmetric(need(d, m_name, punch), m_name, punch), nodes,
                                      "the GRID cards of " + source);
  if (!load_name.empty()) {
    const Dmig& p = need(d, load_name, punch);
    if (p.ifo != 9 && p.ifo != 2)
      throw InputError(punch, "line " + std::to_string(p.header_line),
                       "DMIG " + load_name + " has IFO = " + std::to_string(p.ifo) +
                           "; expected a load matrix (IFO 9 or 2: one column per load case)");
    setLabelledGravity(lm, p.entries, punch);
  }
  return lm;
}

}  // namespace flextrack
