// The frame vehicle's payload (docs/scene-format.md, type "frame"): an arm along any vector, an
// anisotropic payload inertia tensor and an elastic joint at the arm's root, each against an
// independent computation: the rigid-body mass and inertia of the FE mass matrix against a hand
// sum over the members, and the joint's natural frequencies against a rigid body on springs
// (and the closed form sqrt(k / J) of a mass on a torsion spring).
#include <boost/test/unit_test.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <vector>

#include "flextrack/fe/rigid_body.hpp"
#include "flextrack/scene/frame_vehicle.hpp"
#include "flextrack/scene/scene.hpp"

using namespace flextrack;

namespace {

BeamSection section(double E, double A, double Iy, double Iz, double rho) {
  BeamSection s;
  s.E = E;
  s.A = A;
  s.Iy = Iy;
  s.Iz = Iz;
  s.J = Iy + Iz;
  s.G = E / 2.6;
  s.rho = rho;
  return s;
}

// The payload's tensor: principal values (30, 50, 70) about axes turned 0.4 rad about (1, 2, 3).
Eigen::Matrix3d payloadTensor(Eigen::Matrix3d* axes = nullptr) {
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  if (axes) *axes = Q;
  return Q * Eigen::Vector3d(30, 50, 70).asDiagonal() * Q.transpose();
}

FrameVehicleSpec spec() {
  FrameVehicleSpec f;
  f.left_front = Eigen::Vector3d(1, 0, 2);
  f.right_front = Eigen::Vector3d(1, 2.4, 2);
  f.direction = Eigen::Vector3d::UnitX();
  f.up = Eigen::Vector3d::UnitZ();
  f.wheelbase = 3;
  f.elements_per_member = 4;
  f.chassis = section(2.1e11, 3e-3, 4e-6, 7e-6, 7850);  // Iy != Iz: the polar term counts both
  f.mast = section(2.1e11, 2e-3, 2e-6, 3e-6, 7850);
  f.mast_height = 2;
  f.arm = Eigen::Vector3d(0.8, 0.6, 0.5);  // forward, sideways and up
  f.payload_mass = 500;
  f.payload_inertia = 5;
  f.payload_inertia_tensor = payloadTensor();
  f.wheel_mass = 10;
  return f;
}

// A straight member of mass m from a to b: its inertia tensor about its centre is that of a
// slender rod (m l^2 / 12 across its axis) plus its sections' polar inertia m (Iy + Iz) / A
// about the axis, the two the consistent Euler-Bernoulli mass matrix holds for a rigid rotation
// (the Hermite cubics contain the linear field; the beam has no rotary inertia of bending).
struct Body {
  double m = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();  // sum m x
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // inertia about the origin
  void point(double mass, const Eigen::Vector3d& x, const Eigen::Matrix3d& J_centre) {
    m += mass;
    first += mass * x;
    second += J_centre + mass * (x.squaredNorm() * Eigen::Matrix3d::Identity() - x * x.transpose());
  }
  void member(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const BeamSection& s) {
    const double l = (b - a).norm(), mass = s.massPerLength() * l;
    const Eigen::Vector3d e = (b - a) / l;
    const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - e * e.transpose();
    point(mass, 0.5 * (a + b), mass * l * l / 12 * across + mass * (s.Iy + s.Iz) / s.A * e * e.transpose());
  }
};

}  // namespace

BOOST_AUTO_TEST_CASE(rigid_body_mass_and_inertia_equal_the_hand_sum) {
  const FrameVehicleSpec f = spec();
  const FrameVehicle fv = makeFrameVehicle(f);
  const Eigen::Vector3d lf = f.left_front, rf = f.right_front, back(-3, 0, 0);
  const Eigen::Vector3d base = 0.5 * (lf + rf) + 0.5 * back, top = base + Eigen::Vector3d(0, 0, 2);
  Body b;
  b.member(lf + back, lf, f.chassis);
  b.member(rf + back, rf, f.chassis);
  b.member(lf, rf, f.chassis);
  b.member(lf + back, rf + back, f.chassis);
  b.member(lf + 0.5 * back, rf + 0.5 * back, f.chassis);
  b.member(base, top, f.mast);
  b.member(top, top + f.arm, f.mast);
  b.point(f.payload_mass, top + f.arm, f.payload_inertia * Eigen::Matrix3d::Identity() + payloadTensor());
  for (const Eigen::Vector3d& w : {lf, rf, Eigen::Vector3d(lf + back), Eigen::Vector3d(rf + back)})
    b.point(f.wheel_mass, w, Eigen::Matrix3d::Zero());
  const Eigen::Vector3d c = b.first / b.m;
  const Eigen::Matrix3d I_c = b.second - b.m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  BOOST_TEST((fv.model.nodes.row(fv.payload_node).transpose() - (top + f.arm)).norm() < 1e-14);

  // The FE mass matrix on the rigid fields about the hand sum's centre of mass: m 1 for the
  // translations, I_c for the rotations, and no coupling (the centre is the FE's too).
  Eigen::MatrixXd R(fv.model.numDofs(), 6);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  for (int d = 0; d < 3; ++d) {
    R.col(d) = rigidBodyField(fv.model, Eigen::Vector3d::Unit(d), zero, c);
    R.col(3 + d) = rigidBodyField(fv.model, zero, Eigen::Vector3d::Unit(d), c);
  }
  const Eigen::MatrixXd M6 = R.transpose() * (fv.model.M * R);
  BOOST_TEST_MESSAGE("mass " << M6(0, 0) << " kg (hand " << b.m << "), centre " << c.transpose() << ", I_c\n"
                             << M6.bottomRightCorner(3, 3) << "\nhand\n" << I_c);
  // Round-off of sums of ~100 products of entries up to ~1e3 kg (m^2): 1e-12 relative.
  BOOST_TEST((M6.topLeftCorner(3, 3) - b.m * Eigen::Matrix3d::Identity()).norm() < 1e-12 * b.m);
  BOOST_TEST(M6.topRightCorner(3, 3).norm() < 1e-12 * b.m * c.norm());
  BOOST_TEST((M6.bottomRightCorner(3, 3) - I_c).norm() < 1e-12 * I_c.norm());
  // The tensor is anisotropic and off the axes (the test would pass a scalar inertia otherwise).
  BOOST_TEST(std::abs(payloadTensor()(0, 1)) > 1.0);
}

BOOST_AUTO_TEST_CASE(joint_frequencies_are_those_of_the_payload_on_its_springs) {
  // A nearly rigid, nearly massless arm (EI = 2.1e7 N m^2, 1.2e-5 kg) on a joint of k_t =
  // 1e3 N/m and k_r = 1e2 N m/rad, the rest of the vehicle held: the payload is a rigid body on
  // springs at the joint. Its 6 x 6 problem: the tip moves u - [a]x theta for joint translation
  // u and rotation theta, so M6 = m G^T G + diag(0, J) with G = [1, -[a]x], K6 = diag(k_t 1, k_r 1).
  FrameVehicleSpec f = spec();
  Eigen::Matrix3d axes;
  const Eigen::Matrix3d J = payloadTensor(&axes);
  const double m = 100, kt = 1e3, kr = 1e2, L = 1.2;
  f.arm = L * axes.col(0);  // along the principal axis of 30 kg m^2: any direction
  f.payload_mass = m;
  f.payload_inertia = 0;
  f.payload_inertia_tensor = J;
  f.mast = section(2.1e11, 1e-2, 1e-4, 1e-4, 1e-3);
  f.arm_joint.present = true;
  f.arm_joint.translational = kt;
  f.arm_joint.rotational = Eigen::Vector3d::Constant(kr);
  FrameVehicle fv = makeFrameVehicle(f);
  BOOST_REQUIRE(fv.arm_root_node != fv.mast_top_node);
  BOOST_TEST((fv.model.nodes.row(fv.arm_root_node) - fv.model.nodes.row(fv.mast_top_node)).norm() == 0.0);
  // The arm's nodes are the last ones made (its root, its tip, then its interior): hold the rest.
  std::vector<Support> held;
  for (int n = 0; n < fv.arm_root_node; ++n) held.push_back({n, {true, true, true, true, true, true}});
  applySupports(fv.model, held);
  BOOST_REQUIRE(fv.model.numDofs() == 6 * (1 + f.elements_per_member));
  const Eigen::MatrixXd K = Eigen::MatrixXd(fv.model.K), M = Eigen::MatrixXd(fv.model.M);
  // M mu = K x (mu = 1 / omega^2) with K factorised: the light arm's nearly singular M would
  // cost (K, M) its low eigenvalues (error eps |K| |M^-1|, about 10 here), while the round-off
  // of the largest mu is eps |M| |K^-1|, 1e-13 of them.
  const Eigen::VectorXd mu = Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>(M, K).eigenvalues();
  const Eigen::VectorXd fe = mu.reverse().cwiseInverse();

  Eigen::Matrix3d ax;
  const Eigen::Vector3d a = f.arm;
  ax << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  Eigen::Matrix<double, 3, 6> G;
  G << Eigen::Matrix3d::Identity(), -ax;
  Eigen::Matrix<double, 6, 6> M6 = m * G.transpose() * G, K6 = Eigen::Matrix<double, 6, 6>::Zero();
  M6.bottomRightCorner(3, 3) += J;
  K6.diagonal() << kt, kt, kt, kr, kr, kr;
  const Eigen::VectorXd rigid = Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>(K6, M6).eigenvalues();
  // The turn about the arm's own axis, a principal axis of J through the joint, moves no mass
  // sideways: a mass on a torsion spring, omega^2 = k_r / J_1 exactly.
  const double torsion = kr / 30.0;
  BOOST_TEST_MESSAGE("omega^2 FE " << fe.head(6).transpose() << "\nrigid body " << rigid.transpose()
                                   << "\ntorsion k_r / J_1 " << torsion);
  // The arm's compliance is in series with the joint's: k_t / (3 EI / L^3) = 2.7e-5 and
  // k_r / (EI / L) = 5.7e-6 shift omega^2 by at most their sum relative, and its mass (1.2e-5
  // of the payload's) by less: 1e-4.
  for (int i = 0; i < 6; ++i) BOOST_TEST(std::abs(fe(i) - rigid(i)) < 1e-4 * rigid(i));
  const auto nearest = std::min_element(fe.data(), fe.data() + 6, [&](double x, double y) {
    return std::abs(x - torsion) < std::abs(y - torsion);
  });
  BOOST_TEST(std::abs(*nearest - torsion) < 1e-4 * torsion);
  // The arm's own modes are far above (the rigid-body reading needs it).
  BOOST_TEST(fe(6) > 1e3 * rigid(5));
}

BOOST_AUTO_TEST_CASE(bad_payload_inputs_are_rejected) {
  FrameVehicleSpec f = spec();
  f.payload_inertia_tensor = Eigen::Vector3d(10, 10, 30).asDiagonal();  // 30 > 10 + 10
  BOOST_CHECK_THROW(makeFrameVehicle(f), std::invalid_argument);
  f = spec();
  f.payload_inertia_tensor(0, 1) = 1;  // not symmetric
  BOOST_CHECK_THROW(makeFrameVehicle(f), std::invalid_argument);
  f = spec();
  f.arm_length = 1;  // and an arm vector
  BOOST_CHECK_THROW(makeFrameVehicle(f), std::invalid_argument);
  f = spec();
  f.arm_joint.present = true;
  f.arm_joint.translational = 1e3;  // rotational 0: a free hinge
  BOOST_CHECK_THROW(makeFrameVehicle(f), std::invalid_argument);
}
