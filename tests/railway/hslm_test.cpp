// Tests of the high-speed load models (railway/hslm.hpp) against EN 1991-2:2003, 6.4.6.1.1:
// Table 6.3 (N, D, d, P of HSLM-A1 .. A10) and the dimensions of Figure 6.12 (power car axles
// 3 m, 11 m, 3 m apart, 3.525 m from the power car's last axle to the end coach's first, the
// articulated bogies D apart), and HSLM-B of Figure 6.13.
#include <boost/test/unit_test.hpp>

#include "flextrack/railway/hslm.hpp"

#include <cmath>
#include <stdexcept>

using namespace flextrack;

namespace {

// Positions are sums of a few decimal dimensions (at most ~400 m): each sum rounds by half an
// ulp of 400 m (3e-14 m), and the comparisons below are of differences of two such sums.
constexpr double kTol = 1e-12;

/// Table 6.3 written out again (N, D [m], d [m], P [kN]), to check the library's copy.
struct Row {
  int N;
  double D, d, P;
};
constexpr Row kTable[10] = {{18, 18, 2.0, 170}, {17, 19, 3.5, 200}, {16, 20, 2.0, 180}, {15, 21, 3.0, 190},
                            {14, 22, 2.0, 170}, {13, 23, 2.0, 180}, {13, 24, 2.0, 190}, {12, 25, 2.5, 190},
                            {11, 26, 2.0, 210}, {11, 27, 2.0, 210}};

}  // namespace

BOOST_AUTO_TEST_CASE(table_6_3_parameters) {
  for (int i = 1; i <= 10; ++i) {
    const HslmAParameters p = hslmAParameters(i);
    const Row& r = kTable[i - 1];
    BOOST_TEST(p.coaches == r.N);
    BOOST_TEST(p.coach_length == r.D);
    BOOST_TEST(p.bogie_axles == r.d);
    BOOST_TEST(p.axle_load == r.P * 1e3);
  }
  BOOST_CHECK_THROW(hslmAParameters(0), std::invalid_argument);
  BOOST_CHECK_THROW(hslmAParameters(11), std::invalid_argument);
}

// Every universal train: the axle count 8 + 4 + 2 (N + 1), the length between the end axles,
// the total load, and each spacing of Figure 6.12 read off the list.
BOOST_AUTO_TEST_CASE(figure_6_12_geometry_of_all_ten_trains) {
  for (int i = 1; i <= 10; ++i) {
    BOOST_TEST_CONTEXT("HSLM-A" << i) {
      const Row& r = kTable[i - 1];
      const std::vector<TrainAxle> a = hslmAAxles(i);
      const int n = static_cast<int>(a.size());
      BOOST_TEST(n == 8 + 4 + 2 * (r.N + 1));
      // Length: the power car (17 m between its end axles), 3.525 m to the end coach, then
      // from the end coach's first axle to the last articulated bogie's centre, mirrored.
      // The coupling sits 3.525 / 2 behind the power car; bogie centres at coupling + k D.
      const double coupling = 17 + 3.525 / 2;
      BOOST_TEST(std::abs(a.back().position - (2 * coupling + (r.N + 2) * r.D)) < kTol);
      double total = 0;
      for (const TrainAxle& x : a) total += x.load;
      BOOST_TEST(std::abs(total - n * r.P * 1e3) < 1e-9 * total);
      BOOST_TEST(a.front().position == 0.0);
      // Power cars: axles 3, 11, 3 m apart at both ends; 3.525 m to the end coach.
      const double pc[4] = {3.0, 11.0, 3.0, 3.525};
      for (int k = 0; k < 4; ++k) {
        BOOST_TEST(std::abs(a[k + 1].position - a[k].position - pc[k]) < kTol);
        BOOST_TEST(std::abs(a[n - 1 - k].position - a[n - 2 - k].position - pc[k]) < kTol);
      }
      // End coaches' outer bogies: spacing d.
      BOOST_TEST(std::abs(a[5].position - a[4].position - r.d) < kTol);
      BOOST_TEST(std::abs(a[n - 5].position - a[n - 6].position - r.d) < kTol);
      // The N + 1 articulated bogies: axle spacing d, centres D apart, the first D behind the
      // coupling.
      for (int k = 0; k <= r.N; ++k) {
        const TrainAxle& f = a[6 + 2 * k];
        const TrainAxle& b = a[7 + 2 * k];
        BOOST_TEST(std::abs(b.position - f.position - r.d) < kTol);
        const double centre = (f.position + b.position) / 2;
        BOOST_TEST(std::abs(centre - (coupling + (k + 1) * r.D)) < kTol);
      }
      // Symmetric: the rear is the front's mirror image.
      for (int k = 0; k < n; ++k)
        BOOST_TEST(std::abs(a[k].position + a[n - 1 - k].position - a.back().position) < kTol);
      for (int k = 1; k < n; ++k) BOOST_TEST(a[k].position > a[k - 1].position);
    }
  }
}

// HSLM-A1 axle by axle at its ends (Figure 6.12 with N = 18, D = 18 m, d = 2 m): power car
// 0, 3, 14, 17; end coach bogie 20.525, 22.525; first articulated bogie centred at
// 18.7625 + 18 = 36.7625, axles 35.7625 and 37.7625; the last axle at 37.525 + 20 x 18 =
// 397.525 m, 50 axles. (The same values are in published axle lists of HSLM-A1.)
BOOST_AUTO_TEST_CASE(hslm_a1_axles_by_hand) {
  const std::vector<TrainAxle> a = hslmAAxles(1);
  BOOST_TEST_REQUIRE(a.size() == 50u);
  const double head[8] = {0, 3, 14, 17, 20.525, 22.525, 35.7625, 37.7625};
  const double tail[8] = {359.7625, 361.7625, 375, 377, 380.525, 383.525, 394.525, 397.525};
  for (int k = 0; k < 8; ++k) {
    BOOST_TEST(std::abs(a[k].position - head[k]) < kTol);
    BOOST_TEST(std::abs(a[42 + k].position - tail[k]) < kTol);
  }
  for (const TrainAxle& x : a) BOOST_TEST(x.load == 170e3);
}

BOOST_AUTO_TEST_CASE(hslm_b_uniform_forces) {
  const std::vector<TrainAxle> b = hslmBAxles(12, 2.75);
  BOOST_TEST_REQUIRE(b.size() == 12u);
  for (int k = 0; k < 12; ++k) {
    BOOST_TEST(b[k].position == k * 2.75);
    BOOST_TEST(b[k].load == 170e3);
  }
  BOOST_CHECK_THROW(hslmBAxles(0, 3.0), std::invalid_argument);
  BOOST_CHECK_THROW(hslmBAxles(10, 0.0), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(names) {
  BOOST_TEST(hslmNames().size() == 11u);
  BOOST_TEST(hslmAIndex("HSLM-A1") == 1);
  BOOST_TEST(hslmAIndex("HSLM-A10") == 10);
  BOOST_TEST(hslmAIndex("HSLM-A11") == 0);
  BOOST_TEST(hslmAIndex("HSLM-B") == 0);
}
