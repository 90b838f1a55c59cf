#pragma once
// Private helpers for error messages and for the text the library writes.
#include <cctype>
#include <cstdio>
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

namespace flextrack::detail {

/// One CSV line into fields (RFC 4180 quotes, as cases.csv writes them).
inline std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') out.back() += '"', ++i;
    else if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) out.emplace_back();
    else out.back() += c;
  }
  return out;
}

/// `s` without its leading and trailing blanks (space, tab, carriage return).
inline std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

/// `s` in ASCII upper case (the FE formats' keywords and labels are case-insensitive).
inline std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

/// `s` in ASCII lower case (keywords read case-insensitively: Matrix Market banners, CSV headers).
inline std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// The comma-separated fields of a line, each trimmed (an empty field stays, as "").
inline std::vector<std::string> splitCommas(const std::string& l) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = l.find(',', start);
    out.push_back(trim(l.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

/// A double in %g style with `digits` significant digits (all 17 by default, for messages that
/// quote the value found; fewer for figures a person reads).
inline std::string num(double v, int digits = 17) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

/// Quote for /bin/sh: 'text' with embedded ' as '\''.
inline std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// The names of the global axes by index: kAxisNames[c] for c = 0, 1, 2.
inline constexpr const char* kAxisNames = "xyz";

/// `text` shortened to about `limit` characters for a message, keeping what identifies it. A
/// text with a path separator ('/' or '\') keeps its head, an ellipsis and its whole last
/// component, the file name: "/home/me/very/long/clo.../no_such_file.mtx" (a file name longer
/// than the limit is kept whole). Other texts keep their head and end in "...". A text within
/// the limit is returned unchanged.
inline std::string shortenForMessage(const std::string& text, std::size_t limit = 60) {
  if (text.size() <= limit) return text;
  const std::size_t sep = text.find_last_of("/\\");
  if (sep == std::string::npos) return text.substr(0, limit - 3) + "...";
  const std::size_t head_min = 12;  // enough to see where the path starts
  const std::size_t tail = text.size() - sep;  // separator, file name (and a closing quote)
  const std::size_t head = tail + 3 + head_min <= limit ? limit - 3 - tail : head_min;
  if (head >= sep) return text;  // nothing to cut before the file name
  return text.substr(0, head) + "..." + text.substr(sep);
}

/// `s` as a gnuplot string literal in double quotes (backslash and quote escaped).
inline std::string gnuplotQuote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace flextrack::detail
