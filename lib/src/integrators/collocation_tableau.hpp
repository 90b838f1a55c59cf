#pragma once
/// @file
/// Private header: the Butcher tableaux of the collocation Runge-Kutta methods (Gauss-Legendre
/// and Radau IIA) for any number of stages s in 1..5, computed from their definition, and the
/// eigen-decomposition of the Butcher matrix used to decouple the stage equations.

#include <Eigen/Core>
#include <complex>
#include <vector>

namespace flextrack::detail {

enum class CollocationFamily { Gauss, Radau };

/// The s-stage collocation method of the given family (Hairer & Wanner, Solving Ordinary
/// Differential Equations II, Section IV.5):
///  - nodes c: Gauss-Legendre, the roots of the shifted Legendre polynomial P_s(2c - 1) (order
///    2s, A-stable, symplectic); Radau IIA, the roots of P_s(2c - 1) - P_{s-1}(2c - 1), so that
///    c_s = 1 (order 2s - 1, L-stable, stiffly accurate);
///  - a_ij = integral_0^{c_i} l_j(x) dx and b_j = integral_0^1 l_j(x) dx with l_j the Lagrange
///    basis polynomial of the nodes (the collocation conditions C(s)).
/// The roots are found in long double (Newton from the Chebyshev-Gauss guesses, deflating the
/// found ones) and every integral is exact polynomial arithmetic in long double, so the table is
/// correct to a few ulps of double (checked against Hairer & Wanner's Tables 5.2 and 5.5 in
/// tests/integrators/integrator_collocation_test.cpp).
struct CollocationTableau {
  CollocationFamily family = CollocationFamily::Gauss;
  int s = 0;
  Eigen::VectorXd c, b;
  Eigen::MatrixXd a;
  Eigen::MatrixXd a2;   ///< a * a (the displacement stage weights of the Nystrom form)
  Eigen::VectorXd ba;   ///< (b^T a)^T (the displacement end weights)
  /// a = T diag(lambda) T^-1. Complex eigenvalues come in conjugate pairs whose columns of T are
  /// conjugate; a real eigenvalue has a real column.
  Eigen::VectorXcd lambda;
  Eigen::MatrixXcd T, Tinv;
  /// The eigenvalues whose systems are solved: every real one and the one of each conjugate
  /// pair with Im > 0 (the other's solution is the conjugate). Indices into lambda.
  std::vector<int> solved;
  /// For each index of lambda: the index of its conjugate partner (itself when real).
  std::vector<int> partner;
  int order() const { return family == CollocationFamily::Gauss ? 2 * s : 2 * s - 1; }
};

/// @throws std::invalid_argument unless 1 <= s <= 5.
CollocationTableau makeCollocationTableau(CollocationFamily family, int s);

}  // namespace flextrack::detail
