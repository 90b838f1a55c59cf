// Matrix Market reader/writer and FE models read from files (matrix_market.hpp).
//
// Why not Eigen's unsupported/Eigen/SparseExtra loadMarket: it returns only a bool (no file,
// line or value in the message), does not check indices against the announced size (an
// out-of-range index corrupts the triplet list), does not check the number of entries, and
// accepts NaN/Inf. Input files are where user mistakes arrive, so this reader names them.

#include "flextrack/io/matrix_market.hpp"
#include "common/text_detail.hpp"

#include "flextrack/common/errors.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace flextrack {

namespace {

using detail::num;

using detail::lower;

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream is(line);
  std::vector<std::string> t;
  std::string w;
  while (is >> w) t.push_back(w);
  return t;
}

/// The whitespace-separated fields of `line` as views into it, without allocating: at most
/// `max` are stored in `out`; returns how many there are (possibly more than `max`). The data
/// lines of a 1e6-DOF export are tens of millions: an istringstream per line was 14 MB/s.
std::size_t fields(const std::string& line, std::string_view* out, std::size_t max) {
  std::size_t n = 0, i = 0;
  const std::size_t len = line.size();
  for (;;) {
    while (i < len && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i == len) return n;
    const std::size_t b = i;
    while (i < len && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (n < max) out[n] = std::string_view(line.data() + b, i - b);
    ++n;
  }
}

bool blank(const std::string& line) {
  return line.find_first_not_of(" \t\r\n") == std::string::npos;
}

// Line-oriented reader that knows where it is.
class LineReader {
 public:
  explicit LineReader(const std::string& path) : path_(path), in_(path) {
    if (!in_) throw InputError(path, "", "cannot open the file for reading");
  }
  // Next line that is neither blank nor a '%' comment; false at the end of the file.
  bool nextData(std::string& line) {
    while (std::getline(in_, line)) {
      ++line_no_;
      if (!blank(line) && line.find_first_not_of(" \t") != std::string::npos &&
          line[line.find_first_not_of(" \t")] != '%')
        return true;
    }
    return false;
  }
  bool nextRaw(std::string& line) {
    if (!std::getline(in_, line)) return false;
    ++line_no_;
    return true;
  }
  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(path_, "line " + std::to_string(line_no_), message);
  }
  int lineNo() const { return line_no_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ifstream in_;
  int line_no_ = 0;
};

long long parseInt(const LineReader& r, std::string_view tok, const char* what) {
  long long v = 0;
  const char* b = tok.data();
  const char* e = tok.data() + tok.size();
  if (b != e && *b == '+') ++b;
  const auto res = std::from_chars(b, e, v);
  if (res.ec != std::errc() || res.ptr != e)
    r.fail(std::string("expected an integer ") + what + ", got '" + std::string(tok) + "'");
  return v;
}

double parseEntryValue(const LineReader& r, std::string_view tok, bool integer_field) {
  if (integer_field) return static_cast<double>(parseInt(r, tok, "value (field 'integer')"));
  double v = 0;
  const char* b = tok.data();
  const char* e = tok.data() + tok.size();
  if (b != e && *b == '+') ++b;
  const auto res = std::from_chars(b, e, v);
  if (res.ec == std::errc::result_out_of_range)
    r.fail("value '" + std::string(tok) + "' is out of the range of double (expected a finite real)");
  if (res.ec != std::errc() || res.ptr != e) r.fail("expected a real value, got '" + std::string(tok) + "'");
  if (!std::isfinite(v)) r.fail("expected a finite real value, got '" + std::string(tok) + "'");
  return v;
}

struct MatrixEntry {
  long long row, col;
  double value;
  int line;
};

// What the banner and the size line announce.
struct MatrixHeader {
  bool coordinate = false, integer = false, symmetric = false;
  long long rows = 0, cols = 0, count = 0;
  int size_line = 0;  // the line of the size line, for the messages on the entry count
};

// The banner '%%MatrixMarket matrix <format> <field> <symmetry>'.
void readBanner(LineReader& r, MatrixHeader& h) {
  std::string line;
  const std::string expected_banner =
      "'%%MatrixMarket matrix coordinate|array real|integer|double general|symmetric'";
  if (!r.nextRaw(line)) r.fail("the file is empty, expected the banner " + expected_banner);
  const auto head = tokens(line);
  if (head.size() != 5 || lower(head[0]) != "%%matrixmarket" || lower(head[1]) != "matrix")
    r.fail("expected the banner " + expected_banner + ", got '" + line + "'");
  const std::string format = lower(head[2]), field = lower(head[3]), symmetry = lower(head[4]);
  if (format != "coordinate" && format != "array")
    r.fail("format '" + head[2] + "' is not supported, expected 'coordinate' or 'array'");
  if (field != "real" && field != "integer" && field != "double")
    r.fail("field '" + head[3] + "' is not supported, expected 'real', 'integer' or 'double'");
  if (symmetry != "general" && symmetry != "symmetric")
    r.fail("symmetry '" + head[4] + "' is not supported, expected 'general' or 'symmetric'");
  h.coordinate = format == "coordinate";
  h.integer = field == "integer";
  h.symmetric = symmetry == "symmetric";
}

// The size line: 'rows cols entries' (coordinate) or 'rows cols' (array).
void readSizeLine(LineReader& r, MatrixHeader& h) {
  std::string line;
  if (!r.nextData(line)) r.fail("the file ends before the size line");
  const auto sz = tokens(line);
  const std::size_t want = h.coordinate ? 3 : 2;
  if (sz.size() != want)
    r.fail(std::string("expected the size line '") + (h.coordinate ? "rows cols entries" : "rows cols") +
           "', got '" + line + "'");
  h.rows = parseInt(r, sz[0], "row count");
  h.cols = parseInt(r, sz[1], "column count");
  // The sparse storage takes 4 bytes per column however few the entries, so a size line alone
  // could ask for gigabytes (found by fuzz_matrix_market: "77777 1342163635 0" allocated
  // 5.4 GB). 1e8 is far beyond the FE models this library reduces (the factorization of K
  // for the modal solve would need much more) and keeps that storage below 0.4 GB.
  constexpr long long kMaxDim = 100000000;
  if (h.rows < 0 || h.cols < 0 || h.rows > kMaxDim || h.cols > kMaxDim)
    r.fail("expected row and column counts in [0, 1e8], got " + sz[0] + " x " + sz[1]);
  if (h.symmetric && h.rows != h.cols)
    r.fail("a symmetric matrix must be square, got " + sz[0] + " x " + sz[1]);
  const long long capacity = h.symmetric ? h.rows * (h.rows + 1) / 2 : h.rows * h.cols;
  h.count = capacity;
  if (h.coordinate) {
    h.count = parseInt(r, sz[2], "entry count");
    if (h.count < 0 || h.count > capacity)
      r.fail("expected an entry count in [0, " + std::to_string(capacity) + "] for a " +
             (h.symmetric ? "symmetric " : "") + sz[0] + " x " + sz[1] + " matrix, got " + sz[2]);
  }
  h.size_line = r.lineNo();
}

// One coordinate data line 'row col value' (1-based indices), stored 0-based.
MatrixEntry coordinateEntry(const LineReader& r, const MatrixHeader& h, const std::string& line) {
  std::string_view t[3];
  const std::size_t nt = fields(line, t, 3);
  MatrixEntry e{};
  e.line = r.lineNo();
  if (nt != 3) r.fail("expected 'row col value', got '" + line + "'");
  e.row = parseInt(r, t[0], "row index");
  e.col = parseInt(r, t[1], "column index");
  if (e.row < 1 || e.row > h.rows || e.col < 1 || e.col > h.cols)
    r.fail("index (" + std::string(t[0]) + ", " + std::string(t[1]) + ") is out of range, expected rows 1.." +
           std::to_string(h.rows) + " and columns 1.." + std::to_string(h.cols));
  if (h.symmetric && e.row < e.col)
    r.fail("entry (" + std::string(t[0]) + ", " + std::string(t[1]) +
           ") is above the diagonal; a symmetric file stores the lower triangle (row >= col)");
  e.row -= 1;
  e.col -= 1;
  e.value = parseEntryValue(r, t[2], h.integer);
  return e;
}

// The data lines after the size line: exactly h.count entries. Array entries run column by
// column (a symmetric array holds the lower triangle of each column).
std::vector<MatrixEntry> readEntries(LineReader& r, const MatrixHeader& h) {
  std::string line;
  std::vector<MatrixEntry> entries;
  entries.reserve(static_cast<std::size_t>(std::min<long long>(h.count, 50000000)));
  long long ai = 0, aj = 0;  // array position (0-based), column by column
  while (r.nextData(line)) {
    if (static_cast<long long>(entries.size()) == h.count)
      r.fail("more entries than the " + std::to_string(h.count) + " announced at line " +
             std::to_string(h.size_line) + ", got '" + line + "'");
    if (h.coordinate) {
      entries.push_back(coordinateEntry(r, h, line));
      continue;
    }
    std::string_view t[1];
    const std::size_t nt = fields(line, t, 1);
    MatrixEntry e{};
    e.line = r.lineNo();
    if (nt != 1) r.fail("expected one value per line (array format), got '" + line + "'");
    e.row = ai;
    e.col = aj;
    e.value = parseEntryValue(r, t[0], h.integer);
    if (++ai == h.rows) {
      ++aj;
      ai = h.symmetric ? aj : 0;
    }
    entries.push_back(e);
  }
  if (static_cast<long long>(entries.size()) != h.count)
    r.fail("the file ends after " + std::to_string(entries.size()) + " entries, but " +
           std::to_string(h.count) + " were announced at line " + std::to_string(h.size_line));
  return entries;
}

// Throws on the first coordinate (row, col) given twice, naming both lines.
void rejectDuplicates(const std::string& path, const std::vector<MatrixEntry>& entries) {
  std::vector<const MatrixEntry*> order(entries.size());
  for (std::size_t k = 0; k < entries.size(); ++k) order[k] = &entries[k];
  std::sort(order.begin(), order.end(), [](const MatrixEntry* a, const MatrixEntry* b) {
    return a->col != b->col ? a->col < b->col : a->row < b->row;
  });
  for (std::size_t k = 1; k < order.size(); ++k)
    if (order[k]->row == order[k - 1]->row && order[k]->col == order[k - 1]->col)
      throw InputError(path, "line " + std::to_string(order[k]->line),
                       "duplicate entry (" + std::to_string(order[k]->row + 1) + ", " +
                           std::to_string(order[k]->col + 1) + "), first given at line " +
                           std::to_string(order[k - 1]->line) + "; expected each entry once");
}

// The sparse matrix of the nonzero entries; a symmetric file's lower triangle is mirrored.
Eigen::SparseMatrix<double> toSparse(const MatrixHeader& h, const std::vector<MatrixEntry>& entries) {
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(entries.size() * (h.symmetric ? 2 : 1));
  for (const MatrixEntry& e : entries) {
    if (e.value == 0) continue;
    trip.emplace_back(static_cast<int>(e.row), static_cast<int>(e.col), e.value);
    if (h.symmetric && e.row != e.col)
      trip.emplace_back(static_cast<int>(e.col), static_cast<int>(e.row), e.value);
  }
  Eigen::SparseMatrix<double> A(static_cast<int>(h.rows), static_cast<int>(h.cols));
  A.setFromTriplets(trip.begin(), trip.end());
  A.makeCompressed();
  return A;
}

}  // namespace

Eigen::SparseMatrix<double> readMatrixMarket(const std::string& path) {
  LineReader r(path);
  MatrixHeader h;
  readBanner(r, h);
  readSizeLine(r, h);
  const std::vector<MatrixEntry> entries = readEntries(r, h);
  if (h.coordinate) rejectDuplicates(path, entries);
  return toSparse(h, entries);
}

void writeMatrixMarket(const std::string& path, const Eigen::SparseMatrix<double>& matrix) {
  for (int c = 0; c < matrix.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(matrix, c); it; ++it)
      if (!std::isfinite(it.value()))
        throw std::invalid_argument("writeMatrixMarket(" + path + "): entry (" +
                                    std::to_string(it.row() + 1) + ", " + std::to_string(it.col() + 1) +
                                    ") is " + num(it.value()) + ", expected a finite value");
  std::ofstream out(path);
  if (!out) throw std::runtime_error("writeMatrixMarket: cannot open '" + path + "' for writing");
  long long nnz = 0;
  for (int c = 0; c < matrix.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(matrix, c); it; ++it)
      if (it.value() != 0) ++nnz;
  out << "%%MatrixMarket matrix coordinate real general\n% written by flextrack\n";
  out << matrix.rows() << ' ' << matrix.cols() << ' ' << nnz << '\n';
  out.precision(17);
  for (int c = 0; c < matrix.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(matrix, c); it; ++it)
      if (it.value() != 0) out << it.row() + 1 << ' ' << it.col() + 1 << ' ' << it.value() << '\n';
  out.flush();
  if (!out) throw std::runtime_error("writeMatrixMarket: writing '" + path + "' failed");
}

}  // namespace flextrack
