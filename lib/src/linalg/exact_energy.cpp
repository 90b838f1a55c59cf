// phi^T K phi in double-double arithmetic (exact_energy.hpp).

#include "linalg/exact_energy.hpp"

#include <cmath>

namespace flextrack::detail {

double exactEnergy(const Eigen::SparseMatrix<double>& K, const Eigen::Ref<const Eigen::VectorXd>& phi) {
  // The sum is hi + lo. Each term t = K_ij phi_j phi_i: x + xe = K_ij phi_j exactly (fma gives
  // the rounding error of a product exactly), then y + ye = x phi_i exactly and xe phi_i (a
  // term of relative size u) in double; hi gathers the y by TwoSum, whose error e is exact,
  // and lo the small parts. What is lost is u times the small parts: u^2 of the terms.
  double hi = 0, lo = 0;
  for (int c = 0; c < K.outerSize(); ++c) {
    const double pc = phi(c);
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it) {
      const double pr = phi(it.row());
      const double x = it.value() * pc;
      const double xe = std::fma(it.value(), pc, -x);
      const double y = x * pr;
      const double ye = std::fma(x, pr, -y) + xe * pr;
      const double s = hi + y;
      const double z = s - hi;
      lo += ((hi - (s - z)) + (y - z)) + ye;
      hi = s;
    }
  }
  return hi + lo;
}

}  // namespace flextrack::detail
