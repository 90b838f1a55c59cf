#pragma once
/// @file
/// Private header: the solve of (diag(d) + L Y) x = g by the Woodbury identity,
///   (D + L Y)^-1 = D^-1 - D^-1 L (I_r + Y D^-1 L)^-1 Y D^-1,
/// for a diagonal D (n) and a rank-r correction L Y (L: n x r real, Y: r x n). The factor
/// costs O(n r^2), a solve O(n r): the collocation integrator's iteration matrices of Eq. (62)
/// in modal coordinates (integrator.hpp, LowRankForm). Real or complex (the complex
/// eigenvalues of the collocation matrix). Every buffer is sized by resize(): factor and
/// solve do not allocate.

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

namespace flextrack::detail {

template <typename Scalar>
class WoodburyFactor {
 public:
  using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Mat = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  void resize(Eigen::Index n, Eigen::Index r) {
    dinv_.setZero(n);
    Y_.setZero(r, n);
    DinvL_.setZero(n, r);
    S_.setZero(r, r);
    z_.setZero(r);
    y_.setZero(r);
    lu_ = Eigen::PartialPivLU<Mat>(r);
  }

  /// Factor diag(d) + L Y (every d_i != 0). false when the capacitance I + Y D^-1 L is
  /// singular to working precision or not finite (then diag(d) + L Y is, too: det = prod(d) det(I + Y D^-1 L)).
  template <typename DVec, typename YMat>
  bool factor(const DVec& d, const Eigen::MatrixXd& L, const YMat& Y) {
    dinv_ = d.cwiseInverse();
    Y_ = Y;
    DinvL_ = dinv_.asDiagonal() * L.template cast<Scalar>();
    S_.noalias() = Y_ * DinvL_;
    S_.diagonal().array() += Scalar(1);
    if (!S_.allFinite() || !dinv_.allFinite()) return false;
    if (S_.rows() > 0) {
      lu_.compute(S_);
      det_ = lu_.determinant();
      // Singular to working precision: |det| below eps times Hadamard's bound on the sizes
      // the columns of S = I + Y D^-1 L are summed from, prod_j (1 + |column j of Y D^-1 L|)
      // (a cancellation of I against Y D^-1 L to round-off; no allocation, unlike rcond()).
      double bound = 1;
      for (Eigen::Index j = 0; j < S_.cols(); ++j) {
        const double off = S_.col(j).squaredNorm() - std::norm(S_(j, j)) + std::norm(S_(j, j) - Scalar(1));
        bound *= 1 + std::sqrt(std::max(0.0, off));
      }
      if (!(std::abs(det_) > std::numeric_limits<double>::epsilon() * bound) || !std::isfinite(std::abs(det_)))
        return false;
    } else {
      det_ = Scalar(1);
    }
    return true;
  }

  /// g := (diag(d) + L Y)^-1 g.
  template <typename V>
  void solveInPlace(V&& g) {
    g = g.cwiseProduct(dinv_);
    if (Y_.rows() == 0) return;
    z_.noalias() = Y_ * g;
    y_ = lu_.solve(z_);
    g.noalias() -= DinvL_ * y_;
  }

  /// det(I + Y D^-1 L) = det(diag(d) + L Y) / prod(d).
  Scalar capacitanceDeterminant() const { return det_; }

 private:
  Vec dinv_;
  Mat Y_, DinvL_, S_;
  Vec z_, y_;
  Eigen::PartialPivLU<Mat> lu_;
  Scalar det_ = Scalar(1);
};

}  // namespace flextrack::detail
