// The linearised Hertz contact spring (flextrack/railway/hertz_contact.hpp): its stiffness
// against the closed form and against the tangent of Hertz's law, the per-wheel stiffnesses of a
// coach from its static loads, and the frequencies of the coach on those springs (wheels held)
// against the bounce chain written by hand and solved in closed form (docs/theory.md, "Rail
// vehicles", "Contact spring").
#include <boost/test/unit_test.hpp>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "common/coach_equations.hpp"
#include "flextrack/railway/coach.hpp"
#include "flextrack/railway/hertz_contact.hpp"

using namespace flextrack;

namespace {

constexpr double kG = 9.81;
constexpr double kHertz = 4.0e-8;  // G [m/N^(2/3)]: 7e4 N compresses a wheel by 6.8e-5 m
const Eigen::Vector3d kOrigin(0, 0, 0), kE = Eigen::Vector3d::UnitX(), kUp = Eigen::Vector3d::UnitY();
const Eigen::Vector3d kGravity(0, -kG, 0);

RailVehicle planar(const TrainSpec& t) { return makeRailVehicle(t, 2, kOrigin, kE, kUp); }

TrainSpec oneCoach() {
  TrainSpec t;
  t.coaches = {testing::exampleCoach()};
  return t;
}


}  // namespace

using testing::fixedInterfaceEigenvalues;
using testing::nearest;

BOOST_AUTO_TEST_CASE(linearised_stiffness_is_the_tangent_of_hertz_law) {
  // delta = G P^(2/3), so P(delta) = (delta / G)^(3/2) and dP/d delta = (3 / (2 G)) (delta / G)^(1/2)
  // = 3 / (2 G) P0^(1/3) at delta0 = G P0^(2/3).
  for (double p0 : {1e3, 7e4, 1.25e5}) {
    const double k = linearisedHertzStiffness(kHertz, p0);
    BOOST_TEST(std::abs(k - 1.5 / kHertz * std::cbrt(p0)) <= 4e-16 * k);
    // The central difference of P(delta) with step h = 1e-4 delta0: truncation error
    // P''' h^2 / 6 relative ~ (3/8)(1/6) 1e-8 = 6e-10 of k, rounding eps P / h ~ 1e-16 x 1.5e4
    // relative: 1e-8 holds both.
    const double d0 = kHertz * std::pow(p0, 2.0 / 3), h = 1e-4 * d0;
    const auto P = [](double d) { return std::pow(d / kHertz, 1.5); };
    BOOST_TEST(std::abs((P(d0 + h) - P(d0 - h)) / (2 * h) - k) <= 1e-8 * k);
  }
  BOOST_CHECK_THROW(linearisedHertzStiffness(0.0, 7e4), std::invalid_argument);
  BOOST_CHECK_THROW(linearisedHertzStiffness(kHertz, -1.0), std::invalid_argument);
  BOOST_CHECK_THROW(linearisedHertzStiffness(std::nan(""), 7e4), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(every_wheel_gets_the_stiffness_of_its_static_load) {
  const CoachSpec c = testing::exampleCoach();
  const TrainSpec t = withHertzContact(oneCoach(), kHertz, kGravity, planar);
  BOOST_TEST_REQUIRE(t.wheel_contact_stiffness.size() == 4u);
  // A symmetric coach: every wheel carries m_c/4 + m_b/2 + m_w (statics, staticWheelLoads to
  // 1e-10, coach_test); k_H ~ Q0^(1/3) carries a third of that relative error.
  const double q0 = kG * (c.car_body_mass / 4 + c.bogie_mass / 2 + c.wheelset_mass);
  const double k = 1.5 / kHertz * std::cbrt(q0);
  for (double kw : t.wheel_contact_stiffness) BOOST_TEST(std::abs(kw - k) <= 1e-10 * k);
  // The vehicle puts them between the wheelsets and their contact points.
  const RailVehicle v = planar(t);
  const Eigen::MatrixXd K(v.model.K);
  for (int w = 0; w < 4; ++w) {
    const int cy = v.model.dof(v.contact_nodes[w], Uy);
    BOOST_TEST(K(cy, cy) == t.wheel_contact_stiffness[w]);
  }
  // The springs in series with the primary suspension leave the static loads of the coach as
  // they were (statically determinate).
  for (double q : staticWheelLoads(v, kGravity)) BOOST_TEST(std::abs(q - q0) <= 1e-10 * q0);
  // One stiffness per wheel, or none.
  TrainSpec short_list = t;
  short_list.wheel_contact_stiffness.pop_back();
  BOOST_CHECK_THROW(planar(short_list), std::invalid_argument);
  // A wheel with no static load has no tangent stiffness.
  BOOST_CHECK_THROW(withHertzContact(oneCoach(), kHertz, Eigen::Vector3d(0, 0, -kG), planar), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(wheelsets_on_the_hertz_springs_hop_at_the_closed_form_frequency) {
  const CoachSpec c = testing::exampleCoach();
  const TrainSpec t = withHertzContact(oneCoach(), kHertz, kGravity, planar);
  const double kh = t.wheel_contact_stiffness[0];
  const Eigen::VectorXd lambda = fixedInterfaceEigenvalues(planar(t));
  BOOST_TEST_REQUIRE(lambda.size() == 10);
  // The motion where the two bogies bounce alike and the four wheelsets hop alike is the chain
  //   m_c y_c'' + 2 k2 (y_c - y_b) = 0,
  //   m_b y_b'' + k2 (y_b - y_c) + 2 k1 (y_b - w) = 0,
  //   m_w w'' + k1 (w - y_b) + k_H w = 0,
  // whose omega^2 are the roots of det(A - lambda I), A = M^-1 K of the chain: the cubic
  // lambda^3 - c2 lambda^2 + c1 lambda - c0, solved by the trigonometric formula (three real roots).
  const double k1 = c.primary_stiffness, k2 = c.secondary_stiffness;
  const double a11 = 2 * k2 / c.car_body_mass, a12 = -2 * k2 / c.car_body_mass;
  const double a21 = -k2 / c.bogie_mass, a22 = (k2 + 2 * k1) / c.bogie_mass, a23 = -2 * k1 / c.bogie_mass;
  const double a32 = -k1 / c.wheelset_mass, a33 = (k1 + kh) / c.wheelset_mass;
  const double c2 = a11 + a22 + a33;
  const double c1 = a11 * a22 - a12 * a21 + a11 * a33 + a22 * a33 - a23 * a32;
  const double c0 = a11 * (a22 * a33 - a23 * a32) - a12 * a21 * a33;
  // lambda = x + c2 / 3: x^3 + p x + q = 0.
  const double p = c1 - c2 * c2 / 3, q = -2 * c2 * c2 * c2 / 27 + c2 * c1 / 3 - c0;
  const double r = 2 * std::sqrt(-p / 3), phi = std::acos(3 * q / (p * r)) / 3;
  // Tolerance: the generalized eigensolver's absolute error ~ eps lambda_max; relative to the
  // smallest chain root (~20 1/s^2 against lambda_max ~ 9e5) that is ~1e-11; the cubic's roots
  // by the trigonometric formula lose ~ eps lambda_max / lambda too. 1e-8 holds both.
  for (int k = 0; k < 3; ++k) {
    const double root = c2 / 3 + r * std::cos(phi - 2 * std::numbers::pi * k / 3);
    BOOST_TEST_MESSAGE("chain root " << k << ": omega = " << std::sqrt(root) << " rad/s");
    BOOST_TEST(nearest(lambda, root) <= 1e-8, "omega^2 = " << root << " is not a mode of the coach");
  }
  // The hop is close to sqrt((k_H + k1) / m_w), the wheelset between a held bogie and the rail:
  // the bogie moves by ~k1 / (k_H + k1) of the wheelset, so the difference is O(k1 / k_H) ~ 1e-3.
  const double hop = std::sqrt((kh + k1) / c.wheelset_mass);
  BOOST_TEST(std::abs(std::sqrt(lambda.maxCoeff()) - hop) <= 2 * k1 / kh * hop);
}
