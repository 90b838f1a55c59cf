#pragma once
/// @file
/// Rigid-body motions of a finite-element body and the number its supports leave free: the
/// null space of K over the rigid-body fields (docs/theory.md, "Rigid-body modes"). Exact and
/// mesh independent, unlike a threshold on the eigenvalues.

#include <Eigen/Core>
#include <limits>
#include <string>

#include "flextrack/fe/fe_model.hpp"

namespace flextrack {

/// Rigid-body field over the free DOFs of a body: translation t of every node plus the
/// infinitesimal rotation a about `origin` (nodal translations t + a x (X - origin), nodal
/// rotations a). DOFs a node lacks or that are fixed are skipped (a field restricted to the
/// free DOFs). Length model.numDofs().
Eigen::VectorXd rigidBodyField(const FeModel& model, const Eigen::Vector3d& t, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());

/// The rigid-body motions a body's supports leave free.
struct RigidBodyModes {
  /// n x r, orthonormal columns spanning the strain-free rigid motions (K basis = 0 to
  /// round-off); r = 0 for a supported body.
  Eigen::MatrixXd basis;
  int fields = 0;  ///< independent rigid-body fields on the free DOFs (3 in 2D, 6 in 3D, fewer if degenerate)
  /// Largest sigma(K Q) counted as rigid and smallest one not counted, both divided by the
  /// round-off bound they are tested against (rigid <= 1 < not rigid; 0 and inf when none).
  double rigid_residual = 0;
  double nearest_other = std::numeric_limits<double>::infinity();
  int count() const { return static_cast<int>(basis.cols()); }
  /// One line for reports: "3 of 3 rigid-body fields strain free (...)".
  std::string summary() const;
};

/// Rigid-body modes of `model` from its geometry: R = the rigid-body fields (dim translations,
/// rotations about the axes through the centroid of the nodes: 1 in 2D, 3 in 3D) on the free
/// DOFs, Q an orthonormal basis of their span, and the count r = dim null(K Q) from the
/// singular values of K Q, each row scaled by its round-off scale (|K| |Q| 1)_i, against the
/// round-off bound of the product (derived in the .cpp). A support makes reactions of the
/// order of that scale in the rows next to it, far above the bound. Costs one sparse product with k <= 6 columns and an SVD of an n x k matrix.
/// Assumes the DOF map names global components (translations and rotations of the nodes).
RigidBodyModes rigidBodyModes(const FeModel& model);

}  // namespace flextrack
