#pragma once
/// @file
/// Constant force moving at constant speed over a pinned-pinned beam: closed-form modal series
/// (L. Fryba, Vibration of Solids and Structures under Moving Loads, 3rd ed., Thomas Telford
/// 1999, Ch. 1). Validation harness: pure Eigen + GSL.
///
/// The force P acts in the +w direction at x = v t for 0 <= t <= L/v (it enters at x = 0 at
/// t = 0 on a beam at rest) and leaves the beam at t = L/v; after that the beam vibrates freely.
/// With sine modes phi_n = sin(n pi x / L) (rho int phi_n^2 dx = rho L / 2):
///   w(x, t) = sum_n (2 P / (rho L)) sin(n pi x / L) q_n(t),
///   q_n'' + 2 zeta omega_n q_n' + omega_n^2 q_n = sin(Omega_n t) [0 <= t <= L/v], 0 after,
///   Omega_n = n pi v / L,  q_n(0) = q_n'(0) = 0.
/// Resonance Omega_n = omega_n (alpha = n, Eq. (82)) is finite for zeta > 0 and grows linearly
/// in t for zeta = 0; the undamped case uses a form that is exact at, and stable near, resonance.

#include <Eigen/Dense>

#include "series/pinned_beam.hpp"

namespace flextrack::validation::series {

/// Value and rate of one modal coordinate.
struct ModalState {
  double q = 0.0;      ///< q(t) [s^2] (response to a unit-amplitude sin forcing of a unit-mass oscillator)
  double q_dot = 0.0;  ///< dq/dt [s]
};

/// Closed-form response of q'' + 2 zeta omega q' + omega^2 q = sin(Omega t) for 0 <= t <= t_exit
/// (from rest at t = 0), and its free vibration for t > t_exit continuing from the state at t_exit.
/// Undamped (zeta == 0):
///   q = [ sin(omega t)/omega - t cos((Omega+omega) t/2) sinc((Omega-omega) t/2) ] / (Omega + omega),
/// algebraically equal to (sin Omega t - (Omega/omega) sin omega t) / (omega^2 - Omega^2) but free of
/// its cancellation near resonance; at Omega == omega exactly the limit (sin wt - wt cos wt)/(2 w^2).
/// Damped (0 < zeta < 1): steady-state A sin + B cos plus the decaying homogeneous solution that
/// brings it to rest at t = 0 (relative rounding ~ eps / zeta at resonance).
/// @param omega natural frequency > 0 [rad/s]; @param zeta in [0, 1); @param Omega forcing
/// frequency >= 0 [rad/s]; @param t_exit end of the forcing >= 0 [s]; @param t time >= 0 [s]
/// @throws std::invalid_argument on out-of-range arguments
ModalState movingForceModalResponse(double omega, double zeta, double Omega, double t_exit, double t);

/// Deflection w(x_j, t_i) of the beam under the moving force, N-term series.
/// @param P force [N] in the +w direction (a downward weight W in the z-up convention is P = -W)
/// @param v speed > 0 [m/s]
/// @param x evaluation points in [0, L] [m], size n_x
/// @param t times >= 0 [s], size n_t (any order)
/// @param n_modes number of sine terms N >= 1
/// @return n_t x n_x matrix of deflections [m]
/// @throws std::invalid_argument on out-of-range arguments
Eigen::MatrixXd movingForceDeflection(const PinnedBeam& beam, double P, double v,
                                      const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& t, int n_modes);

}  // namespace flextrack::validation::series
