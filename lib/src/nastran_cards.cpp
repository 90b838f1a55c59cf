// NASTRAN bulk data cards (nastran_cards.hpp).

#include "nastran_cards.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "flextrack/errors.hpp"
#include "text_detail.hpp"

namespace flextrack::detail {

namespace {

std::string column(const std::string& l, std::size_t from, std::size_t width) {
  return from < l.size() ? trim(l.substr(from, width)) : "";
}

bool isDigit(char c) { return c >= '0' && c <= '9'; }

// A NASTRAN real, or false. Grammar: [sign] mantissa [exponent]; mantissa digits with one '.'
// (at least one digit); exponent (E|D)[sign]digits or sign digits (the implied E).
bool parseReal(const std::string& f, double& out) {
  std::size_t i = 0;
  std::string s;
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
  errno = 0;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return errno == 0 && end == s.c_str() + s.size() && std::isfinite(out);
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

void appendFields(NastranCard& c, const std::string& l, int line_no, bool free, bool large) {
  std::vector<std::string> fs;
  if (free) {
    std::size_t start = 0;
    std::vector<std::string> parts;
    while (true) {
      const auto comma = l.find(',', start);
      parts.push_back(trim(l.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    // parts[0] is the name or continuation marker; then up to 8 data fields (field 10, the
    // continuation marker, may follow).
    for (std::size_t k = 1; k < parts.size() && k <= 8; ++k) fs.push_back(parts[k]);
    while (fs.size() < 8) fs.emplace_back();
  } else if (large) {
    for (int k = 0; k < 4; ++k) fs.push_back(column(l, 8 + 16 * k, 16));
  } else {
    for (int k = 0; k < 8; ++k) fs.push_back(column(l, 8 + 8 * k, 8));
  }
  for (auto& f : fs) {
    c.fields.push_back(f);
    c.lines.push_back(line_no);
  }
}

}  // namespace

const std::string& NastranCard::at(std::size_t k) const {
  static const std::string empty;
  return k < fields.size() ? fields[k] : empty;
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

std::vector<NastranCard> readNastranCards(const std::string& path, const std::vector<std::string>& wanted) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the file for reading");
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) {
    if (!l.empty() && l.back() == '\r') l.pop_back();
    lines.push_back(l);
  }
  std::size_t first = 0;
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (upper(trim(lines[i])).rfind("BEGIN BULK", 0) == 0) first = i + 1;
  std::vector<NastranCard> cards;
  bool keep = false;  // the current card is wanted (its continuations go with it)
  for (std::size_t i = first; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    const int line_no = static_cast<int>(i) + 1;
    if (trim(l).empty() || l[0] == '$') continue;
    if (l.find('\t') != std::string::npos)
      throw InputError(path, "line " + std::to_string(line_no),
                       "a tab character; expected fields padded with spaces (tabs are not read)");
    const std::string name_field = l.substr(0, std::min<std::size_t>(8, l.size()));
    const auto comma = l.find(',');
    const bool free = comma != std::string::npos && comma < 10;
    const std::string head = free ? trim(l.substr(0, comma)) : trim(name_field);
    const bool continuation = l[0] == '+' || l[0] == '*' || l[0] == ',' || l[0] == ' ';
    if (continuation) {
      if (keep) appendFields(cards.back(), l, line_no, free, !free && l[0] == '*');
      continue;
    }
    std::string name = upper(head);
    if (name == "ENDDATA") break;
    bool large = false;
    if (!name.empty() && name.back() == '*') {
      large = true;
      name.pop_back();
      name = trim(name);
    }
    keep = std::find(wanted.begin(), wanted.end(), name) != wanted.end();
    if (!keep) continue;
    NastranCard c;
    c.name = name;
    c.line = line_no;
    c.file = path;
    appendFields(c, l, line_no, free, large);
    cards.push_back(std::move(c));
  }
  return cards;
}

}  // namespace flextrack::detail
