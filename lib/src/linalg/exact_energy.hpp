#pragma once
/// @file
/// Private header: the strain energy phi^T K phi of a sparse symmetric K, evaluated in
/// double-double arithmetic (error-free products and sums), so that it carries the round-off
/// of K's entries only, not the cancellation of the product K phi in double precision. The
/// mechanism test of the structure's modes (reduction/mechanism_check.cpp) uses it.

#include <Eigen/SparseCore>

namespace flextrack::detail {

/// phi^T K phi with every term K_ij phi_j phi_i formed and summed exactly to within u^2 of the
/// sum of the terms' magnitudes (u = eps / 2): TwoProduct by a fused multiply-add and
/// Knuth's TwoSum. One pass over the nonzeros of K, no allocation.
double exactEnergy(const Eigen::SparseMatrix<double>& K, const Eigen::Ref<const Eigen::VectorXd>& phi);

}  // namespace flextrack::detail
