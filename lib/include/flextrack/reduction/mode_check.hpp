#pragma once
/// @file
/// The check of structure modes given instead of solved for (a model read back from its
/// serialised form): checkModes. modal.hpp includes this header.

#include <Eigen/SparseCore>
#include <string>

namespace flextrack {

struct Modes;

/// Check that `modes` are M-orthonormal eigenpairs of K x = lambda M x, e.g. modes read back
/// from a serialised model (lowestModes' results pass by orders of magnitude):
///  - sizes: phi is n x m with n = K.rows() = M.rows(), m = lambda.size() >= 1; 0 <= rigid,
///    rigid + zero_energy <= m; lambda finite, ascending, >= 0, the first rigid + zero_energy 0;
///  - max |phi^T M phi - I| <= 1e-8 (lowestModes normalises to round-off, ~1e-14);
///  - phi^T K phi = diag(lambda), entry (i, j) to 1e-8 sqrt(lambda_i lambda_j) plus 10 times
///    the round-off bound of the quadratic form, w eps |phi_i|^T |K| |phi_j| (w: most entries
///    of a column of K). On a coarse mesh a stiffness changed by 1e-4 shows; on a fine one the
///    lowest modes are checked only to that round-off (K phi cancels: no check from K can do
///    better). The 2-norm residual |K phi - lambda M phi| is no test: its round-off
///    eps |K| |phi| exceeds |K phi| on fine meshes.
/// Whether they are the LOWEST eigenpairs is not checked (that needs the eigen-solve).
/// @throws std::invalid_argument naming `what`, the entry and the value on the first failure.
void checkModes(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M, const Modes& modes,
                const std::string& what);

}  // namespace flextrack
