#pragma once
/// @file
/// Free-free (unsupported) uniform Euler-Bernoulli beam: characteristic roots and mode shapes in
/// a form that stays accurate for large beta L. Validation harness: pure Eigen + GSL.
///
/// Flexible modes: beta_n L is the n-th positive root of cos(bL) cosh(bL) = 1 (e.g. Blevins,
/// Formulas for Natural Frequency and Mode Shape, Table 8-1: 4.73004074, 7.85320462, ...),
/// omega_n = beta_n^2 sqrt(EI / rho). The textbook shape
///   phi = cosh bx + cos bx - sigma (sinh bx + sin bx),  sigma = (cosh bL - cos bL)/(sinh bL - sin bL)
/// subtracts numbers of size e^{bL}/2 to get O(1) and loses all digits by bL ~ 35. Expanding the
/// hyperbolic functions into exponentials and multiplying numerator and denominator of sigma by
/// 2 e^{-bL} (E = e^{-bL}, s = sin bL, c = cos bL, D = 1 - E^2 - 2 E s):
///   sigma = (1 + E^2 - 2 E c) / D,
///   (1 + sigma) e^{-bx} / 2 = e^{-bx} (1 - E (s + c)) / D          =: e^{-bx} a,
///   (1 - sigma) e^{+bx} / 2 = e^{-b(L-x)} (c - s - E) / D           =: e^{-b(L-x)} b,
///   phi(x) = cos bx - sigma sin bx + a e^{-bx} + b e^{-b(L-x)},
/// where every term is O(1) for every x in [0, L] and every bL (no overflow, no cancellation).
/// Derivatives: phi^(k) = beta^k [ (cos/sin part)^(k) + (-1)^k a e^{-bx} + b e^{-b(L-x)} ].
/// phi(0) = 2, phi(L) = 2 (-1)^(n+1), int_0^L phi^2 dx = L.

#include <Eigen/Dense>

namespace flextrack::validation::series {

/// beta_n L of the n-th flexible free-free mode, n >= 1: root of cos(x) - 1/cosh(x) = 0 (the
/// scaled form of cos x cosh x = 1, no overflow) bracketed in [(n+1/2) pi - 1/2, (n+1/2) pi + 1/2]
/// and solved with gsl_root_fsolver_brent to a relative interval of 4 DBL_EPSILON.
/// @throws std::invalid_argument if n < 1; std::runtime_error if GSL fails
double freeFreeBetaL(int n);

/// Uniform free-free beam (no supports, no gravity in the free-space examples).
struct FreeBeam {
  double length = 1.0;  ///< L [m], > 0
  double EI = 1.0;      ///< bending stiffness [N m^2], > 0
  double rho = 1.0;     ///< mass per unit length [kg/m], > 0
  double zeta = 0.0;    ///< modal damping ratio of the flexible modes, 0 <= zeta < 1
  /// Throws std::invalid_argument naming the field if a value is out of range.
  void validate() const;
};

/// Modal basis of the free-free beam: index 0 is the rigid translation phi = 1, index 1 the rigid
/// rotation about the centre phi = sqrt(3) (2x/L - 1), index j >= 2 the flexible mode n = j - 1.
/// Every shape is normalised to int_0^L phi_i phi_j dx = L delta_ij (rho int phi^2 = rho L).
class FreeFreeModes {
 public:
  /// @param n_flexible number of flexible modes (>= 0); size() = n_flexible + 2
  /// @throws std::invalid_argument on a bad beam or n_flexible < 0
  FreeFreeModes(const FreeBeam& beam, int n_flexible);

  /// Number of modes, rigid included (n_flexible + 2).
  int size() const { return static_cast<int>(beta_.size()); }
  /// The beam the modes were built for.
  const FreeBeam& beam() const { return beam_; }
  /// omega_j [rad/s]: 0 for the two rigid modes.
  double omega(int j) const;
  /// beta_j [1/m] (0 for the rigid modes).
  double beta(int j) const { return beta_[j]; }

  /// d^k phi_j / dx^k at x, k in 0..3 (x in [0, L], [m^-k]).
  /// @throws std::invalid_argument if j, k or x are out of range
  double shape(int j, double x, int k = 0) const;

  /// phi, phi', phi'' of every mode at x (each of size size()). No allocation.
  void evaluate(double x, Eigen::Ref<Eigen::VectorXd> phi, Eigen::Ref<Eigen::VectorXd> dphi,
                Eigen::Ref<Eigen::VectorXd> ddphi) const;

 private:
  double flexShape(int j, double x, int k) const;
  FreeBeam beam_;
  Eigen::VectorXd beta_, sigma_, a_, b_;
};

/// Textbook (unscaled) free-free shape cosh bx + cos bx - sigma (sinh bx + sin bx), for
/// cross-checking the scaled form at small beta L only (it loses digits as e^{bL} eps).
double freeFreeShapeTextbook(double betaL, double L, double x);

}  // namespace flextrack::validation::series
