// A user's train from a CSV file (train_file.hpp).

#include "flextrack/railway/train_file.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "common/text_detail.hpp"
#include "flextrack/common/errors.hpp"

namespace flextrack {

namespace {

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

using detail::lower;

/// The comma-separated fields of a line, trimmed.
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(trim(f));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

/// A finite number that is the whole field, or nothing.
bool parseNumber(const std::string& f, double& x) {
  if (f.empty()) return false;
  char* end = nullptr;
  errno = 0;
  x = std::strtod(f.c_str(), &end);
  return errno == 0 && end == f.c_str() + f.size() && std::isfinite(x);
}

/// The header: returns the load unit's factor to N (1e3 for kN, 1 for N).
double readHeader(const std::vector<std::string>& h, const std::string& path, const std::string& where) {
  const std::string expected = "the header \"position [m], load [kN]\" (or \"load [N]\")";
  std::string found;
  for (std::size_t i = 0; i < h.size(); ++i) found += (i ? ", " : "") + h[i];
  if (h.size() != 2 || lower(h[0]) != "position [m]")
    throw InputError(path, where, "found \"" + found + "\", expected " + expected);
  const std::string load = lower(h[1]);
  if (load == "load [kn]") return 1e3;
  if (load == "load [n]") return 1.0;
  throw InputError(path, where, "found \"" + found + "\", expected " + expected);
}

}  // namespace

std::vector<TrainAxle> parseTrainFile(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  std::string line;
  int number = 0;
  double load_factor = 0;  // 0 until the header is read
  std::vector<TrainAxle> axles;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::string where = "line " + std::to_string(number);
    const std::vector<std::string> f = fields(t);
    if (load_factor == 0) {
      load_factor = readHeader(f, path, where);
      continue;
    }
    TrainAxle a;
    if (f.size() != 2 || !parseNumber(f[0], a.position) || !parseNumber(f[1], a.load))
      throw InputError(path, where, "found \"" + t + "\", expected two numbers: position [m], load");
    if (axles.empty() && a.position != 0)
      throw InputError(path, where, "found position " + f[0] + ", expected 0: positions are measured from the front axle");
    if (!axles.empty() && !(a.position > axles.back().position))
      throw InputError(path, where, "found position " + f[0] + ", expected a position greater than the previous axle's");
    if (!(a.load > 0)) throw InputError(path, where, "found load " + f[1] + ", expected a load > 0");
    a.load *= load_factor;
    axles.push_back(a);
  }
  if (load_factor == 0) throw InputError(path, "", "no header: expected the line \"position [m], load [kN]\" and one line per axle");
  if (axles.empty()) throw InputError(path, "", "no axle: expected one line \"position, load\" per axle after the header");
  return axles;
}

std::vector<TrainAxle> readTrainFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "", "cannot open the train file");
  std::ostringstream ss;
  ss << f.rdbuf();
  return parseTrainFile(ss.str(), path);
}

}  // namespace flextrack
