#pragma once
/// @file
/// Private header: how far displacement fields are from moving every element of a model
/// rigidly, measured from the geometry alone (node coordinates and element kinds), not from
/// K. The mechanism test of the structure's modes (reduction/mechanism_check.cpp) uses it on
/// models whose K holds every element's own stiffness (FeModel::element_stiffness;
/// docs/theory.md, "Mechanisms and round-off").

#include <Eigen/Core>

#include "flextrack/fe/fe_model.hpp"

namespace flextrack::detail {

/// Element deformations of the columns u_i of U (one row per DOF of `model`). With an
/// element's nodal displacements in one unit (rotations times the element's length h), its
/// deformation d_e(u) is their part orthogonal to the element's rigid-body motions: a Beam's
/// translations and small rotations (12 x 6 in 3D, 6 x 3 in 2D), a Bar's everything but its
/// elongation (|d_e| = |e . (u_b - u_a)| / sqrt 2, e its unit axis). A fixed or absent DOF
/// counts as 0.
struct DeformationGram {
  /// c x c: sum over the elements of d_e(u_i) . d_e(u_j) [m^2].
  Eigen::MatrixXd deformation;
  /// c x c: <u_i, u_j>_s [m^2], the DOFs' product with each node's rotations times the longest
  /// element at that node (the model's longest element at a node no element reaches; 1 m
  /// without elements).
  Eigen::MatrixXd norm;
};

/// The Gram matrices of the element deformations and of the scaled norm of U's columns.
/// @throws std::invalid_argument if U.rows() != model.numDofs().
DeformationGram elementDeformationGram(const FeModel& model, const Eigen::Ref<const Eigen::MatrixXd>& U);

/// sqrt(sum_e |d_e(u)|^2) / |u|_s (0 for u = 0): a few eps when every element moves rigidly
/// (the round-off of the projections); about 0.7 (pi h / L)^2 for the lowest bending mode of a
/// span L in elements of length h (its curvature times h^2: docs/theory.md).
double elementDeformationRatio(const FeModel& model, const Eigen::Ref<const Eigen::VectorXd>& u);

}  // namespace flextrack::detail
