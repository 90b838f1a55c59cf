#pragma once
// FE models shared by the harness tests of wheels (rolling_simbody_test, offset_simbody_test):
// a small flexible vehicle and a short beam, assembled from flextrack's FE input types only.

#include <Eigen/Core>

#include "flextrack/fe_model.hpp"

namespace flextrack_validation::scenes {

/// Two wheels at x = 1.3 and 2.9 m and a 300 kg body at (2.0, 0.8) m joined by three bars (the
/// wheels to the body, 4e5 N/m, and to each other, 6e5 N/m); 20 kg at each wheel; lumped;
/// everything raised by `lift` (a wheel on a running line above the beam axis).
inline flextrack::FeModel triangleVehicle(double lift = 0) {
  using flextrack::FeModel;
  FeModel v;
  v.dim = 2;
  v.name = "triangle vehicle";
  v.nodes.resize(3, 3);
  v.nodes << 1.3, lift, 0, 2.9, lift, 0, 2.0, 0.8 + lift, 0;
  v.dof = Eigen::Matrix<int, Eigen::Dynamic, 6>::Constant(3, 6, -1);
  for (int n = 0; n < 3; ++n)
    for (int c = 0; c < 2; ++c) v.dof(n, c) = 2 * n + c;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(6, 6), M = Eigen::MatrixXd::Zero(6, 6);
  auto bar = [&](int a, int b, double k) {
    const Eigen::Vector2d d = (v.nodes.row(b) - v.nodes.row(a)).head<2>().transpose().normalized();
    const Eigen::Matrix2d ke = k * d * d.transpose();
    K.block<2, 2>(2 * a, 2 * a) += ke;
    K.block<2, 2>(2 * b, 2 * b) += ke;
    K.block<2, 2>(2 * a, 2 * b) -= ke;
    K.block<2, 2>(2 * b, 2 * a) -= ke;
  };
  bar(0, 2, 4e5);
  bar(1, 2, 4e5);
  bar(0, 1, 6e5);
  M.diagonal() << 20, 20, 20, 20, 300, 300;
  v.K = K.sparseView();
  v.M = M.sparseView();
  return v;
}

/// A pinned 6 m aluminium beam, 6 consistent-mass elements, planar or 3D (makeBeam's supports).
inline flextrack::FeModel beam(int dim = 2) {
  using namespace flextrack;
  BeamSection sec;
  sec.E = 70e9;
  sec.A = 0.01;
  sec.Iz = sec.Iy = 8.33e-6;
  sec.J = 2 * 8.33e-6;
  sec.G = 26e9;
  sec.rho = 2700;
  return makeBeam(dim, 6.0, 6, sec, MassKind::Consistent, BeamEnds::PinnedPinned);
}

}  // namespace flextrack_validation::scenes
