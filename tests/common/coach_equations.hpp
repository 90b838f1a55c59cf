#pragma once
/// @file
/// The planar 10-DOF coach written out by hand, independently of the library's assembly
/// (flextrack/railway/suspension.hpp): q = [y_c, theta_c, y_b1, theta_b1, y_b2, theta_b2,
/// w_1, w_2, w_3, w_4] (car-body bounce and pitch, front and rear bogie bounce and pitch, the
/// wheelsets front to rear; pitch positive nose up, so a point x ahead of a centre moves by
/// y + x theta). Spring extensions: secondary y_c +- a theta_c - y_b(1,2), primary
/// y_b + b theta_b - w (front axle) and y_b - b theta_b - w (rear axle). The equations of motion
/// are M q'' + C q' + K q = f with M = diag(m_c, J_c, m_b, J_b, m_b, J_b, m_w, m_w, m_w, m_w) and
/// K, C written entry by entry from the spring energies below.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include "flextrack/railway/coach.hpp"

namespace flextrack::testing {

/// A coach of moderate parameters (a passenger coach of the size the literature uses).
inline CoachSpec exampleCoach() {
  CoachSpec c;
  c.car_body_mass = 41750;
  c.car_body_pitch_inertia = 2.08e6;
  c.bogie_mass = 3040;
  c.bogie_pitch_inertia = 3930;
  c.wheelset_mass = 1780;
  c.primary_stiffness = 1.18e6;
  c.primary_damping = 3.92e4;
  c.secondary_stiffness = 5.3e5;
  c.secondary_damping = 9.0e4;
  c.bogie_distance = 17.5;
  c.axle_distance = 2.5;
  return c;
}

/// The stiffness (k1, k2 = primary, secondary stiffness) or damping (the dampings) pattern of
/// the coach, entry by entry.
inline Eigen::MatrixXd coachSpringMatrix(double k1, double k2, double a, double b) {
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(10, 10);
  // car body: two secondary springs at +-a
  K(0, 0) = 2 * k2;
  K(1, 1) = 2 * k2 * a * a;
  K(0, 2) = K(2, 0) = -k2;
  K(0, 4) = K(4, 0) = -k2;
  K(1, 2) = K(2, 1) = -k2 * a;
  K(1, 4) = K(4, 1) = k2 * a;
  // bogies: the secondary spring above, two primary springs at +-b below
  for (int j = 0; j < 2; ++j) {
    const int y = 2 + 2 * j, t = 3 + 2 * j, wf = 6 + 2 * j, wr = 7 + 2 * j;
    K(y, y) = k2 + 2 * k1;
    K(t, t) = 2 * k1 * b * b;
    K(y, wf) = K(wf, y) = -k1;
    K(y, wr) = K(wr, y) = -k1;
    K(t, wf) = K(wf, t) = -k1 * b;
    K(t, wr) = K(wr, t) = k1 * b;
    K(wf, wf) = K(wr, wr) = k1;
  }
  return K;
}

/// M, C, K of a coach in the order above.
struct CoachMatrices {
  Eigen::MatrixXd M, C, K;
};

inline CoachMatrices coachMatrices(const CoachSpec& c) {
  const double a = c.bogie_distance / 2, b = c.axle_distance / 2;
  CoachMatrices m;
  m.M = Eigen::VectorXd((Eigen::VectorXd(10) << c.car_body_mass, c.car_body_pitch_inertia, c.bogie_mass,
                         c.bogie_pitch_inertia, c.bogie_mass, c.bogie_pitch_inertia, c.wheelset_mass,
                         c.wheelset_mass, c.wheelset_mass, c.wheelset_mass)
                            .finished())
            .asDiagonal();
  m.K = coachSpringMatrix(c.primary_stiffness, c.secondary_stiffness, a, b);
  m.C = coachSpringMatrix(c.primary_damping, c.secondary_damping, a, b);
  return m;
}

/// Steady-state complex amplitudes of the six body DOFs (y_c, theta_c, y_b1, theta_b1, y_b2,
/// theta_b2) when the wheelsets follow w_k(t) = Re(W_k e^{i omega t}) exactly:
/// (K_nn + i omega C_nn - omega^2 M_nn) X = -(K_nw + i omega C_nw) W.
inline Eigen::VectorXcd coachResponse(const CoachMatrices& m, double omega, const Eigen::VectorXcd& W) {
  using cd = std::complex<double>;
  const cd iw(0, omega);
  const Eigen::MatrixXcd A = m.K.topLeftCorner(6, 6).cast<cd>() + iw * m.C.topLeftCorner(6, 6).cast<cd>() -
                             omega * omega * m.M.topLeftCorner(6, 6).cast<cd>();
  const Eigen::VectorXcd f =
      -(m.K.topRightCorner(6, 4).cast<cd>() + iw * m.C.topRightCorner(6, 4).cast<cd>()) * W;
  return A.partialPivLu().solve(f);
}

/// The node of the vehicle's part `name` ("car_body", "bogie_1", "wheelset_2", ...).
/// @throws std::out_of_range when it has none (a failed check in a Boost test).
inline int part(const RailVehicle& v, const std::string& name) {
  for (const auto& [n, node] : v.parts)
    if (n == name) return node;
  throw std::out_of_range("the rail vehicle has no part " + name);
}

/// The eigenvalues omega^2 of (K_nn, M_nn), the vehicle with its contact points held (the
/// fixed-interface problem of the vehicle's reduction, solved densely).
inline Eigen::VectorXd fixedInterfaceEigenvalues(const RailVehicle& v) {
  const FeModel& m = v.model;
  std::vector<bool> held(m.numDofs(), false);
  for (int w : v.contact_nodes)
    for (int c = 0; c < 3; ++c)
      if (m.dof(w, c) >= 0) held[m.dof(w, c)] = true;
  std::vector<int> in;
  for (int i = 0; i < m.numDofs(); ++i)
    if (!held[i]) in.push_back(i);
  const Eigen::MatrixXd K(m.K), M(m.M);
  Eigen::MatrixXd Kn(in.size(), in.size()), Mn(in.size(), in.size());
  for (std::size_t p = 0; p < in.size(); ++p)
    for (std::size_t q = 0; q < in.size(); ++q) Kn(p, q) = K(in[p], in[q]), Mn(p, q) = M(in[p], in[q]);
  return Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>(Kn, Mn, Eigen::EigenvaluesOnly).eigenvalues();
}

/// The distance from lambda to the nearest of `values`, relative to lambda.
inline double nearest(const Eigen::VectorXd& values, double lambda) {
  return (values.array() - lambda).abs().minCoeff() / lambda;
}

}  // namespace flextrack::testing
