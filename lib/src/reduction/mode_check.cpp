// checkModes (mode_check.hpp): modes read back from a serialised model checked against the
// structure's K and M, instead of solving for them again.

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "flextrack/reduction/mode_check.hpp"

#include "flextrack/reduction/modal.hpp"
#include "common/text_detail.hpp"

namespace flextrack {

namespace {

using detail::num;

/// M-orthonormality to this (lowestModes reaches ~1e-14; a changed M shows far above it).
constexpr double kOrthonormalityTolerance = 1e-8;
/// phi^T K phi = diag(lambda) to this share of sqrt(lambda_i lambda_j): the solvers reach
/// ~1e-12 (Spectra's tolerance); a stiffness changed by 1e-4 or a wrong eigenvalue shows.
constexpr double kStiffnessTolerance = 1e-8;
/// Plus the round-off of the quadratic form itself: |fl(p_i^T K p_j) - p_i^T K p_j| <=
/// w eps |p_i|^T |K| |p_j| (w the most entries of a column of K, the length of each inner sum);
/// on a fine mesh this floor exceeds kStiffnessTolerance lambda for the lowest modes (K p
/// cancels), and nothing computed from K can check them more closely. Factor 10 over the bound.
constexpr double kRoundoffFactor = 10;

}  // namespace

void checkModes(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M, const Modes& modes,
                const std::string& what) {
  const std::string pre = what + ": given modes: ";
  const Eigen::Index n = K.rows(), m = modes.lambda.size();
  if (K.cols() != n || M.rows() != n || M.cols() != n)
    throw std::invalid_argument(pre + "K and M are not square of one size");
  if (m < 1 || modes.phi.rows() != n || modes.phi.cols() != m)
    throw std::invalid_argument(pre + "phi is " + std::to_string(modes.phi.rows()) + " x " +
                                std::to_string(modes.phi.cols()) + ", expected " + std::to_string(n) + " x " +
                                std::to_string(m) + " (DOFs x eigenvalues, at least one)");
  const int zero = modes.rigid + modes.zero_energy;
  if (modes.rigid < 0 || modes.zero_energy < 0 || zero > m)
    throw std::invalid_argument(pre + "rigid = " + std::to_string(modes.rigid) + ", zero_energy = " +
                                std::to_string(modes.zero_energy) + ": expected >= 0 with a sum of at most " +
                                std::to_string(m));
  if (!modes.lambda.allFinite() || !modes.phi.allFinite())
    throw std::invalid_argument(pre + "a non-finite eigenvalue or mode entry");
  for (Eigen::Index j = 0; j < m; ++j) {
    if (j < zero && modes.lambda(j) != 0)
      throw std::invalid_argument(pre + "eigenvalue " + std::to_string(j + 1) + " of a zero mode is " +
                                  num(modes.lambda(j), 3) + ", expected 0");
    if (modes.lambda(j) < 0)
      throw std::invalid_argument(pre + "eigenvalue " + std::to_string(j + 1) + " is " + num(modes.lambda(j), 3) +
                                  ", expected >= 0");
    if (j > 0 && modes.lambda(j) < modes.lambda(j - 1))
      throw std::invalid_argument(pre + "eigenvalues not ascending at mode " + std::to_string(j + 1));
  }
  const Eigen::MatrixXd Mphi = M * modes.phi;
  const double ortho = (modes.phi.transpose() * Mphi - Eigen::MatrixXd::Identity(m, m)).cwiseAbs().maxCoeff();
  if (!(ortho <= kOrthonormalityTolerance))
    throw std::invalid_argument(pre + "max |phi^T M phi - I| = " + num(ortho, 3) + ", expected <= " +
                                num(kOrthonormalityTolerance, 3) + " (modes of another mass matrix?)");
  // phi^T K phi = diag(lambda): the reduced stiffness the model is built on (Eqs. 19-20).
  int w = 1;
  for (int c = 0; c < K.outerSize(); ++c) {
    int nnz = 0;
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it) ++nnz;
    w = std::max(w, nnz);
  }
  const Eigen::SparseMatrix<double> absK = K.cwiseAbs();
  const Eigen::MatrixXd absPhi = modes.phi.cwiseAbs();
  const Eigen::MatrixXd Q = absPhi.transpose() * (absK * absPhi);  // |p_i|^T |K| |p_j|
  const Eigen::MatrixXd D = modes.phi.transpose() * (K * modes.phi);
  const double eps = std::numeric_limits<double>::epsilon();
  for (Eigen::Index j = 0; j < m; ++j)
    for (Eigen::Index i = 0; i < m; ++i) {
      const double expected = i == j ? modes.lambda(j) : 0.0;
      const double bound = kStiffnessTolerance * std::sqrt(modes.lambda(i) * modes.lambda(j)) +
                           kRoundoffFactor * w * eps * Q(i, j);
      if (!(std::abs(D(i, j) - expected) <= bound))
        throw std::invalid_argument(pre + "(phi^T K phi)(" + std::to_string(i + 1) + ", " + std::to_string(j + 1) +
                                    ") = " + num(D(i, j), 3) + ", expected " + num(expected, 3) + " to " + num(bound, 3) +
                                    " (modes of another stiffness?)");
    }
}

}  // namespace flextrack
