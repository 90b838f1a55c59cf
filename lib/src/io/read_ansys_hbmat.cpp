// ANSYS HBMAT reader (fe_labelled.hpp, readAnsysHbmat): Harwell-Boeing matrices, the HBMAT
// mapping file, node coordinates from NBLOCK or N commands.
//
// Harwell-Boeing (I. S. Duff, R. G. Grimes, J. G. Lewis, "Users' Guide for the Harwell-Boeing
// Sparse Matrix Collection (Release I)", CERFACS TR/PA/92/86 / RAL-92-086, October 1992, section
// "The format"; the same layout in J. Burkardt's summary, people.sc.fsu.edu/~jburkardt/data/hb):
//   line 1  TITLE (A72), KEY (A8)
//   line 2  TOTCRD, PTRCRD, INDCRD, VALCRD, RHSCRD (5I14): data lines in all, and of the pointer,
//           index, value and right-hand-side blocks
//   line 3  MXTYPE (A3: R real / C complex / P pattern; S symmetric / U / H / Z / R; A assembled /
//           E elemental), 11 blanks, NROW, NCOL, NNZERO, NELTVL (4I14; NELTVL 0 when assembled)
//   line 4  PTRFMT, INDFMT (2A16), VALFMT, RHSFMT (2A20): Fortran formats of the blocks
//   line 5  (RHSCRD > 0 only) RHSTYP (A3), 11 blanks, NRHS, NRHSIX (2I14)
// then NCOL + 1 column pointers (1-based start of each column, the last NNZERO + 1), NNZERO row
// indices and NNZERO values, each block read with its format, record after record. A symmetric
// matrix stores its lower triangle by columns. HBMAT (Mechanical APDL Command Reference, "HBMAT";
// its notes are reproduced in PyMAPDL's Mapdl.hbmat docstring): "HBMAT, Fname, Ext, --, Form,
// Matrx, Rhs, Mapping" copies the STIFF or MASS matrix of the .full file (written by WRFULL +
// SOLVE); "only the lower triangular part of the matrix will be written if the matrix is
// symmetric; the full matrix is written if the matrix is unsymmetric"; the rows and columns of
// constrained DOFs (D) and of slave DOFs of couplings and constraint equations (CP, CE) are not
// written; Mapping = YES writes Fname.mapping, which maps "the matrix equation numbers ... to the
// corresponding node numbers and degrees of freedom". As HBMAT writes them (read from real files
// of an ANSYS verification, github.com/fjramireg/StiffMa tests/Verification/ANSYS_vrst):
//   Stiffness matrix from ANSYS FULL file dumped into Harwell-Boeing format
//             3212            82          1565          1565             0
//   RSA                       81            81          1565             0
//   (I14)           (I14)           (d25.15)            (d25.15)
// values "    0.261306980057003D+11"; the mapping file a header line then one line per equation,
//       Matrix Eqn          Node    DOF
//                1             1    UX
// (I14, I14, 4 blanks, the DOF label: UX UY UZ ROTX ROTY ROTZ for structures; TEMP, PRES, VOLT,
// WARP, ... for other fields), in the solver's equation order, not by node.
// Node coordinates: NBLOCK, NUMFIELD, Solkey, NDMAX, NDSEL, then its Fortran format line, then one
// record per node: node number, (Solkey = SOLID: solid entity, line location,) X, Y, Z, THXY,
// THYZ, THZX, blank fields zero; ended by a record with node number -1 or the line
// "N,R5.3,LOC,-1," (Command Reference "NBLOCK"; what CDWRITE writes to the .cdb file); or N
// commands, "N, NODE, X, Y, Z, THXY, THYZ, THZX" (Command Reference "N"). Coordinates are global
// Cartesian; a node with a rotated nodal system (THXY, THYZ, THZX not 0) has its DOFs in that
// system and is an error, as are N commands while a local system is active (CSYS, LOCAL, ...).

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <unordered_map>

#include "io/fe_labelled.hpp"
#include "flextrack/common/errors.hpp"
#include "io/fortran_format.hpp"
#include "common/text_detail.hpp"

namespace flextrack::detail {

namespace {

// Lines of a file, one at a time (a Harwell-Boeing file of a 1e6-DOF model has some 1e8 lines),
// with their numbers.
class LineReader {
 public:
  explicit LineReader(const std::string& path) : in_(path) {
    if (!in_) throw InputError(path, "", "cannot open the file for reading");
  }
  bool next(std::string& l) {
    if (!std::getline(in_, l)) return false;
    if (!l.empty() && l.back() == '\r') l.pop_back();
    ++line_;
    return true;
  }
  int line() const { return line_; }

 private:
  std::ifstream in_;
  int line_ = 0;
};

std::string columns(const std::string& l, std::size_t from, std::size_t n) {
  return from < l.size() ? l.substr(from, n) : std::string();
}

// An integer field of a header line (I14 at 0-based column `from`); blank reads 0 (Fortran).
long long headerInt(const std::string& l, std::size_t from, const std::string& file, int line, const std::string& what) {
  long long v = 0;
  const std::string f = columns(l, from, 14);
  if (fortranInteger(f, v) == FieldRead::Bad)
    failAtLine(file, line, what + " (columns " + std::to_string(from + 1) + "-" + std::to_string(from + 14) + ") is '" +
                         trim(f) + "'; expected an integer (I14)");
  return v;
}

struct Mapping {
  std::string path;
  std::vector<DofLabel> dof;  // index: equation - 1
  std::vector<int> line;      // 0: equation not in the file
};

int dofComponent(const std::string& label) {
  static const char* const names[6] = {"UX", "UY", "UZ", "ROTX", "ROTY", "ROTZ"};
  for (int c = 0; c < 6; ++c)
    if (label == names[c]) return c;
  return -1;
}

Mapping readMapping(const std::string& path) {
  std::vector<std::string> L;
  {
    LineReader r(path);
    for (std::string l; r.next(l);) L.push_back(l);
  }
  Mapping m;
  m.path = path;
  std::size_t k = 0;
  while (k < L.size() && trim(L[k]).empty()) ++k;
  std::string head;
  for (char c : upper(k < L.size() ? L[k] : ""))
    if (c != ' ' && c != '\t') head += c;
  if (head != "MATRIXEQNNODEDOF")
    failAtLine(path, static_cast<int>(k) + 1,
         "'" + (k < L.size() ? trim(L[k]) : std::string()) +
             "': expected the header line 'Matrix Eqn   Node   DOF' of an HBMAT mapping file");
  std::map<DofLabel, int> seen;
  std::unordered_map<long long, int> eq_line;
  struct Record {
    long long eq;
    DofLabel dof;
    int line;
  };
  std::vector<Record> records;
  std::pair<long long, int> last{0, 0};  // the largest equation number and its line
  for (++k; k < L.size(); ++k) {
    const int ln = static_cast<int>(k) + 1;
    const std::string t = trim(L[k]);
    if (t.empty()) continue;
    std::vector<std::string> f;
    for (std::size_t p = 0; p < t.size();) {
      const std::size_t a = t.find_first_not_of(" \t", p);
      if (a == std::string::npos) break;
      const std::size_t b = t.find_first_of(" \t", a);
      f.push_back(t.substr(a, b == std::string::npos ? std::string::npos : b - a));
      p = b == std::string::npos ? t.size() : b;
    }
    if (f.size() != 3)
      failAtLine(path, ln, "'" + t + "' has " + std::to_string(f.size()) + " fields; expected 3: equation, node, DOF label");
    long long eq = 0, node = 0;
    if (fortranInteger(f[0], eq) != FieldRead::Ok || eq < 1)
      failAtLine(path, ln, "the equation number is '" + f[0] + "'; expected an integer >= 1");
    if (fortranInteger(f[1], node) != FieldRead::Ok || node < 1)
      failAtLine(path, ln, "the node number of equation " + f[0] + " is '" + f[1] + "'; expected a node number >= 1");
    const int c = dofComponent(upper(f[2]));
    if (c < 0)
      failAtLine(path, ln, "the DOF label of equation " + f[0] + " (node " + f[1] + ") is '" + f[2] +
                         "': not a structural DOF flextrack reads; expected UX, UY, UZ, ROTX, ROTY or ROTZ (export a "
                         "structural model without thermal, pressure, warping or other DOFs)");
    const auto [at, first] = eq_line.emplace(eq, ln);
    if (!first) failAtLine(path, ln, "equation " + f[0] + " is given again (first on line " + std::to_string(at->second) + ")");
    const DofLabel d{node, c};
    const auto [it, fresh] = seen.emplace(d, ln);
    if (!fresh)
      failAtLine(path, ln, "node " + f[1] + " " + upper(f[2]) + " is equation " + f[0] + " and also the equation on line " +
                         std::to_string(it->second) + "; expected one equation per DOF");
    records.push_back({eq, d, ln});
    if (eq > last.first) last = {eq, ln};
  }
  // Equations 1..n, n the number of lines: a larger number means a gap (found before sizing
  // the table by that number).
  const long long n = static_cast<long long>(records.size());
  if (last.first > n) {
    long long gap = 1;
    while (eq_line.count(gap)) ++gap;
    throw InputError(path, "",
                     "equation " + std::to_string(gap) + " is missing (the file numbers its equations up to " +
                         std::to_string(last.first) + ", line " + std::to_string(last.second) +
                         "); expected one line 'equation node DOF' for each of equations 1.." +
                         std::to_string(last.first));
  }
  m.dof.resize(static_cast<std::size_t>(n));
  m.line.resize(static_cast<std::size_t>(n), 0);
  for (const Record& r : records) {
    m.dof[static_cast<std::size_t>(r.eq - 1)] = r.dof;
    m.line[static_cast<std::size_t>(r.eq - 1)] = r.line;
  }
  return m;
}

// The lines a block of `count` values in `fmt` takes must be the count line 2 gives.
void checkBlockLines(long long lines, long long count, const FortranFormat& fmt, const std::string& path,
                     const std::string& block, const std::string& crd) {
  const int per = fmt.valuesPerRecord();
  const long long need = (count + per - 1) / per;
  if (need != lines)
    failAtLine(path, 2, crd + " = " + std::to_string(lines) + " lines, but " + std::to_string(count) + " " + block +
                      " in " + fmt.text + " (" + std::to_string(per) + " per line) take " + std::to_string(need) +
                      " lines; expected the counts of lines 2 and 3 to agree");
}

// Lines 1-5 of a Harwell-Boeing file, checked against each other.
struct HbHeader {
  long long totcrd = 0, ptrcrd = 0, indcrd = 0, valcrd = 0, rhscrd = 0;
  long long nrow = 0, ncol = 0, nnz = 0;
  FortranFormat ptrfmt, indfmt, valfmt, rhsfmt;
  long long nrhs = 0, rhs_values = 0;  // right-hand sides, and all values of their block
  int lines = 4;  // 5 with a right-hand side
};

// Reads the `count` values of a block of `lines` lines with `fmt`; put(k, field text, field
// format, line, field number) takes value k. The values fill exactly those lines.
template <class Put>
void readBlock(LineReader& r, const HbHeader& h, long long lines, long long count, const FortranFormat& fmt,
               const std::string& path, const std::string& block, Put put) {
  const int per = fmt.valuesPerRecord();
  std::vector<const FortranField*> value_fields;
  for (const FortranField& fd : fmt.fields)
    if (fd.kind != FortranField::Kind::Skip) value_fields.push_back(&fd);
  long long k = 0;
  std::string l;
  for (long long row = 0; row < lines; ++row) {
    if (!r.next(l))
      failAtLine(path, r.line(), "the file ends inside the " + block + " (line " + std::to_string(row + 1) + " of " +
                               std::to_string(lines) + "); expected TOTCRD = " + std::to_string(h.totcrd) +
                               " data lines after the " + std::to_string(h.lines) + "-line header");
    const std::vector<std::string> f = recordFields(l, fmt);
    for (int c = 0; c < per; ++c, ++k) {
      const std::string& t = f[static_cast<std::size_t>(c)];
      if (k < count) put(k, t, *value_fields[static_cast<std::size_t>(c)], r.line(), c + 1);
      else if (!trim(t).empty())
        failAtLine(path, r.line(), "field " + std::to_string(c + 1) + " '" + trim(t) + "' is past the last of the " +
                                 std::to_string(count) + " " + block + "; expected blanks");
    }
    if (hasTextPastRecord(l, fmt))
      failAtLine(path, r.line(), "text past column " + std::to_string(fmt.recordWidth()) + " ('" +
                               trim(l.substr(static_cast<std::size_t>(fmt.recordWidth()))) +
                               "'): the line holds more than " + fmt.text + " reads; expected the layout of the format");
  }
}

void checkType(const std::string& l, const std::string& path) {
  const std::string type = upper(trim(columns(l, 0, 3)));
  if (type == "RSA") return;
  std::string why;
  if (type.size() != 3) why = "not a matrix type";
  else if (type[0] == 'P') why = "a pattern without values";
  else if (type[0] == 'C') why = "complex values";
  else if (type[0] != 'R') why = "an unknown value type '" + type.substr(0, 1) + "'";
  else if (type[1] == 'U') why = "an unsymmetric matrix (HBMAT writes the whole matrix of an unsymmetric .full file)";
  else if (type[1] != 'S') why = "not a symmetric matrix ('" + type.substr(1, 1) + "')";
  else why = "elemental (unassembled) storage";
  failAtLine(path, 3, "MXTYPE is '" + trim(columns(l, 0, 3)) + "': " + why +
                    "; expected RSA (real symmetric assembled, the lower triangle by columns), as HBMAT writes the "
                    "stiffness and mass of a structure");
}

// Line 5 (RHSCRD > 0): RHSTYP, NRHS, NRHSIX; the block of the right-hand sides (read as the
// gravity load when asked, else read past) must have the layout line 5 gives: NRHS vectors of
// NROW values (RHSTYP F: full storage), then as many starting guesses (second letter G) and
// solutions (third letter X).
void checkRhs(const std::string& l4, const std::string& l5, HbHeader& h, const std::string& path) {
  h.rhsfmt = parseFortranFormat(trim(columns(l4, 52, 20)), path, 4, "RHSFMT (columns 53-72)");
  const FortranFormat& rhsfmt = h.rhsfmt;
  const std::string t = upper(columns(l5, 0, 3)) + "   ";
  const long long nrhs = headerInt(l5, 14, path, 5, "NRHS");
  if (t[0] != 'F')
    failAtLine(path, 5, "RHSTYP is '" + trim(columns(l5, 0, 3)) +
                      "'; only full right-hand sides (F) are read past: write the matrix without them (HBMAT, ..., "
                      "Rhs = NO)");
  if (!rhsfmt.allOf(FortranField::Kind::Real))
    failAtLine(path, 4, "RHSFMT is '" + rhsfmt.text + "'; expected a real format such as (3E26.16)");
  const long long vectors = nrhs * (1 + (t[1] == 'G') + (t[2] == 'X'));  // with starting guesses, solutions
  if (nrhs < 1) failAtLine(path, 5, "NRHS = " + std::to_string(nrhs) + "; expected >= 1 when RHSCRD > 0");
  checkBlockLines(h.rhscrd, vectors * h.nrow, rhsfmt, path, "right-hand-side values", "RHSCRD");
  h.nrhs = nrhs;
  h.rhs_values = vectors * h.nrow;
}

HbHeader readHbHeader(LineReader& r, const std::string& path) {
  std::string L[5];
  for (int k = 0; k < 4; ++k)
    if (!r.next(L[k]))
      failAtLine(path, 0, "has " + std::to_string(k) +
                        " lines; a Harwell-Boeing file starts with a header of 4 or 5 lines (title, line counts, "
                        "type and sizes, formats)");
  HbHeader h;
  h.totcrd = headerInt(L[1], 0, path, 2, "TOTCRD");
  h.ptrcrd = headerInt(L[1], 14, path, 2, "PTRCRD");
  h.indcrd = headerInt(L[1], 28, path, 2, "INDCRD");
  h.valcrd = headerInt(L[1], 42, path, 2, "VALCRD");
  h.rhscrd = headerInt(L[1], 56, path, 2, "RHSCRD");
  for (const auto& [name, v] : {std::pair<const char*, long long>{"PTRCRD", h.ptrcrd}, {"INDCRD", h.indcrd},
                                {"VALCRD", h.valcrd}, {"RHSCRD", h.rhscrd}})
    if (v < 0) failAtLine(path, 2, std::string(name) + " = " + std::to_string(v) + "; expected a line count >= 0");
  const long long sum = h.ptrcrd + h.indcrd + h.valcrd + h.rhscrd;
  if (h.totcrd != sum)
    failAtLine(path, 2, "TOTCRD = " + std::to_string(h.totcrd) + " but PTRCRD + INDCRD + VALCRD + RHSCRD = " +
                      std::to_string(sum) + "; expected the total of the blocks' lines");
  checkType(L[2], path);
  h.nrow = headerInt(L[2], 14, path, 3, "NROW");
  h.ncol = headerInt(L[2], 28, path, 3, "NCOL");
  h.nnz = headerInt(L[2], 42, path, 3, "NNZERO");
  const long long neltvl = headerInt(L[2], 56, path, 3, "NELTVL");
  if (h.nrow < 1 || h.nrow != h.ncol)
    failAtLine(path, 3, "NROW = " + std::to_string(h.nrow) + ", NCOL = " + std::to_string(h.ncol) +
                      "; expected a square matrix (NROW = NCOL >= 1)");
  if (h.nrow > 100000000) failAtLine(path, 3, "NROW = " + std::to_string(h.nrow) + " is implausibly large");
  const long long tri = h.nrow * (h.nrow + 1) / 2;
  if (h.nnz < 1 || h.nnz > tri || h.nnz > 2000000000)
    failAtLine(path, 3, "NNZERO = " + std::to_string(h.nnz) + "; expected 1.." + std::to_string(std::min(tri, 2000000000LL)) +
                      " (the lower triangle of " + std::to_string(h.nrow) + " x " + std::to_string(h.nrow) + ")");
  if (neltvl != 0) failAtLine(path, 3, "NELTVL = " + std::to_string(neltvl) + "; expected 0 (an assembled matrix)");
  h.ptrfmt = parseFortranFormat(trim(columns(L[3], 0, 16)), path, 4, "PTRFMT (columns 1-16)");
  h.indfmt = parseFortranFormat(trim(columns(L[3], 16, 16)), path, 4, "INDFMT (columns 17-32)");
  h.valfmt = parseFortranFormat(trim(columns(L[3], 32, 20)), path, 4, "VALFMT (columns 33-52)");
  if (!h.ptrfmt.allOf(FortranField::Kind::Integer))
    failAtLine(path, 4, "PTRFMT is '" + h.ptrfmt.text + "'; expected an integer format such as (16I5)");
  if (!h.indfmt.allOf(FortranField::Kind::Integer))
    failAtLine(path, 4, "INDFMT is '" + h.indfmt.text + "'; expected an integer format such as (16I5)");
  if (!h.valfmt.allOf(FortranField::Kind::Real))
    failAtLine(path, 4, "VALFMT is '" + h.valfmt.text + "'; expected a real format such as (3E26.16)");
  checkBlockLines(h.ptrcrd, h.ncol + 1, h.ptrfmt, path, "column pointers", "PTRCRD");
  checkBlockLines(h.indcrd, h.nnz, h.indfmt, path, "row indices", "INDCRD");
  checkBlockLines(h.valcrd, h.nnz, h.valfmt, path, "values", "VALCRD");
  if (h.rhscrd > 0) {
    if (!r.next(L[4])) failAtLine(path, 0, "RHSCRD > 0 but the file has no line 5 (RHSTYP, NRHS, NRHSIX)");
    checkRhs(L[3], L[4], h, path);
    h.lines = 5;
  }
  return h;
}

// The column pointers: 1, non-decreasing, NNZERO + 1.
void checkPointers(const std::vector<long long>& ptr, const HbHeader& h, const std::string& path) {
  const int line = h.lines + 1;
  if (ptr[0] != 1) failAtLine(path, line, "the first column pointer is " + std::to_string(ptr[0]) + "; expected 1");
  for (std::size_t j = 0; j + 1 < ptr.size(); ++j)
    if (ptr[j + 1] < ptr[j])
      failAtLine(path, line, "column pointer " + std::to_string(j + 2) + " = " + std::to_string(ptr[j + 1]) +
                           " is less than pointer " + std::to_string(j + 1) + " = " + std::to_string(ptr[j]) +
                           "; expected non-decreasing pointers");
  if (ptr.back() != h.nnz + 1)
    failAtLine(path, line, "the last column pointer is " + std::to_string(ptr.back()) + " but NNZERO + 1 = " +
                         std::to_string(h.nnz + 1) + "; expected the counts to agree");
}

// Every equation 1..NROW in the mapping, and no more.
void checkMappingCovers(const Mapping& m, const HbHeader& h, const std::string& path) {
  for (long long e = 1; e <= h.nrow; ++e)
    if (e > static_cast<long long>(m.line.size()) || !m.line[static_cast<std::size_t>(e - 1)])
      throw InputError(m.path, "",
                       "equation " + std::to_string(e) + " (a row of " + path + ", NROW = " + std::to_string(h.nrow) +
                           ") is missing; expected one line 'equation node DOF' for each of equations 1.." +
                           std::to_string(h.nrow));
  if (static_cast<long long>(m.line.size()) > h.nrow)
    failAtLine(m.path, m.line.back(), "equation " + std::to_string(m.line.size()) + " is past NROW = " +
                                    std::to_string(h.nrow) + " of " + path +
                                    "; expected the mapping written with that matrix (HBMAT ..., Mapping = YES)");
}

// A Harwell-Boeing RSA file as a matrix in labels through its mapping, read line by line: the
// pointers, then the row indices (checked per column: in 1..NROW, on or below the diagonal),
// then the values, each becoming an entry as it is read; with `rhs`, the first right-hand side
// (NROW values in equation order) as entries of column label 1.
LabelledMatrix readHarwellBoeing(const std::string& path, const Mapping& m, const std::string& name, HbHeader& h,
                                 std::vector<LabelledEntry>* rhs = nullptr) {
  LineReader r(path);
  h = readHbHeader(r, path);
  checkMappingCovers(m, h, path);
  std::vector<long long> ptr(static_cast<std::size_t>(h.ncol + 1));
  readBlock(r, h, h.ptrcrd, h.ncol + 1, h.ptrfmt, path, "column pointers",
            [&](long long k, const std::string& f, const FortranField&, int line, int field) {
              if (fortranInteger(f, ptr[static_cast<std::size_t>(k)]) != FieldRead::Ok)
                failAtLine(path, line, "column pointer " + std::to_string(k + 1) + " (field " + std::to_string(field) +
                                     ") is '" + trim(f) + "'; expected an integer");
            });
  checkPointers(ptr, h, path);
  std::vector<int> ind(static_cast<std::size_t>(h.nnz));
  long long col = 0;  // the column of entry k (0-based), advanced along the pointers
  readBlock(r, h, h.indcrd, h.nnz, h.indfmt, path, "row indices",
            [&](long long k, const std::string& f, const FortranField&, int line, int field) {
              long long i = 0;
              if (fortranInteger(f, i) != FieldRead::Ok)
                failAtLine(path, line, "row index " + std::to_string(k + 1) + " (field " + std::to_string(field) +
                                     ") is '" + trim(f) + "'; expected an integer");
              while (ptr[static_cast<std::size_t>(col + 1)] - 1 <= k) ++col;
              if (i < 1 || i > h.nrow)
                failAtLine(path, line, "row index " + std::to_string(k + 1) + " is " + std::to_string(i) +
                                     "; expected 1..NROW = " + std::to_string(h.nrow));
              if (i < col + 1)
                failAtLine(path, line, "row index " + std::to_string(k + 1) + " is " + std::to_string(i) + " in column " +
                                     std::to_string(col + 1) +
                                     ": above the diagonal; an RSA matrix stores its lower triangle (row >= column)");
              ind[static_cast<std::size_t>(k)] = static_cast<int>(i);
            });
  LabelledMatrix A;
  A.file = path;
  A.name = name;
  A.storage = LabelledMatrix::Storage::Triangle;
  A.entries.reserve(static_cast<std::size_t>(h.nnz));
  col = 0;
  readBlock(r, h, h.valcrd, h.nnz, h.valfmt, path, "values",
            [&](long long k, const std::string& f, const FortranField& fd, int line, int field) {
              double v = 0;
              if (fortranReal(f, fd, v) != FieldRead::Ok)
                failAtLine(path, line, "value " + std::to_string(k + 1) + " (field " + std::to_string(field) + " of " +
                                     h.valfmt.text + ") is '" + trim(f) + "'; expected a finite real");
              while (ptr[static_cast<std::size_t>(col + 1)] - 1 <= k) ++col;
              const int i = ind[static_cast<std::size_t>(k)];
              A.entries.push_back({m.dof[static_cast<std::size_t>(i - 1)], m.dof[static_cast<std::size_t>(col)], v, line});
            });
  // The right-hand side (its layout checked in readHbHeader): read, or read past; nothing may
  // follow.
  std::string l;
  if (rhs && h.rhscrd > 0) {
    rhs->reserve(static_cast<std::size_t>(h.nrow));
    readBlock(r, h, h.rhscrd, h.rhs_values, h.rhsfmt, path, "right-hand-side values",
              [&](long long k, const std::string& f, const FortranField& fd, int line, int field) {
                double v = 0;
                if (fortranReal(f, fd, v) != FieldRead::Ok)
                  failAtLine(path, line, "right-hand-side value " + std::to_string(k + 1) + " (field " +
                                             std::to_string(field) + " of " + h.rhsfmt.text + ") is '" + trim(f) +
                                             "'; expected a finite real");
                if (k < h.nrow) rhs->push_back({m.dof[static_cast<std::size_t>(k)], DofLabel{1, 0}, v, line});
              });
  } else {
    for (long long k = 0; k < h.rhscrd; ++k)
      if (!r.next(l))
        failAtLine(path, r.line(), "the file ends inside the right-hand side; expected TOTCRD = " +
                                       std::to_string(h.totcrd) + " data lines after the " + std::to_string(h.lines) +
                                       "-line header");
  }
  while (r.next(l))
    if (!trim(l).empty())
      failAtLine(path, r.line(), "more data than TOTCRD = " + std::to_string(h.totcrd) + " lines after the " +
                               std::to_string(h.lines) + "-line header; expected the counts to agree");
  return A;
}

}  // namespace

void readAnsysNodes(const std::string& path, NodeTable& nodes);  // read_ansys_nodes.cpp

}  // namespace flextrack::detail

namespace flextrack {

std::string hbmatMappingPath(const std::string& matrix) {
  const auto slash = matrix.find_last_of("/\\");
  const auto dot = matrix.find_last_of('.');
  const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return (has_ext ? matrix.substr(0, dot) : matrix) + ".mapping";
}

LabelledModel readAnsysHbmat(const std::string& stiffness, const std::string& mass, const std::string& k_mapping,
                             const std::string& m_mapping, const std::string& input, int dim, int rhs_axis,
                             double rhs_gravity) {
  using namespace detail;  // the reader's helpers (fe_labelled.hpp and this file)
  const Mapping mk = readMapping(k_mapping);
  const bool one_mapping = m_mapping == k_mapping;
  const Mapping mm = one_mapping ? mk : readMapping(m_mapping);
  if (!one_mapping)
    for (std::size_t e = 0; e < std::min(mk.dof.size(), mm.dof.size()); ++e)
      if (mk.line[e] && mm.line[e] && !(mk.dof[e] == mm.dof[e]))
        failAtLine(m_mapping, mm.line[e],
             "equation " + std::to_string(e + 1) + " is node " + std::to_string(mm.dof[e].node) + " " +
                 componentName(mm.dof[e].component) + " but in " + k_mapping + " (line " + std::to_string(mk.line[e]) +
                 ") node " + std::to_string(mk.dof[e].node) + " " + componentName(mk.dof[e].component) +
                 "; expected the same equation order for the stiffness and the mass");
  HbHeader hk, hm;
  std::vector<LabelledEntry> rhs;
  const LabelledMatrix K = readHarwellBoeing(stiffness, mk, "stiffness", hk, rhs_axis >= 0 ? &rhs : nullptr);
  if (rhs_axis >= 0 && hk.rhscrd == 0)
    failAtLine(stiffness, 2, "RHSCRD = 0: the file has no right-hand side to take the gravity load from; write it "
                             "with HBMAT, Fname, Ext, , ASCII, STIFF, YES (Rhs = YES) after a solve under ACEL");
  if (rhs_axis >= 0 && hk.nrhs != 1)
    failAtLine(stiffness, 5, "NRHS = " + std::to_string(hk.nrhs) +
                                 "; expected one right-hand side (the load vector of the .full file) for the gravity "
                                 "load");
  const LabelledMatrix M = readHarwellBoeing(mass, mm, "mass", hm);
  if (hk.nrow != hm.nrow)
    throw InputError(mass, "line 3",
                     "NROW = " + std::to_string(hm.nrow) + " but the stiffness " + stiffness + " has NROW = " +
                         std::to_string(hk.nrow) + "; expected both matrices from the same .full file");
  NodeTable nodes;
  readAnsysNodes(input, nodes);
  LabelledModel lm = assembleLabelled(dim, K, M, nodes, "the NBLOCK or N commands of " + input);
  if (rhs_axis >= 0) {
    // The right-hand side F is the load of the gravity g along axis j: column j of the
    // unit-acceleration loads is F / g; the other columns stay M r.
    const Eigen::MatrixX3d mr = lm.model.rigid_load;
    for (LabelledEntry& e : rhs) {
      e.col.node = rhs_axis + 1;
      e.value /= rhs_gravity;
    }
    setLabelledGravity(lm, rhs, stiffness);
    for (int c = 0; c < 3; ++c)
      if (c != rhs_axis) lm.model.rigid_load.col(c) = mr.col(c);
  }
  return lm;
}

}  // namespace flextrack
