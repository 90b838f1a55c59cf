// Tests of the prescribed motion profiles (motion.hpp) against closed forms, finite
// differences and the error theory of the natural cubic spline.
#include <boost/test/unit_test.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "flextrack/track/motion.hpp"

using flextrack::makeConstantAcceleration;
using flextrack::makeConstantSpeed;
using flextrack::makeTabulated;
using flextrack::makeTrapezoidal;
using flextrack::MotionProfile;

namespace {

constexpr double kU = std::numeric_limits<double>::epsilon() / 2;  // unit round-off
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Central differences of s (for s-dot) and of s-dot (for s-ddot) at t, and their error
/// bounds. Truncation: h^2/6 |s'''| for the first, h^2/6 |s''''| for the second; s''' is
/// estimated by the central difference of s-ddot (exact where s-ddot is linear, i.e. on any
/// piece of a cubic), s'''' = 0 on every profile here (pieces of degree <= 3). Round-off: the
/// two values carry u |s| each and the perturbed times u |t| each, giving
/// (2 u |s| + 2 u |t| |s'|) / (2 h); a factor 4 covers the subtraction and scaling.
struct FiniteDifferenceCheck {
  double fd_sdot, bound_sdot, fd_sddot, bound_sddot;
};

FiniteDifferenceCheck finiteDifferences(const MotionProfile& p, double t, double h) {
  FiniteDifferenceCheck c{};
  c.fd_sdot = (p.s(t + h) - p.s(t - h)) / (2 * h);
  c.fd_sddot = (p.sDot(t + h) - p.sDot(t - h)) / (2 * h);
  const double s3 = (p.sDdot(t + h) - p.sDdot(t - h)) / (2 * h);
  const double s_mag = std::abs(p.s(t)) + std::abs(t) * std::abs(p.sDot(t));
  const double sd_mag = std::abs(p.sDot(t)) + std::abs(t) * std::abs(p.sDdot(t));
  c.bound_sdot = h * h / 6 * std::abs(s3) + 4 * kU * s_mag / h + 1e-300;
  c.bound_sddot = 4 * kU * (sd_mag + std::abs(s3) * h) / h + 1e-300;
  return c;
}

void checkDerivatives(const MotionProfile& p, const std::vector<double>& times, double h,
                      const std::string& what) {
  for (double t : times) {
    const auto c = finiteDifferences(p, t, h);
    BOOST_TEST_INFO(what << " t=" << t);
    BOOST_TEST(std::abs(c.fd_sdot - p.sDot(t)) <= c.bound_sdot);
    BOOST_TEST_INFO(what << " t=" << t);
    BOOST_TEST(std::abs(c.fd_sddot - p.sDdot(t)) <= c.bound_sddot);
  }
}

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> out;
  for (int i = 0; i < n; ++i) out.push_back(a + (b - a) * i / (n - 1));
  return out;
}

template <class F>
void expectInvalid(F&& make, const std::string& word) {
  try {
    make();
    BOOST_ERROR("no std::invalid_argument; expected one naming " << word);
  } catch (const std::invalid_argument& e) {
    BOOST_TEST_INFO(e.what());
    BOOST_TEST(std::string(e.what()).find(word) != std::string::npos);
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(constant_speed_and_constant_acceleration_closed_forms) {
  const auto cs = makeConstantSpeed(2.0, 15.0);
  BOOST_TEST(cs->constantSpeed());
  BOOST_TEST(cs->breakpoints(-10, 10).empty());
  const auto ca = makeConstantAcceleration(2.0, 15.0, -0.8);
  BOOST_TEST(!ca->constantSpeed());
  BOOST_TEST(makeConstantAcceleration(2.0, 15.0, 0.0)->constantSpeed());
  for (double t : {-3.0, 0.0, 0.7, 12.5}) {
    // Closed forms evaluated with the same few operations: agreement to a few ulps of the
    // largest term (|v t| <= 190, |a t^2/2| <= 63): 1e-13.
    BOOST_TEST(std::abs(cs->s(t) - (2.0 + 15.0 * t)) <= 1e-13);
    BOOST_TEST(cs->sDot(t) == 15.0);
    BOOST_TEST(cs->sDdot(t) == 0.0);
    BOOST_TEST(std::abs(ca->s(t) - (2.0 + 15.0 * t - 0.4 * t * t)) <= 1e-13);
    BOOST_TEST(std::abs(ca->sDot(t) - (15.0 - 0.8 * t)) <= 1e-13);
    BOOST_TEST(ca->sDdot(t) == -0.8);
  }
  checkDerivatives(*cs, linspace(-3, 12, 16), 1e-3, "constant speed");
  checkDerivatives(*ca, linspace(-3, 12, 16), 1e-3, "constant acceleration");
}

namespace {
// s0 = 10 m, 500 m at v_max = 20 m/s, accel 2, decel 4 m/s^2, from t = 1 s:
// accelerate 10 s over 100 m, decelerate 5 s over 50 m, cruise 350 m in 17.5 s.
constexpr double kS0 = 10, kDist = 500, kVmax = 20, kAcc = 2, kDec = 4, kT0 = 1;
constexpr double kT1 = kT0 + 10, kT2 = kT1 + 17.5, kT3 = kT2 + 5;
}  // namespace

BOOST_AUTO_TEST_CASE(trapezoidal_phases_against_closed_form) {
  const auto p = makeTrapezoidal(kS0, kDist, kVmax, kAcc, kDec, kT0);
  BOOST_TEST(!p->constantSpeed());
  // Breakpoints: start, end of acceleration, end of cruise, stop. All four times are exact
  // in binary (integers and halves), so equality is exact.
  const std::vector<double> expected{kT0, kT1, kT2, kT3};
  BOOST_TEST(p->breakpoints(0, 100) == expected, boost::test_tools::per_element());
  BOOST_TEST(p->breakpoints(5, 30) == (std::vector<double>{kT1, kT2}),
             boost::test_tools::per_element());
  BOOST_TEST(p->breakpoints(kT0, kT3) == (std::vector<double>{kT1, kT2}),
             boost::test_tools::per_element());  // open interval
  // Closed forms per phase; 1e-12 covers a few ulps of |s| <= 510.
  const double tol = 1e-12;
  BOOST_TEST(p->s(0.0) == kS0);
  BOOST_TEST(p->sDot(0.0) == 0.0);
  BOOST_TEST(p->sDdot(0.0) == 0.0);
  BOOST_TEST(std::abs(p->s(6.0) - (kS0 + 0.5 * kAcc * 25)) <= tol);
  BOOST_TEST(std::abs(p->sDot(6.0) - kAcc * 5) <= tol);
  BOOST_TEST(p->sDdot(6.0) == kAcc);
  BOOST_TEST(std::abs(p->s(20.0) - (kS0 + 100 + kVmax * 9)) <= tol);
  BOOST_TEST(p->sDot(20.0) == kVmax);
  BOOST_TEST(p->sDdot(20.0) == 0.0);
  BOOST_TEST(std::abs(p->s(31.0) - (kS0 + 450 + kVmax * 2.5 - 0.5 * kDec * 2.5 * 2.5)) <= tol);
  BOOST_TEST(std::abs(p->sDot(31.0) - (kVmax - kDec * 2.5)) <= tol);
  BOOST_TEST(p->sDdot(31.0) == -kDec);
  BOOST_TEST(p->s(40.0) == kS0 + kDist);  // at rest after the end, exactly the distance
  BOOST_TEST(p->sDot(40.0) == 0.0);
  BOOST_TEST(p->sDdot(40.0) == 0.0);
  // Inside each phase (points >= 2h from the breakpoints).
  std::vector<double> times;
  for (double t : linspace(-2, 40, 85)) {
    const bool near = std::any_of(expected.begin(), expected.end(),
                                  [t](double b) { return std::abs(t - b) < 2e-3; });
    if (!near) times.push_back(t);
  }
  checkDerivatives(*p, times, 1e-3, "trapezoidal");
}

BOOST_AUTO_TEST_CASE(trapezoidal_is_continuous_at_breakpoints_and_travels_the_distance) {
  const auto p = makeTrapezoidal(kS0, kDist, kVmax, kAcc, kDec, kT0);
  // Across a breakpoint b: |s(b+e) - s(b-e)| <= 2 e max|s'| + 2 u |s| and
  // |s'(b+e) - s'(b-e)| <= 2 e max|s''| + 2 u |s'|, with e = 1e-9 s (a jump of s or s' would be
  // O(1)); max|s'| = 20, max|s''| = 4. The jump of s'' is the difference of the phase values.
  const double e = 1e-9;
  const double ddot_jump[] = {kAcc, -kAcc, -kDec, kDec};
  const double breaks[] = {kT0, kT1, kT2, kT3};
  for (int i = 0; i < 4; ++i) {
    const double b = breaks[i];
    BOOST_TEST_INFO("breakpoint " << b);
    BOOST_TEST(std::abs(p->s(b + e) - p->s(b - e)) <= 2 * e * kVmax + 2 * kU * 510 + 4 * kU * 510);
    BOOST_TEST(std::abs(p->sDot(b + e) - p->sDot(b - e)) <= 2 * e * kDec + 2 * kU * kVmax * 4);
    BOOST_TEST(p->sDdot(b + e) - p->sDdot(b - e) == ddot_jump[i]);
    BOOST_TEST(p->sDdot(b) == p->sDdot(b + e));  // right-continuous at the breakpoint
  }
  // The distance from the integral of s-dot (piecewise linear: Simpson's rule on every phase
  // is exact, up to the round-off of ~20 terms of size <= 400: 1e-11), independent of s().
  double integral = 0;
  const double nodes[] = {kT0, kT1, kT2, kT3};
  for (int i = 0; i < 3; ++i) {
    const double a = nodes[i], b = nodes[i + 1];
    integral += (b - a) / 6 * (p->sDot(a) + 4 * p->sDot(0.5 * (a + b)) + p->sDot(b));  // s-dot is continuous
  }
  BOOST_TEST(std::abs(integral - kDist) <= 1e-11);
  BOOST_TEST(p->s(kT3 + 1) - p->s(kT0 - 1) == kDist);
  // Peak speed is v_max over the cruise.
  BOOST_TEST(p->sDot(0.5 * (kT1 + kT2)) == kVmax);
}

BOOST_AUTO_TEST_CASE(trapezoidal_becomes_triangular_when_too_short) {
  // 100 m: reaching 20 m/s needs 100 + 50 m > 100 m. Peak from
  // v^2/(2 accel) + v^2/(2 decel) = 100: v = sqrt(2 * 100 * 2 * 4 / 6) = 16.3299... m/s.
  const double s0 = -5, dist = 100, t0 = 2;
  const auto p = makeTrapezoidal(s0, dist, kVmax, kAcc, kDec, t0);
  const double v_peak = std::sqrt(2 * dist * kAcc * kDec / (kAcc + kDec));
  const double t_peak = t0 + v_peak / kAcc, t_end = t_peak + v_peak / kDec;
  const auto bp = p->breakpoints(0, 100);
  BOOST_REQUIRE_EQUAL(bp.size(), 3u);  // no cruise: start, peak, stop
  // The breakpoints come from the same formulas evaluated in another order: a few ulps of 16.
  BOOST_TEST(bp[0] == t0);
  BOOST_TEST(std::abs(bp[1] - t_peak) <= 1e-14 * 16);
  BOOST_TEST(std::abs(bp[2] - t_end) <= 1e-14 * 16);
  BOOST_TEST(std::abs(p->sDot(t_peak) - v_peak) <= 1e-13 * 16);
  BOOST_TEST(p->sDot(t_peak) < kVmax);
  BOOST_TEST(p->sDdot(t_peak - 1e-6) == kAcc);
  BOOST_TEST(p->sDdot(t_peak + 1e-6) == -kDec);
  // s at the peak: the acceleration distance v^2/(2 accel).
  BOOST_TEST(std::abs(p->s(t_peak) - (s0 + v_peak * v_peak / (2 * kAcc))) <= 1e-12);
  BOOST_TEST(p->s(t_end + 1) == s0 + dist);
  BOOST_TEST(std::abs(p->s(t_peak + 1e-9) - p->s(t_peak - 1e-9)) <= 2e-9 * v_peak + 1e-13);
  checkDerivatives(*p, {2.5, 4.0, 6.0, 11.0, 12.5}, 1e-3, "triangular");
}

BOOST_AUTO_TEST_CASE(natural_spline_reproduces_a_cubic_away_from_its_ends) {
  // s = t^3 - 2 t^2 + t on 41 uniform knots in [0, 4], h = 0.1. A cubic is reproduced exactly
  // by the spline with the true end moments; the natural spline sets them to 0 instead, so
  // its moment errors e_i = M_i - s''(t_i) solve the homogeneous spline equations
  //   e_{i-1} + 4 e_i + e_{i+1} = 0,  e_0 = -s''(0) = 4,  e_N = -s''(4) = -20,
  // whose solution e_i = [e_0 (l^i - l^(2N-i)) + e_N (l^(N-i) - l^(N+i))] / (1 - l^(2N)),
  // l = -(2 - sqrt 3), satisfies |e_i| <= 2 (|e_0| r^i + |e_N| r^(N-i)), r = 2 - sqrt 3 = 0.268.
  // On [t_i, t_i+1] the difference spline - cubic is the cubic with zero values at the knots
  // and moments e_i, e_i+1: c = -(h^2/6) xi (1-xi) ((2-xi) e_i + (1+xi) e_i+1), so
  //   |c| <= h^2/8 E, |c'| <= 2h/3 E, |c''| <= E,  E = max(|e_i|, |e_i+1|).
  // Round-off adds ~ u |s| / h^2 = 1e-16 * 36 / 0.01 ~ 4e-13 to the moments; allowance 1e-11.
  const int N = 40;
  const double h = 0.1;
  Eigen::VectorXd t(N + 1), s(N + 1);
  auto cubic = [](double x) { return x * x * x - 2 * x * x + x; };
  auto cubic1 = [](double x) { return 3 * x * x - 4 * x + 1; };
  auto cubic2 = [](double x) { return 6 * x - 4; };
  for (int i = 0; i <= N; ++i) {
    t[i] = h * i;
    s[i] = cubic(t[i]);
  }
  const auto p = makeTabulated(t, s);
  BOOST_TEST(p->breakpoints(-1, 5).empty());  // C2, and s'' = 0 at both natural ends
  const double r = 2 - std::sqrt(3.0);
  double interior_worst_s = 0, end_error_sddot = 0;
  for (int i = 0; i < N; ++i) {
    const double E = 2 * (4 * std::pow(r, i) + 20 * std::pow(r, N - i - 1));
    for (double xi : {0.25, 0.5, 0.75}) {
      const double x = t[i] + xi * h;
      BOOST_TEST_INFO("interval " << i << " xi " << xi);
      BOOST_TEST(std::abs(p->s(x) - cubic(x)) <= h * h / 8 * E + 1e-11);
      BOOST_TEST_INFO("interval " << i << " xi " << xi);
      BOOST_TEST(std::abs(p->sDot(x) - cubic1(x)) <= 2 * h / 3 * E + 1e-11);
      BOOST_TEST_INFO("interval " << i << " xi " << xi);
      BOOST_TEST(std::abs(p->sDdot(x) - cubic2(x)) <= E + 1e-11);
      if (i >= 10 && i < N - 10) interior_worst_s = std::max(interior_worst_s, std::abs(p->s(x) - cubic(x)));
      if (i == 0 && xi == 0.25) end_error_sddot = std::abs(p->sDdot(x) - cubic2(x));
    }
  }
  // Away from the ends the reproduction is exact to ~2e-8 (bound h^2/8 * 2 * 24 r^10 ~ 1e-7);
  // at the first interval s'' is off by ~ |e_0| (1 - xi) = 3: the bounds are not vacuous.
  BOOST_TEST(interior_worst_s <= h * h / 8 * 2 * 24 * std::pow(r, 10) + 1e-11);
  BOOST_TEST(end_error_sddot > 1.0);
  BOOST_TEST_MESSAGE("natural spline: interior max s error " << interior_worst_s
                                                            << ", s-ddot error near t=0 " << end_error_sddot);
  // Derivatives agree with finite differences of the spline itself (points off the knots).
  checkDerivatives(*p, {0.33, 1.07, 2.51, 3.66}, 1e-4, "natural spline");
  // Linear extrapolation outside the table, with the end slope.
  const double slope_end = p->sDot(4.0);
  BOOST_TEST(std::abs(p->s(5.0) - (s[N] + slope_end)) <= 1e-12 * 40);
  BOOST_TEST(p->sDot(5.0) == slope_end);
  BOOST_TEST(p->sDdot(5.0) == 0.0);
  BOOST_TEST(p->sDot(-1.0) == p->sDot(0.0));
  BOOST_TEST(std::abs(p->s(-1.0) - (s[0] - p->sDot(0.0))) <= 1e-12);
}

BOOST_AUTO_TEST_CASE(steffen_is_monotone_and_exact_on_lines) {
  // A step in position: the natural spline overshoots (s-dot < 0 somewhere), Steffen's
  // interpolant keeps s in [0, 1] and s-dot >= 0 (Steffen 1990, A&A 239:443, monotone by
  // construction). s-ddot of Steffen's C1 interpolant jumps at knots: they are breakpoints.
  Eigen::VectorXd t(7), s(7);
  t << 0, 1, 2, 3, 4, 5, 6;
  s << 0, 0, 0, 1, 1, 1, 1;
  const auto steffen = makeTabulated(t, s, true);
  const auto natural = makeTabulated(t, s, false);
  double min_sdot_steffen = 1, min_sdot_natural = 1, min_s = 1, max_s = 0;
  for (double x : linspace(0, 6, 601)) {
    min_sdot_steffen = std::min(min_sdot_steffen, steffen->sDot(x));
    min_sdot_natural = std::min(min_sdot_natural, natural->sDot(x));
    min_s = std::min(min_s, steffen->s(x));
    max_s = std::max(max_s, steffen->s(x));
  }
  BOOST_TEST(min_sdot_steffen >= -1e-15);
  BOOST_TEST(min_s >= 0.0);
  BOOST_TEST(max_s <= 1.0);
  BOOST_TEST(min_sdot_natural < -0.01);  // the contrast: the natural spline does overshoot
  BOOST_TEST(steffen->breakpoints(0.5, 4.5) == (std::vector<double>{1, 2, 3, 4}),
             boost::test_tools::per_element());
  // Data on a line s = 2 t + 1: Steffen's slopes are the (equal) secants, reproduction exact
  // to round-off (~ u * 13 per value): 1e-13.
  Eigen::VectorXd sl = 2 * t.array() + 1;
  const auto line = makeTabulated(t, sl, true);
  for (double x : {0.2, 1.5, 3.3, 5.9}) {
    BOOST_TEST(std::abs(line->s(x) - (2 * x + 1)) <= 1e-13);
    BOOST_TEST(std::abs(line->sDot(x) - 2) <= 1e-13);
    BOOST_TEST(std::abs(line->sDdot(x)) <= 1e-12);
  }
  checkDerivatives(*steffen, {0.5, 2.5, 3.4, 5.5}, 1e-4, "steffen");
}

BOOST_AUTO_TEST_CASE(bad_input_throws_naming_the_argument) {
  expectInvalid([] { makeConstantSpeed(kNaN, 1); }, "s0 = nan");
  expectInvalid([] { makeConstantSpeed(0, kNaN); }, ": v = nan");
  expectInvalid([] { makeConstantAcceleration(0, 1, kNaN); }, ": a = nan");
  expectInvalid([] { makeTrapezoidal(0, 0, 1, 1, 1); }, "distance = 0");
  expectInvalid([] { makeTrapezoidal(0, 10, -1, 1, 1); }, "v_max");
  expectInvalid([] { makeTrapezoidal(0, 10, 1, 0, 1); }, "accel");
  expectInvalid([] { makeTrapezoidal(0, 10, 1, 1, kNaN); }, "decel");
  expectInvalid([] { makeTrapezoidal(0, 10, 1, 1, 1, kNaN); }, "t_start");
  const Eigen::VectorXd t3 = Eigen::Vector3d(0, 1, 2), s3 = Eigen::Vector3d(0, 1, 4);
  expectInvalid([&] { makeTabulated(t3, Eigen::Vector2d(0, 1)); }, "same number");
  expectInvalid([] { makeTabulated(Eigen::Vector2d(0, 1), Eigen::Vector2d(0, 1)); }, "at least 3");
  expectInvalid([&] { makeTabulated(Eigen::Vector3d(0, 1, 1), s3); }, "strictly increasing");
  expectInvalid([&] { makeTabulated(Eigen::Vector3d(0, 2, 1), s3); }, "t[2]");
  expectInvalid([&] { makeTabulated(t3, Eigen::Vector3d(0, kNaN, 1)); }, "finite");
}
