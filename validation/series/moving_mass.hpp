#pragma once
/// @file
/// Moving masses (wheels) on a pinned-pinned or a free-free Euler-Bernoulli beam: modal Galerkin
/// series with full inertial coupling, integrated with GSL rk8pd. Validation harness: pure
/// Eigen + GSL, independent of the flextrack library.
///
/// Equations (derivation). w(x, t) = sum_j phi_j(x) q_j(t) with rho int phi_i phi_j dx = mu_b delta_ij
/// (pinned sine modes: mu_b = rho L / 2; free-free modes: mu_b = rho L). Wheel k rides at
/// x_k(t) = v t + d_k (constant speed), stays on the beam (bilateral contact) while 0 <= x_k <= L,
/// has mass m_k and carries a constant downward load W_k (W_k = m_k g for gravity; m_k = 0 with
/// W_k = P is the massless moving force). Its height is z_k = w(x_k, t), so
///   z_k' = phi_k . q' + v phi'_k . q,   z_k'' = phi_k . q'' + 2 v phi'_k . q' + v^2 phi''_k . q
/// (phi_k = phi(x_k), phi'_k = dphi/dx(x_k), ...; a term a phi'_k . q for an acceleration a is
/// not needed at constant speed). Lagrange: T = (mu_b/2) |q'|^2 + sum_k (m_k/2) z_k'^2,
/// V = (mu_b/2) sum omega_j^2 q_j^2 + sum_k W_k z_k, modal damping 2 zeta omega_j mu_b q_j'.
/// d/dt dT/dq'_j - dT/dq_j = mu_b q_j'' + m_k (z_k'' phi_kj + z_k' v phi'_kj) - m_k z_k' v phi'_kj
/// = mu_b q_j'' + m_k z_k'' phi_kj, hence
///   M(t) q'' + C(t) q' + K(t) q = F(t),
///   M = mu_b I + sum_k m_k phi_k phi_k^T,
///   C = mu_b diag(2 zeta omega_j) + sum_k 2 v m_k phi_k phi'_k^T,
///   K = mu_b diag(omega_j^2) + sum_k v^2 m_k phi_k phi''_k^T,
///   F = -sum_k W_k phi_k,
/// sums over the wheels on the beam (dividing by mu_b gives the normalised I + sum 2 m_k/(rho L)
/// phi_k phi_k^T of the pinned case). The contact force reported is
///   R_k = W_k + m_k z_k''   (force of the beam on the wheel, +z = up; the wheel pushes the beam
///   with -R_k, i.e. R_k is the wheel load, positive in compression).
/// Rail profile (track irregularity): the wheel rides on the beam's
/// running line lifted by a profile r(x) = sum a_i sin(2 pi x / lambda_i + phi_i) (fixed in
/// space, the beam's reference line is straight): z_k = w(x_k, t) + r(x_k), so
///   z_k' = phi_k . q' + v phi'_k . q + v r'(x_k),
///   z_k'' = phi_k . q'' + 2 v phi'_k . q' + v^2 phi''_k . q + v^2 r''(x_k).
/// r does not depend on q, so the Lagrange equations keep M, C, K and gain the load
/// -sum_k m_k v^2 r''(x_k) phi_k: the inertia of the mass forced along the profile's curvature
/// (W_k r(x_k) in V has no q derivative). Off a pinned beam the wheel rides the profile on rigid
/// ground: z = r, R = W + m v^2 r''. R_k = W_k + m_k z_k'' as before.
/// A wheel crossing a support (pinned) or a beam end (free-free) changes the equations
/// discontinuously: the integrator is restarted at every entry and exit time. For the pinned
/// beam phi_k = 0 at the supports, so the wheel's vertical-velocity jump v w_x there gives no
/// impulse to the modal state; off the beam the wheel runs on rigid ground (z = 0, R_k = W_k).
/// On the free-free beam the wheels must start on the beam and leave it into free flight
/// (constant vertical velocity, R_k = 0 after exit).
///
/// Known trap (pinned): the series contact force does not converge as the wheel approaches the exit
/// support. z'' sums w_tt + 2 v w_xt + v^2 w_xx from modal series, and near a pinned end under a
/// heavy fast wheel these sums do not settle: observed (series_test, alpha = 1, mu = 1) R/W =
/// -6.9, 4.2, 24.4 at x = 0.99 L for N = 8, 16, 32, against 0.336, 0.345, 0.347 at midspan.
/// Away from the supports the force converges, slowly (about N^-1 to N^-2; deflections ~ N^-3).
/// MovingMassResult::force_reliable marks samples within MovingMassOptions::support_margin * L of
/// a support; use the forces elsewhere, with wheel_position to select them.

#include <Eigen/Dense>

#include <vector>

#include "series/free_free_modes.hpp"
#include "series/pinned_beam.hpp"

namespace flextrack::validation::series {

/// One wheel (point mass in bilateral contact with the beam).
struct Wheel {
  double mass = 0.0;    ///< m_k >= 0 [kg]: inertia that follows the beam
  double load = 0.0;    ///< W_k [N]: constant force on the wheel along -z (m_k g for gravity)
  double offset = 0.0;  ///< d_k [m]: position x_k = v t + d_k
  /// A wheel of mass m under gravity g (load = m g), at offset d.
  static Wheel withGravity(double m, double g, double d) { return Wheel{m, m * g, d}; }
};

/// One harmonic of the rail profile r(x) = a sin(2 pi x / lambda + phase).
struct ProfileHarmonic {
  double amplitude = 0.0;   ///< a [m]
  double wavelength = 1.0;  ///< lambda > 0 [m]
  double phase = 0.0;       ///< [rad]
};

/// Integration and output options.
struct MovingMassOptions {
  /// Rail profile under the wheels (see the file comment); empty = straight (the classical case).
  std::vector<ProfileHarmonic> profile;
  int n_modes = 10;             ///< pinned: number of sine modes N; free-free: number of flexible modes (plus 2 rigid)
  double speed = 0.0;           ///< v >= 0 [m/s]; v = 0 parks the wheels at their offsets
  double tolerance = 1e-11;     ///< eps_abs = eps_rel of the gsl_odeiv2 driver on the scaled state (see .cpp)
  double support_margin = 0.05; ///< fraction of L next to a pinned support where forces are flagged unreliable
  Eigen::VectorXd q0;           ///< initial modal coordinates [m] (size = number of modes), empty = 0
  Eigen::VectorXd q_dot0;       ///< initial modal rates [m/s], empty = 0
};

/// Output sampled at the requested times (rows, in the order given).
struct MovingMassResult {
  Eigen::VectorXd time;                 ///< n_t [s]
  Eigen::MatrixXd deflection;           ///< n_t x n_x: total w(x, t) (free-free: rigid + elastic) [m]
  Eigen::MatrixXd elastic_deflection;   ///< n_t x n_x: flexible modes only (pinned: same as deflection) [m]
  Eigen::MatrixXd wheel_position;       ///< n_t x n_w: x_k [m]
  Eigen::MatrixXd wheel_height;         ///< n_t x n_w: z_k [m] (on the beam: w(x_k) + r(x_k))
  Eigen::MatrixXd wheel_profile;        ///< n_t x n_w: r(x_k) [m], the profile under the wheel
  Eigen::MatrixXd wheel_velocity;       ///< n_t x n_w: z_k' [m/s]
  Eigen::MatrixXd contact_force;        ///< n_t x n_w: R_k, beam on wheel along +z [N]
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> force_reliable;  ///< n_t x n_w, see file comment
  Eigen::MatrixXd q;                    ///< n_t x n_modes modal coordinates [m]
  Eigen::MatrixXd q_dot;                ///< n_t x n_modes [m/s]
  Eigen::VectorXd momentum;             ///< n_t: total vertical linear momentum, beam + wheels [kg m/s]
                                        ///< (free-free only; zero vector for the pinned beam)
};

/// Time-frozen matrices of M q'' + C q' + K q = F (see the file comment) at time t.
struct ModalMatrices {
  Eigen::MatrixXd M;  ///< N x N mass matrix [kg] (symmetric positive definite)
  Eigen::MatrixXd C;  ///< N x N damping and gyroscopic-like 2 v m phi phi'^T terms [kg/s] (not symmetric)
  Eigen::MatrixXd K;  ///< N x N stiffness plus v^2 m phi phi''^T terms [N/m] (not symmetric)
  Eigen::VectorXd F;  ///< N modal loads -sum_k W_k phi_k [N]
};

/// Moving wheels on a pinned-pinned beam, sine-mode Galerkin with full inertial coupling.
/// @param times output times >= 0 [s] (any order); @param x_out evaluation points in [0, L] [m]
/// @throws std::invalid_argument on bad input; std::runtime_error if the integrator fails
MovingMassResult simulatePinnedMovingMasses(const PinnedBeam& beam, const std::vector<Wheel>& wheels,
                                            const MovingMassOptions& options,
                                            const Eigen::Ref<const Eigen::VectorXd>& times,
                                            const Eigen::Ref<const Eigen::VectorXd>& x_out);

/// Moving wheels on a free-free beam in free space; wheels must start on the beam (0 <= d_k < L;
/// d_k = L only when parked, v = 0).
/// Modal order: translation, rotation, flexible 1..n (FreeFreeModes).
MovingMassResult simulateFreeFreeMovingMasses(const FreeBeam& beam, const std::vector<Wheel>& wheels,
                                              const MovingMassOptions& options,
                                              const Eigen::Ref<const Eigen::VectorXd>& times,
                                              const Eigen::Ref<const Eigen::VectorXd>& x_out);

/// Initial modal state of a free-free beam deformed in its first flexible mode with tip deflection
/// w(0) = tip_amplitude (phi_1(0) = 2, so q_2 = tip_amplitude / 2), size n_flexible + 2.
Eigen::VectorXd freeFreeFirstModeState(double tip_amplitude, int n_flexible);

/// M, C, K, F of the pinned-beam system at time t (wheels on the beam at that time).
ModalMatrices pinnedModalMatrices(const PinnedBeam& beam, const std::vector<Wheel>& wheels, double speed,
                                  double t, int n_modes);

/// M, C, K, F of the free-free system at time t.
ModalMatrices freeFreeModalMatrices(const FreeBeam& beam, const std::vector<Wheel>& wheels, double speed,
                                    double t, int n_flexible);

}  // namespace flextrack::validation::series
