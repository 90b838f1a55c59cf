#pragma once
/// @file
/// Pinned-pinned (simply supported) Euler-Bernoulli beam: data, sine modes, static deflection.
///
/// Part of the validation harness: pure Eigen + GSL, independent of the flextrack library.
/// Sign convention used throughout validation/series: w(x, t) is the transverse deflection,
/// positive along +z (up); a force "in the +w direction" pushes the beam up.

#include <Eigen/Dense>

namespace flextrack::validation::series {

/// Uniform pinned-pinned Euler-Bernoulli beam with modal (per-mode) viscous damping.
struct PinnedBeam {
  double length = 1.0;         ///< L [m], > 0
  double EI = 1.0;             ///< bending stiffness [N m^2], > 0
  double rho = 1.0;            ///< mass per unit length [kg/m], > 0
  double zeta = 0.0;           ///< modal damping ratio, same for every mode, 0 <= zeta < 1

  /// Throws std::invalid_argument naming the field if a value is out of range.
  void validate() const;
  /// Natural circular frequency of sine mode n (n >= 1): omega_n = (n pi / L)^2 sqrt(EI / rho) [rad/s].
  double omega(int n) const;
  /// Speed v [m/s] for the speed parameter alpha = pi v / (omega_1 L) (Eq. (82), as corrected in docs/theory.md, "Corrections to the paper", "Eq. (82): alpha").
  double speedForAlpha(double alpha) const;
  /// Speed parameter alpha = pi v / (omega_1 L) of a speed v [m/s].
  double alphaForSpeed(double v) const;
};

/// Static deflection at x of a pinned-pinned beam under a point force P (in the +w direction)
/// at position a; closed form (e.g. Roark, simply supported beam, intermediate load):
/// with x1 = min(x, a), x2 = L - max(x, a):  w = P x1 x2 (L^2 - x1^2 - x2^2) / (6 EI L).
/// @param x, a positions in [0, L] [m]
/// @throws std::invalid_argument if x or a lies outside [0, L]
double staticDeflection(const PinnedBeam& beam, double P, double a, double x);

/// The same static deflection from the sine series truncated at n_modes terms:
/// w = sum_n 2 P L^3 / (EI pi^4 n^4) sin(n pi a / L) sin(n pi x / L).
/// Truncation error <= 2 |P| L^3 / (EI pi^4) * 1 / (3 N^3) (tail of sum n^-4 bounded by its integral).
/// @throws std::invalid_argument if n_modes < 1 or x, a outside [0, L]
double staticDeflectionSeries(const PinnedBeam& beam, double P, double a, double x, int n_modes);

}  // namespace flextrack::validation::series
