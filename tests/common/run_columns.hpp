#pragma once
/// @file
/// The history column of a RunResult by the start of its name, for Boost.Test programs.

#include <boost/test/unit_test.hpp>

#include <string>

#include "flextrack/simulation/simulation.hpp"

namespace flextrack {

/// Index of the first column of `r` whose name starts with `stem` ("F_w0_y", "r_w0"); fails
/// the test when there is none.
inline int column(const RunResult& r, const std::string& stem) {
  for (size_t c = 0; c < r.columns.size(); ++c)
    if (r.columns[c].rfind(stem, 0) == 0) return static_cast<int>(c);
  BOOST_FAIL("no column " + stem);
  return -1;
}

}  // namespace flextrack
