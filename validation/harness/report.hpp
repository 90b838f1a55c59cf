#pragma once
/// @file
/// Report output of the validation harness (header-only): one Table written both as CSV and as
/// a Markdown table, history CSV files, and gnuplot scripts run to PNG.

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace flextrack::validation::harness {

/// printf-style %.*g of a number; "nan" stays "nan".
inline std::string num(double v, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

/// A table of formatted cells with a header row.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  void add(std::vector<std::string> row) {
    if (row.size() != header.size())
      throw std::invalid_argument("Table::add: " + std::to_string(row.size()) + " cells, expected " +
                                  std::to_string(header.size()));
    rows.push_back(std::move(row));
  }
  std::string markdown() const {
    std::string s = "|";
    for (const auto& h : header) s += " " + h + " |";
    s += "\n|";
    for (std::size_t i = 0; i < header.size(); ++i) s += "---|";
    s += "\n";
    for (const auto& r : rows) {
      s += "|";
      for (const auto& c : r) s += " " + c + " |";
      s += "\n";
    }
    return s;
  }
  std::string csv() const {
    auto line = [](const std::vector<std::string>& v) {
      std::string s;
      for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
      return s + "\n";
    };
    std::string s = line(header);
    for (const auto& r : rows) s += line(r);
    return s;
  }
};

inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << text;
  if (!out) throw std::runtime_error("write failed: " + path);
}

/// Columns of equal length as a CSV file (full precision).
inline void writeColumns(const std::string& path, const std::vector<std::string>& names,
                         const std::vector<Eigen::VectorXd>& cols) {
  if (names.size() != cols.size() || cols.empty()) throw std::invalid_argument("writeColumns: " + path);
  std::string s;
  for (std::size_t j = 0; j < names.size(); ++j) s += (j ? "," : "") + names[j];
  s += "\n";
  for (Eigen::Index i = 0; i < cols[0].size(); ++i) {
    for (std::size_t j = 0; j < cols.size(); ++j) {
      if (cols[j].size() != cols[0].size()) throw std::invalid_argument("writeColumns: ragged " + path);
      s += (j ? "," : "") + num(cols[j][i], 12);
    }
    s += "\n";
  }
  writeText(path, s);
}

/// Write `script` to DIR/NAME.gp (it must set its own output NAME.png, relative to DIR) and run
/// gnuplot in DIR. @throws std::runtime_error if gnuplot fails or writes no PNG.
inline void gnuplot(const std::string& dir, const std::string& name, const std::string& script) {
  const std::string head = "set terminal pngcairo size 1000,700 noenhanced font ',10'\nset output '" + name +
                           ".png'\nset datafile separator ','\nset key autotitle columnhead\n";
  writeText(dir + "/" + name + ".gp", head + script);
  const std::string cmd = "cd '" + dir + "' && gnuplot '" + name + ".gp'";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("gnuplot failed on " + dir + "/" + name + ".gp");
  std::ifstream png(dir + "/" + name + ".png", std::ios::binary | std::ios::ate);
  if (!png || png.tellg() <= 0) throw std::runtime_error("gnuplot wrote no " + dir + "/" + name + ".png");
}

}  // namespace flextrack::validation::harness
