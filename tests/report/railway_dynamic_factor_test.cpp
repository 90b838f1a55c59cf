// The EN 1991-2 6.4.5.2 dynamic factors (flextrack/report/railway_dynamic_factor.hpp) against
// values worked by hand from Eqs. (6.4) and (6.5).
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "flextrack/report/railway_dynamic_factor.hpp"

using namespace flextrack;

BOOST_AUTO_TEST_CASE(phi_2_and_phi_3_are_the_standard_s_formulas) {
  // L = 4 m: sqrt(L) - 0.2 = 1.8; 1.44 / 1.8 + 0.82 = 1.62, 2.16 / 1.8 + 0.73 = 1.93.
  BOOST_TEST(std::abs(en1991Phi2(4.0) - 1.62) < 1e-14);
  BOOST_TEST(std::abs(en1991Phi3(4.0) - 1.93) < 1e-14);
  // L = 16 m: 3.8; 1.44 / 3.8 + 0.82 = 1.198947368..., 2.16 / 3.8 + 0.73 = 1.298421052...
  BOOST_TEST(std::abs(en1991Phi2(16.0) - (0.82 + 1.44 / 3.8)) < 1e-14);
  BOOST_TEST(std::abs(en1991Phi2(16.0) - 1.1989473684) < 1e-9);
  BOOST_TEST(std::abs(en1991Phi3(16.0) - 1.2984210526) < 1e-9);
}

BOOST_AUTO_TEST_CASE(the_factors_are_clamped_to_their_ranges) {
  // L = 1 m: 1.44 / 0.8 + 0.82 = 2.62 -> 1.67; 2.16 / 0.8 + 0.73 = 3.43 -> 2.00.
  BOOST_TEST(en1991Phi2(1.0) == 1.67);
  BOOST_TEST(en1991Phi3(1.0) == 2.00);
  // L = 100 m: 9.8; 0.9669... -> 1.00 and 0.9504... -> 1.00.
  BOOST_TEST(en1991Phi2(100.0) == 1.0);
  BOOST_TEST(en1991Phi3(100.0) == 1.0);
}

BOOST_AUTO_TEST_CASE(lengths_outside_the_formula_are_refused) {
  BOOST_CHECK_THROW(en1991Phi2(0.04), std::invalid_argument);
  BOOST_CHECK_THROW(en1991Phi3(-1.0), std::invalid_argument);
  BOOST_CHECK_THROW(en1991Phi2(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}
