#pragma once
/// @file
/// Private header: the zero-energy (mechanism) test of the structure's modes beyond the rigid
/// ones (modal.cpp, lowestModes; docs/theory.md, "Mechanisms and round-off").

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "flextrack/fe/fe_model.hpp"

namespace flextrack::detail {

/// Which of the modes phi.col(j), j >= first, are zero-energy modes (a mechanism): returns
/// their count and sets their lambda to 0. floor(j) is set to the double-precision round-off
/// floor of mode j's Rayleigh quotient (Modes::lambda_roundoff; 0 for j < first). solve_floor
/// is the eigen-solve's own absolute accuracy on lambda (1e-12 delta after a shifted solve, 0
/// otherwise). With `geometry` (a model whose K holds its elements' stiffness,
/// FeModel::element_stiffness), modes that K's entries cannot tell from zero energy are told
/// apart by their element deformation: the columns of such modes may be rotated among
/// themselves (M-orthonormality kept) so that the mechanisms among them come apart, and their
/// lambda becomes their exact Rayleigh quotient. Without it, a mode whose exact energy is
/// within the round-off of K's entries is a mechanism.
/// @throws std::invalid_argument if K is not positive semidefinite beyond round-off, or (with
///   geometry) a mode deforms the elements but has no positive energy in K (a mesh finer than
///   K in double precision resolves).
int classifyZeroEnergy(const Eigen::SparseMatrix<double>& K, const FeModel* geometry, Eigen::MatrixXd& phi, int first,
                       Eigen::VectorXd& lambda, Eigen::VectorXd& floor, double solve_floor);

}  // namespace flextrack::detail
