// NASTRAN bulk data cards (nastran_cards.hpp).

#include "io/nastran_cards.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "flextrack/common/errors.hpp"
#include "common/text_detail.hpp"

namespace flextrack::detail {

namespace {

std::string_view trimmed(std::string_view v) {
  const auto a = v.find_first_not_of(" \t");
  if (a == std::string_view::npos) return {};
  const auto b = v.find_last_not_of(" \t");
  return v.substr(a, b - a + 1);
}

std::string_view column(std::string_view l, std::size_t from, std::size_t width) {
  return from < l.size() ? trimmed(l.substr(from, width)) : std::string_view();
}

bool isDigit(char c) { return c >= '0' && c <= '9'; }

// A NASTRAN real, or false. Grammar: [sign] mantissa [exponent]; mantissa digits with one '.'
// (at least one digit); exponent (E|D)[sign]digits or sign digits (the implied E).
bool parseReal(const std::string& f, double& out) {
  // The normalised text in a fixed buffer (no allocation per value: a 1e6-DOF punch has 1e7).
  struct Buffer {
    char c[80];
    std::size_t n = 0;
    bool full = false;
    Buffer& operator+=(char ch) {
      if (n + 1 < sizeof c) c[n++] = ch;
      else full = true;
      return *this;
    }
    std::size_t size() const { return n; }
    const char* c_str() {
      c[n] = 0;
      return c;
    }
  } s;
  std::size_t i = 0;
  if (i < f.size() && (f[i] == '+' || f[i] == '-')) s += f[i++];
  int digits = 0;
  bool dot = false;
  for (; i < f.size(); ++i) {
    if (isDigit(f[i])) ++digits;
    else if (f[i] == '.' && !dot) dot = true;
    else break;
    s += f[i];
  }
  if (digits == 0 || !dot) return false;  // NASTRAN reals have a decimal point
  if (i < f.size()) {
    const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(f[i])));
    if (c == 'E' || c == 'D') ++i;
    else if (c != '+' && c != '-') return false;
    s += 'E';
    if (i < f.size() && (f[i] == '+' || f[i] == '-')) s += f[i++];
    int ed = 0;
    for (; i < f.size() && isDigit(f[i]); ++i, ++ed) s += f[i];
    if (ed == 0 || i != f.size()) return false;
  }
  if (s.full) return false;
  errno = 0;
  char* end = nullptr;
  const char* text = s.c_str();
  out = std::strtod(text, &end);
  return errno == 0 && end == text + s.size() && std::isfinite(out);
}

bool parseInteger(const std::string& f, long long& out) {
  if (f.empty()) return false;
  std::size_t i = f[0] == '+' || f[0] == '-' ? 1 : 0;
  if (i == f.size()) return false;
  for (std::size_t k = i; k < f.size(); ++k)
    if (!isDigit(f[k])) return false;
  if (f.size() - i > 15) return false;
  out = std::stoll(f);
  return true;
}

// Field f of the card: the next one, reusing the string kept from an earlier card.
void pushField(NastranCard& c, std::string_view f, int line_no) {
  if (c.count == c.fields.size()) {
    c.fields.emplace_back();
    c.lines.push_back(0);
  }
  c.fields[c.count].assign(f.data(), f.size());
  c.lines[c.count] = line_no;
  ++c.count;
}

void appendFields(NastranCard& c, std::string_view l, int line_no, bool free, bool large) {
  if (free) {
    // Comma-separated: the first part is the name or continuation marker; then up to 8 data
    // fields (field 10, the continuation marker, may follow).
    std::size_t start = l.find(',');
    int k = 0;
    while (start != std::string_view::npos && k < 8) {
      const auto comma = l.find(',', start + 1);
      pushField(c, trimmed(l.substr(start + 1, comma == std::string_view::npos ? std::string_view::npos
                                                                                   : comma - start - 1)),
                line_no);
      ++k;
      start = comma;
    }
    for (; k < 8; ++k) pushField(c, {}, line_no);
  } else if (large) {
    for (int k = 0; k < 4; ++k) pushField(c, column(l, 8 + 16 * k, 16), line_no);
  } else {
    for (int k = 0; k < 8; ++k) pushField(c, column(l, 8 + 8 * k, 8), line_no);
  }
}

bool isBeginBulk(std::string_view l) {
  const std::string_view t = trimmed(l);
  if (t.size() < 10) return false;
  static const char key[] = "BEGIN BULK";
  for (std::size_t i = 0; i < 10; ++i)
    if (std::toupper(static_cast<unsigned char>(t[i])) != key[i]) return false;
  return true;
}

bool equalsUpper(std::string_view a, const std::string& upper_b) {
  if (a.size() != upper_b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::toupper(static_cast<unsigned char>(a[i])) != upper_b[i]) return false;
  return true;
}

}  // namespace

const std::string& NastranCard::at(std::size_t k) const {
  static const std::string empty;
  return k < count ? fields[k] : empty;
}

void NastranCard::fail(std::size_t k, const std::string& message) const {
  throw InputError(file, "line " + std::to_string(lineOf(k)), name + " card: " + message);
}

long long NastranCard::integer(std::size_t k, const std::string& what, bool allow_blank, long long blank) const {
  const std::string& f = at(k);
  if (f.empty()) {
    if (allow_blank) return blank;
    fail(k, what + " (field " + std::to_string(k + 2) + ") is blank; expected an integer");
  }
  long long v = 0;
  if (!parseInteger(f, v))
    fail(k, what + " (field " + std::to_string(k + 2) + ") is '" + f + "'; expected an integer");
  return v;
}

double NastranCard::real(std::size_t k, const std::string& what, bool allow_blank, double blank) const {
  const std::string& f = at(k);
  if (f.empty()) {
    if (allow_blank) return blank;
    fail(k, what + " (field " + std::to_string(k + 2) + ") is blank; expected a real number");
  }
  double v = 0;
  if (!parseReal(f, v))
    fail(k, what + " (field " + std::to_string(k + 2) + ") is '" + f +
                "'; expected a finite real number with a decimal point (1., -2.5E+3, 2.5D+03, 2.5-3)");
  return v;
}

void forEachNastranCard(const std::string& path, const std::vector<std::string>& wanted,
                        const std::function<void(const NastranCard&)>& visit) {
  // Pass 1: the last "BEGIN BULK" (the cards start after it).
  int first = 0;
  {
    std::ifstream in(path);
    if (!in) throw InputError(path, "", "cannot open the file for reading");
    int k = 0;
    for (std::string l; std::getline(in, l);) {
      ++k;
      const std::size_t a = l.find_first_not_of(" \t");
      if (a != std::string::npos && (l[a] == 'B' || l[a] == 'b') && isBeginBulk(l)) first = k;
    }
  }
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the file for reading");
  NastranCard c;
  c.file = path;
  bool keep = false;  // the current card is wanted (its continuations go with it)
  bool open = false;  // c holds a wanted card not yet visited
  int line_no = 0;
  for (std::string raw; std::getline(in, raw);) {
    ++line_no;
    if (line_no <= first) continue;
    std::string_view l(raw);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    if (l.empty() || l[0] == '$' || l.find_first_not_of(" \t") == std::string_view::npos) continue;
    if (l.find('\t') != std::string_view::npos)
      throw InputError(path, "line " + std::to_string(line_no),
                       "a tab character; expected fields padded with spaces (tabs are not read)");
    const auto comma = l.find(',');
    const bool free = comma != std::string_view::npos && comma < 10;
    const bool continuation = l[0] == '+' || l[0] == '*' || l[0] == ',' || l[0] == ' ';
    if (continuation) {
      if (keep) appendFields(c, l, line_no, free, !free && l[0] == '*');
      continue;
    }
    if (open) visit(c);
    open = false;
    std::string_view head = trimmed(free ? l.substr(0, comma) : l.substr(0, std::min<std::size_t>(8, l.size())));
    if (equalsUpper(head, "ENDDATA")) break;
    bool large = false;
    if (!head.empty() && head.back() == '*') {
      large = true;
      head = trimmed(head.substr(0, head.size() - 1));
    }
    keep = false;
    for (const std::string& w : wanted)
      if (equalsUpper(head, w)) {
        keep = true;
        c.name = w;
        break;
      }
    if (!keep) continue;
    c.line = line_no;
    c.count = 0;
    appendFields(c, l, line_no, free, large);
    open = true;
  }
  if (open) visit(c);
}

std::vector<NastranCard> readNastranCards(const std::string& path, const std::vector<std::string>& wanted) {
  std::vector<NastranCard> cards;
  forEachNastranCard(path, wanted, [&](const NastranCard& c) {
    NastranCard copy = c;
    copy.fields.resize(c.count);
    copy.lines.resize(c.count);
    cards.push_back(std::move(copy));
  });
  return cards;
}

}  // namespace flextrack::detail
