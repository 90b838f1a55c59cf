#pragma once
// The largest magnitude of a matrix's entries.
#include <Eigen/Core>

namespace flextrack::detail {

/// max_ij |A_ij|, 0 for an empty matrix.
inline double maxAbs(const Eigen::MatrixXd& A) { return A.size() ? A.cwiseAbs().maxCoeff() : 0.0; }

}  // namespace flextrack::detail
