// Tests of the rail-vehicle builder (flextrack/railway/coach.hpp): the coach's M, K, D against
// the equations of motion written by hand (tests/common/coach_equations.hpp), the static wheel
// loads against statics, trains (articulated and coupled) and the contact spring.
#include <boost/test/unit_test.hpp>

#include <Eigen/Dense>
#include <map>
#include <stdexcept>

#include "common/coach_equations.hpp"
#include "flextrack/railway/coach.hpp"

using namespace flextrack;

namespace {

constexpr double kG = 9.81;
const Eigen::Vector3d kOrigin(0, 0, 0), kE = Eigen::Vector3d::UnitX(), kUp = Eigen::Vector3d::UnitY();

using testing::part;

/// The library's DOF of each hand-written coordinate (y_c, theta_c, y_b1, ..., w_4).
std::vector<int> handOrder(const RailVehicle& v) {
  const FeModel& m = v.model;
  std::vector<int> d;
  for (const char* p : {"car_body", "bogie_1", "bogie_2"}) {
    d.push_back(m.dof(part(v, p), Uy));
    d.push_back(m.dof(part(v, p), Rz));
  }
  for (int k = 1; k <= 4; ++k) d.push_back(m.dof(part(v, "wheelset_" + std::to_string(k)), Uy));
  return d;
}

double staticLoad(const CoachSpec& c) { return kG * (c.car_body_mass / 4 + c.bogie_mass / 2 + c.wheelset_mass); }

TrainSpec oneCoach() {
  TrainSpec t;
  t.coaches = {testing::exampleCoach()};
  t.offset = 3.0;
  return t;
}

}  // namespace

BOOST_AUTO_TEST_CASE(coach_matrices_match_the_hand_written_equations) {
  const CoachSpec c = testing::exampleCoach();
  const RailVehicle v = makeRailVehicle(oneCoach(), 2, kOrigin, kE, kUp);
  const testing::CoachMatrices hand = testing::coachMatrices(c);
  const std::vector<int> d = handOrder(v);
  const Eigen::MatrixXd M(v.model.M), K(v.model.K), D(*v.model.D);
  // 10 body and wheelset DOFs plus the wheelsets' Ux (the contact coordinates along the rail).
  BOOST_TEST(v.model.numDofs() == 14);
  // The entries are sums of at most three products of the inputs: equal to a few ulps of the
  // largest entry of the matrix (2 k2 a^2 for K).
  for (int p = 0; p < 10; ++p)
    for (int q = 0; q < 10; ++q) {
      BOOST_TEST(std::abs(M(d[p], d[q]) - hand.M(p, q)) <= 1e-14 * hand.M.maxCoeff());
      BOOST_TEST(std::abs(K(d[p], d[q]) - hand.K(p, q)) <= 1e-14 * hand.K.cwiseAbs().maxCoeff(),
                 "K(" << p << "," << q << ") = " << K(d[p], d[q]) << ", by hand " << hand.K(p, q));
      BOOST_TEST(std::abs(D(d[p], d[q]) - hand.C(p, q)) <= 1e-14 * hand.C.cwiseAbs().maxCoeff());
    }
  // The wheelsets' Ux: their mass, no spring.
  for (int k = 1; k <= 4; ++k) {
    const int x = v.model.dof(part(v, "wheelset_" + std::to_string(k)), Ux);
    BOOST_TEST(M(x, x) == c.wheelset_mass);
    BOOST_TEST(K.row(x).norm() == 0.0);
    BOOST_TEST(D.row(x).norm() == 0.0);
  }
  // Geometry: wheels at offset +-a +-b, front to rear, on the running line.
  const double a = c.bogie_distance / 2, b = c.axle_distance / 2;
  const std::vector<double> expect = {3 + a + b, 3 + a - b, 3 - a + b, 3 - a - b};
  for (int k = 0; k < 4; ++k) {
    BOOST_TEST(v.contact_offsets[k] == expect[k]);
    BOOST_TEST(v.model.nodes(v.contact_nodes[k], 0) == expect[k]);
    BOOST_TEST(v.model.nodes(v.contact_nodes[k], 1) == 0.0);
  }
}

BOOST_AUTO_TEST_CASE(static_wheel_loads_share_the_weight) {
  const CoachSpec c = testing::exampleCoach();
  const RailVehicle v = makeRailVehicle(oneCoach(), 2, kOrigin, kE, kUp);
  const std::vector<double> Q = staticWheelLoads(v, Eigen::Vector3d(0, -kG, 0));
  BOOST_TEST_REQUIRE(Q.size() == 4u);
  // A symmetric coach is statically determinate: each wheel carries m_c/4 + m_b/2 + m_w. The
  // solve of K_nn (condition number ~ 2 k2 a^2 / (k2) ~ 1e2 relative scale) loses a few digits.
  for (double q : Q) BOOST_TEST(std::abs(q - staticLoad(c)) <= 1e-10 * staticLoad(c));
}

BOOST_AUTO_TEST_CASE(articulated_train_shares_bogies) {
  TrainSpec t = oneCoach();
  t.coaches.assign(3, testing::exampleCoach());
  t.articulated = true;
  const RailVehicle v = makeRailVehicle(t, 2, kOrigin, kE, kUp);
  const CoachSpec& c = t.coaches[0];
  const double a = c.bogie_distance / 2;
  // Three car bodies on four bogies: 3 x 2 + 4 x 2 body DOFs, 8 wheelsets x 2.
  BOOST_TEST(v.car_bodies.size() == 3u);
  BOOST_TEST(v.contact_nodes.size() == 8u);
  BOOST_TEST(v.model.numDofs() == 6 + 8 + 16);
  for (int k = 0; k < 3; ++k) BOOST_TEST(v.model.nodes(v.car_bodies[k].node, 0) == 3.0 - 2 * a * k);
  // Statics: an end bogie carries half a car body, a shared one two halves.
  const std::vector<double> Q = staticWheelLoads(v, Eigen::Vector3d(0, -kG, 0));
  const double end = kG * (c.car_body_mass / 4 + c.bogie_mass / 2 + c.wheelset_mass);
  const double mid = kG * (c.car_body_mass / 2 + c.bogie_mass / 2 + c.wheelset_mass);
  const std::vector<double> expect = {end, end, mid, mid, mid, mid, end, end};
  for (int k = 0; k < 8; ++k) BOOST_TEST(std::abs(Q[k] - expect[k]) <= 1e-10 * mid);
}

BOOST_AUTO_TEST_CASE(coupled_identical_coaches_carry_nothing_through_the_coupling) {
  TrainSpec t = oneCoach();
  CoachSpec c = testing::exampleCoach();
  c.length = 25.0;
  t.coaches.assign(2, c);
  t.coupling_stiffness = 1e7;
  const RailVehicle v = makeRailVehicle(t, 2, kOrigin, kE, kUp);
  BOOST_TEST(v.model.nodes(v.car_bodies[1].node, 0) == 3.0 - 25.0);
  // Identical coaches sag alike: the coupling between their ends is not stretched, every wheel
  // carries one coach's share. The stiff coupling (1e7 against k2 = 5.3e5) raises the
  // condition number of K_nn by ~20: 1e-9.
  const std::vector<double> Q = staticWheelLoads(v, Eigen::Vector3d(0, -kG, 0));
  for (double q : Q) BOOST_TEST(std::abs(q - staticLoad(c)) <= 1e-9 * staticLoad(c));
  // The coupling spring joins the rear end of coach 1 (x = -12.5) and the front of coach 2.
  const Eigen::MatrixXd K(v.model.K);
  const int t1 = v.model.dof(v.car_bodies[0].node, Rz), y2 = v.model.dof(v.car_bodies[1].node, Uy);
  BOOST_TEST(std::abs(K(t1, y2) - (-1e7 * -12.5)) <= 1e-12 * 1e7 * 12.5);
}

BOOST_AUTO_TEST_CASE(contact_spring_puts_the_wheelset_above_its_contact_point) {
  TrainSpec t = oneCoach();
  t.contact_stiffness = 1.5e9;
  const RailVehicle v = makeRailVehicle(t, 2, kOrigin, kE, kUp);
  const CoachSpec& c = t.coaches[0];
  BOOST_TEST(v.model.numDofs() == 6 + 4 + 8);  // + a wheelset bounce, 2 contact translations each
  const Eigen::MatrixXd K(v.model.K), M(v.model.M);
  for (int k = 1; k <= 4; ++k) {
    const int w = v.model.dof(part(v, "wheelset_" + std::to_string(k)), Uy);
    const int cy = v.model.dof(v.contact_nodes[k - 1], Uy);
    BOOST_TEST(K(w, w) == c.primary_stiffness + 1.5e9);
    BOOST_TEST(K(w, cy) == -1.5e9);
    BOOST_TEST(K(cy, cy) == 1.5e9);
    BOOST_TEST(M(cy, cy) == 0.0);  // the contact point is massless
    BOOST_TEST(M(w, w) == c.wheelset_mass);
  }
  const std::vector<double> Q = staticWheelLoads(v, Eigen::Vector3d(0, -kG, 0));
  for (double q : Q) BOOST_TEST(std::abs(q - staticLoad(c)) <= 1e-10 * staticLoad(c));
}

BOOST_AUTO_TEST_CASE(bad_coaches_are_refused) {
  TrainSpec t = oneCoach();
  t.coaches[0].axle_distance = 20;
  BOOST_CHECK_THROW(makeRailVehicle(t, 2, kOrigin, kE, kUp), std::invalid_argument);
  t = oneCoach();
  t.coaches[0].car_body_mass = 0;
  BOOST_CHECK_THROW(makeRailVehicle(t, 2, kOrigin, kE, kUp), std::invalid_argument);
  t = oneCoach();
  t.coaches[0].primary_damping = -1;
  BOOST_CHECK_THROW(makeRailVehicle(t, 2, kOrigin, kE, kUp), std::invalid_argument);
  t = oneCoach();
  BOOST_CHECK_THROW(makeRailVehicle(t, 3, kOrigin, kE, Eigen::Vector3d::UnitZ()), std::invalid_argument);
  BOOST_CHECK_THROW(makeRailVehicle(t, 2, kOrigin, kE, Eigen::Vector3d(0.6, 0.8, 0)), std::invalid_argument);
  t.coaches.assign(2, testing::exampleCoach());  // a coupling needs the coach lengths
  t.coupling_stiffness = 1e6;
  BOOST_CHECK_THROW(makeRailVehicle(t, 2, kOrigin, kE, kUp), std::invalid_argument);
}
