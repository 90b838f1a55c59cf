// Tests of the additional damping of EN 1991-2:2003, 6.4.6.3.1(3) (railway/en1991_damping.hpp)
// against the formula evaluated by hand.
#include <boost/test/unit_test.hpp>

#include "flextrack/railway/en1991_damping.hpp"

#include <stdexcept>

using namespace flextrack;

// Delta zeta [%] = (0.0187 L - 0.00064 L^2) / (1 - 0.0441 L - 0.0044 L^2 + 0.000255 L^3):
//   L = 5 m:  (0.0935 - 0.016) / (1 - 0.2205 - 0.11 + 0.031875) = 0.0775 / 0.701375 %
//   L = 10 m: (0.187 - 0.064) / (1 - 0.441 - 0.44 + 0.255)      = 0.123 / 0.374 %
//   L = 20 m: (0.374 - 0.256) / (1 - 0.882 - 1.76 + 2.04)        = 0.118 / 0.398 %
// The library evaluates the polynomials, the hand values are their sums: both round each of
// about ten operations, and the denominator at 20 m is 0.398 out of terms up to 2.04 (a
// cancellation of 5x): a relative difference of at most ~5 x 10 ulps = 1e-14; the checks
// below allow 1e-10 % (1e-12 relative).
BOOST_AUTO_TEST_CASE(values_by_hand) {
  BOOST_CHECK_CLOSE(en1991AdditionalDamping(5), 0.0775 / 0.701375 / 100, 1e-10);
  BOOST_CHECK_CLOSE(en1991AdditionalDamping(10), 0.123 / 0.374 / 100, 1e-10);
  BOOST_CHECK_CLOSE(en1991AdditionalDamping(20), 0.118 / 0.398 / 100, 1e-10);
}

BOOST_AUTO_TEST_CASE(spans_under_30_m_only) {
  BOOST_CHECK_THROW(en1991AdditionalDamping(30), std::invalid_argument);
  BOOST_CHECK_THROW(en1991AdditionalDamping(0), std::invalid_argument);
  BOOST_CHECK_THROW(en1991AdditionalDamping(-5), std::invalid_argument);
  BOOST_CHECK_NO_THROW(en1991AdditionalDamping(29.9));
}
