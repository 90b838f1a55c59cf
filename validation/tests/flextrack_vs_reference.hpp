#pragma once
// Shared by the harness tests that put a flextrack run beside a reference (Simbody, a dense
// solution) sampled at the same output times: the column lookup and the comparison with
// flextrack's own error estimate from a run at half the step.

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "common/run_columns.hpp"
#include "flextrack/simulation/simulation.hpp"

namespace flextrack::validation::compare {

using flextrack::column;  // tests/common/run_columns.hpp

/// One output column of flextrack and the reference's value at sample i.
struct Quantity {
  std::string column;
  std::function<double(int)> reference;
};

/// flextrack at dt (a) and dt/2 (b) against references, sample by sample. Tolerance: flextrack's
/// error at dt/2 by step halving (second order: |x(dt) - x(dt/2)| / 3), times 3 for the
/// pre-asymptotic mix of modes; plus the reference's own error, `ref_rel` of the peak.
inline void againstReference(const flextrack::RunResult& a, const flextrack::RunResult& b,
                             const std::vector<Quantity>& qs, double ref_rel) {
  BOOST_REQUIRE(a.rows.size() == b.rows.size());
  const int n = static_cast<int>(b.rows.size());
  for (const Quantity& q : qs) {
    const int c = column(b, q.column);
    double peak = 0, diff = 0, est = 0;
    for (int i = 0; i < n; ++i) {
      peak = std::max(peak, std::abs(b.rows[i](c)));
      diff = std::max(diff, std::abs(b.rows[i](c) - q.reference(i)));
      est = std::max(est, std::abs(a.rows[i](c) - b.rows[i](c)) / 3);
    }
    BOOST_TEST_MESSAGE(q.column << ": flextrack - reference " << diff << " of peak " << peak
                                << ", flextrack's error estimate " << est);
    BOOST_TEST(peak > 0);
    BOOST_TEST(diff <= 3 * est + ref_rel * peak, q.column << ": " << diff << " > " << 3 * est + ref_rel * peak);
  }
}

}  // namespace flextrack::validation::compare
