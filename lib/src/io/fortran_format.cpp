// Fortran FORMAT descriptors and fixed-field input conversion (fortran_format.hpp).

#include "io/fortran_format.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "flextrack/common/errors.hpp"

namespace flextrack::detail {

namespace {

std::string upperNoBlanks(const std::string& s) {
  std::string out;
  for (char c : s)
    if (c != ' ' && c != '\t') out += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

// Reads the digits at s[p...] into v; false if there are none.
bool digits(const std::string& s, std::size_t& p, int& v) {
  const std::size_t start = p;
  long long acc = 0;
  while (p < s.size() && std::isdigit(static_cast<unsigned char>(s[p]))) {
    acc = acc * 10 + (s[p] - '0');
    if (acc > 100000) return false;
    ++p;
  }
  if (p == start) return false;  // v untouched
  v = static_cast<int>(acc);
  return true;
}

}  // namespace

int FortranFormat::valuesPerRecord() const {
  int n = 0;
  for (const FortranField& f : fields) n += f.kind != FortranField::Kind::Skip;
  return n;
}

bool FortranFormat::allOf(FortranField::Kind k) const {
  for (const FortranField& f : fields)
    if (f.kind != FortranField::Kind::Skip && f.kind != k) return false;
  return true;
}

int FortranFormat::recordWidth() const {
  return fields.empty() ? 0 : fields.back().column - 1 + fields.back().width;
}

FortranFormat parseFortranFormat(const std::string& text, const std::string& file, int line,
                                 const std::string& what) {
  auto fail = [&](const std::string& why) {
    throw InputError(file, "line " + std::to_string(line), what + " is '" + text + "': " + why);
  };
  const std::string s = upperNoBlanks(text);
  if (s.size() < 2 || s.front() != '(' || s.back() != ')')
    fail("expected a Fortran format in parentheses, e.g. (16I5) or (3E26.16)");
  const std::string body = s.substr(1, s.size() - 2);
  if (body.find_first_of("()") != std::string::npos)
    fail("a nested group; expected a flat list of edit descriptors such as (1P,4D20.12)");
  FortranFormat f;
  f.text = text;
  int scale = 0, column = 1;
  std::size_t start = 0;
  while (start <= body.size()) {
    const std::size_t comma = body.find(',', start);
    const std::string item = body.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    start = comma == std::string::npos ? body.size() + 1 : comma + 1;
    if (item.empty()) fail("an empty item between commas");
    std::size_t p = 0;
    // An optional scale factor kP (k may be signed), alone or before a descriptor.
    {
      std::size_t q = p;
      int sign = 1;
      if (q < item.size() && (item[q] == '-' || item[q] == '+')) sign = item[q++] == '-' ? -1 : 1;
      int k = 0;
      if (digits(item, q, k) && q < item.size() && item[q] == 'P') {
        scale = sign * k;
        p = q + 1;
        if (p == item.size()) continue;
      }
    }
    int repeat = 1;
    const bool has_repeat = digits(item, p, repeat);
    if (has_repeat && repeat < 1) fail("a repeat count of 0 in '" + item + "'");
    std::string desc;
    while (p < item.size() && std::isalpha(static_cast<unsigned char>(item[p]))) desc += item[p++];
    if (desc == "X") {
      if (p != item.size()) fail("'" + item + "': expected nX");
      f.fields.push_back({FortranField::Kind::Skip, repeat, 0, scale, column});
      column += repeat;
      continue;
    }
    const bool is_int = desc == "I";
    const bool is_real = desc == "E" || desc == "ES" || desc == "EN" || desc == "D" || desc == "F" || desc == "G";
    if (!is_int && !is_real)
      fail("unsupported edit descriptor '" + (desc.empty() ? item : desc) + "' in '" + item +
           "'; expected I, E, ES, EN, D, F, G (numbers), nX or kP");
    int w = 0, d = 0, e = 0;
    if (!digits(item, p, w) || w < 1) fail("'" + item + "' has no field width");
    if (p < item.size() && item[p] == '.') {
      ++p;
      if (!digits(item, p, d)) fail("'" + item + "': expected digits after the '.'");
    } else if (is_real) {
      fail("'" + item + "': a real descriptor needs w.d (e.g. E26.16)");
    }
    if (p < item.size() && item[p] == 'E' && (desc[0] == 'E' || desc == "G")) {
      ++p;
      if (!digits(item, p, e)) fail("'" + item + "': expected the exponent width after 'E'");
    }
    if (p != item.size()) fail("unexpected '" + item.substr(p) + "' in '" + item + "'");
    if (d >= w && is_real) fail("'" + item + "': d >= w");
    for (int r = 0; r < repeat; ++r) {
      f.fields.push_back({is_int ? FortranField::Kind::Integer : FortranField::Kind::Real, w, d, scale, column});
      column += w;
    }
  }
  if (f.valuesPerRecord() == 0) fail("no numeric field");
  return f;
}

std::vector<std::string> recordFields(const std::string& line, const FortranFormat& f) {
  std::vector<std::string> out;
  for (const FortranField& fd : f.fields) {
    if (fd.kind == FortranField::Kind::Skip) continue;
    const std::size_t a = static_cast<std::size_t>(fd.column - 1);
    out.push_back(a < line.size() ? line.substr(a, static_cast<std::size_t>(fd.width)) : std::string());
  }
  return out;
}

bool hasTextPastRecord(const std::string& line, const FortranFormat& f) {
  const std::size_t w = static_cast<std::size_t>(f.recordWidth());
  return line.size() > w && line.find_first_not_of(" \t\r", w) != std::string::npos;
}

FieldRead fortranInteger(const std::string& field, long long& out) {
  std::string s;
  for (char c : field)
    if (c != ' ' && c != '\t' && c != '\r') s += c;
  if (s.empty()) return FieldRead::Blank;
  std::size_t p = 0;
  bool neg = false;
  if (s[0] == '+' || s[0] == '-') neg = s[p++] == '-';
  if (p == s.size()) return FieldRead::Bad;
  long long v = 0;
  for (; p < s.size(); ++p) {
    if (!std::isdigit(static_cast<unsigned char>(s[p]))) return FieldRead::Bad;
    if (v > 100000000000000000LL) return FieldRead::Bad;
    v = v * 10 + (s[p] - '0');
  }
  out = neg ? -v : v;
  return FieldRead::Ok;
}

FieldRead fortranReal(const std::string& field, const FortranField& f, double& out) {
  std::string s;
  for (char c : field)
    if (c != ' ' && c != '\t' && c != '\r') s += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (s.empty()) return FieldRead::Blank;
  std::size_t p = 0;
  std::string mant;
  if (s[p] == '+' || s[p] == '-') mant += s[p++];
  bool point = false, any_digit = false;
  for (; p < s.size(); ++p) {
    if (std::isdigit(static_cast<unsigned char>(s[p]))) {
      mant += s[p];
      any_digit = true;
    } else if (s[p] == '.' && !point) {
      mant += '.';
      point = true;
    } else {
      break;
    }
  }
  if (!any_digit) return FieldRead::Bad;
  bool has_exp = false;
  long long exp = 0;
  if (p < s.size()) {
    // An exponent: E, D or Q with an optional sign, or a bare sign ("1.5-3").
    if (s[p] == 'E' || s[p] == 'D' || s[p] == 'Q') ++p;
    else if (s[p] != '+' && s[p] != '-') return FieldRead::Bad;
    bool neg = false;
    if (p < s.size() && (s[p] == '+' || s[p] == '-')) neg = s[p++] == '-';
    if (p == s.size()) return FieldRead::Bad;
    for (; p < s.size(); ++p) {
      if (!std::isdigit(static_cast<unsigned char>(s[p])) || exp > 100000) return FieldRead::Bad;
      exp = exp * 10 + (s[p] - '0');
    }
    if (neg) exp = -exp;
    has_exp = true;
  }
  if (!point) exp -= f.decimals;      // implied decimal point
  if (!has_exp) exp -= f.scale;       // kP applies to a real without an exponent only
  const std::string norm = mant + "e" + std::to_string(exp);
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(norm.c_str(), &end);
  if (errno != 0 || end != norm.c_str() + norm.size() || !std::isfinite(v)) return FieldRead::Bad;
  out = v;
  return FieldRead::Ok;
}

}  // namespace flextrack::detail
