// The frame vehicle's payload inertia tensor and arm joint (frame_payload.hpp).

#include "scene/frame_payload.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace flextrack::detail {

namespace {

void requireDofs(const FeModel& model, int node, const char* what) {
  if (node < 0 || node >= model.numNodes())
    throw std::invalid_argument(std::string(what) + ": node " + std::to_string(node) + " out of range");
}

// M(i, j) += v and K likewise, on both triangles (the matrices stay symmetric).
void addPair(Eigen::SparseMatrix<double>& A, int i, int j, double v) {
  A.coeffRef(i, j) += v;
  if (i != j) A.coeffRef(j, i) += v;
}

}  // namespace

void checkInertiaTensor(const Eigen::Matrix3d& J) {
  std::ostringstream values;
  values << "[[" << J(0, 0) << ", " << J(0, 1) << ", " << J(0, 2) << "], [" << J(1, 0) << ", " << J(1, 1) << ", "
         << J(1, 2) << "], [" << J(2, 0) << ", " << J(2, 1) << ", " << J(2, 2) << "]]";
  if (!J.allFinite()) throw std::invalid_argument("payload inertia " + values.str() + " is not finite");
  const double scale = J.cwiseAbs().maxCoeff();
  // Round-off of a tensor typed or rotated in double precision: a few ulps of its largest entry.
  const double tol = 1e-12 * scale;
  if ((J - J.transpose()).cwiseAbs().maxCoeff() > tol)
    throw std::invalid_argument("payload inertia " + values.str() + " is not symmetric");
  const Eigen::Vector3d I = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(J, Eigen::EigenvaluesOnly).eigenvalues();
  std::ostringstream principal;
  principal << I(0) << ", " << I(1) << ", " << I(2);
  if (I(0) < -tol)
    throw std::invalid_argument("payload inertia " + values.str() + " has a negative principal value (" +
                                principal.str() + ")");
  // A rigid body's principal inertias: I3 = int (x^2 + y^2) dm <= I1 + I2 = int (x^2 + y^2 + 2 z^2) dm.
  if (I(2) > I(0) + I(1) + tol)
    throw std::invalid_argument("payload inertia " + values.str() + ": its principal values (" + principal.str() +
                                ") break I_max <= I_mid + I_min, which every rigid body obeys");
}

void addRotaryInertia(FeModel& model, int node, const Eigen::Matrix3d& J) {
  requireDofs(model, node, "addRotaryInertia");
  for (int r = 0; r < 3; ++r)
    for (int c = r; c < 3; ++c) {
      const int i = model.dof(node, 3 + r), j = model.dof(node, 3 + c);
      if (i >= 0 && j >= 0 && J(r, c) != 0) addPair(model.M, i, j, J(r, c));
    }
  model.M.makeCompressed();
}

void addJointSprings(FeModel& model, int a, int b, const FrameJoint& joint) {
  requireDofs(model, a, "addJointSprings");
  requireDofs(model, b, "addJointSprings");
  for (int c = 0; c < 6; ++c) {
    const double k = c < 3 ? joint.translational : joint.rotational(c - 3);
    const int i = model.dof(a, c), j = model.dof(b, c);
    if (i < 0 || j < 0 || k == 0) continue;
    addPair(model.K, i, i, k);
    addPair(model.K, j, j, k);
    addPair(model.K, i, j, -k);
  }
  model.K.makeCompressed();
}

}  // namespace flextrack::detail
