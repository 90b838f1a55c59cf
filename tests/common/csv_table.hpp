#pragma once
/// @file
/// A CSV file the CLI writes (history.csv, cases.csv, envelope.csv) as its header and rows of
/// cells, for Boost.Test programs. A cell in double quotes may hold commas ("" is a quote).

#include <boost/test/unit_test.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/text_detail.hpp"

namespace flextrack::testing {

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  /// Index of the column `name`; fails the test when there is none.
  int col(const std::string& name) const {
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == name) return static_cast<int>(c);
    BOOST_FAIL("no column \"" + name + "\"");
    return -1;
  }
  double num(std::size_t r, const std::string& name) const { return std::strtod(rows[r][col(name)].c_str(), nullptr); }
};

/// The file at `path`: its first line as the header, the other non-empty lines as rows.
inline Csv readCsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  Csv out;
  bool first = true;
  for (std::string line; std::getline(in, line);) {
    if (first) out.header = flextrack::detail::csvFields(line);
    else if (!line.empty()) out.rows.push_back(flextrack::detail::csvFields(line));
    first = false;
  }
  return out;
}

}  // namespace flextrack::testing
