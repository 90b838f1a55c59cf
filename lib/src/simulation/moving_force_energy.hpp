#pragma once
// The energy balance of the event-driven modal_exact walk of moving forces
// (moving_force_exact.hpp; docs/theory.md, "The exact moving-force integrator"): the energies
// at a row from the modal state, the works of the drive, the loads and the damping by Gauss
// quadrature of their powers on the closed form of each segment.

#include <Eigen/Core>

#include "flextrack/algorithm/recover.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "simulation/moving_force_peaks.hpp"

namespace flextrack::detail {

/// Whether the balance below is the model's (recover()'s energies and powers): no vehicle
/// modes (m2 = 0), no damper on the contact DOFs (Dcc p_s = 0) and a diagonal structure
/// damping phi_1^T D1 phi_1. Otherwise a run with energy columns takes the generic walk.
bool movingForceEnergyExact(const ReducedModel& model);

/// With constant matrices Eq. (62) is m_i q_i'' + c_i q_i' + k_i q_i = f_i(t) per mode,
/// f = F_0 + B(s)^T w, w = f2c + P0_c (the wheels' weights and constant vehicle loads). The
/// energy of recover() is E = sum (m v^2 + k q^2) / 2 - f1 . eta_1 - (B^T f2c) . eta_1 -
/// s f2c . p_s, and along the motion dE/dt = P_drive + P_load - P_damp exactly, with
///   P_drive = -s' w . p_s - (d/dt B^T w) . eta_1          (-s' F_c . (G_s q_1b + p_s)),
///   P_load  = (P0_1 + B^T P0_c) . eta_1' + (d/dt B^T P0_c) . eta_1 + s' P0_c . p_s,
///   P_damp  = sum c v^2.
class MovingForceEnergy {
 public:
  using Cubic = Eigen::Matrix<double, Eigen::Dynamic, 4>;
  /// F0 the constant part of the modal load (its first m1 entries are f1 + P0_1), w the
  /// wheels' weights (n_c), m, c, k the modes' diagonals, omega_max the highest mode's circular
  /// frequency [rad/s], s_dot the constant speed.
  MovingForceEnergy(const ReducedModel& model, const Eigen::VectorXd& F0, const Eigen::VectorXd& w,
                    const Eigen::VectorXd& m, const Eigen::VectorXd& c, const Eigen::VectorXd& k, double omega_max,
                    double s_dot);
  /// The segment's load G (m1 + m2 rows, powers of u = tau / h) and its share of the wheels'
  /// gravity, Ag = B^T f2c (m1 rows, the same powers).
  void segment(const Cubic& G, const Cubic& Ag, double h);
  /// The works of the drive, the loads and the damping over [tau_a, tau_b] of the segment
  /// `seg` (its closed form), added to drive, load, damp [J].
  void integrate(const ModalSegment& seg, double tau_a, double tau_b, double& drive, double& load, double& damp);
  /// recover()'s energies at tau of the segment with the state (d, v) and the position s:
  /// rec.kinetic, rec.potential, rec.vibration, and the powers rec.drive_power, load_power,
  /// damping_power.
  void energies(double tau, double s, const Eigen::VectorXd& d, const Eigen::VectorXd& v, Recovered& rec) const;

 private:
  void powers(double tau, const Eigen::VectorXd& d, const Eigen::VectorXd& v, double& drive, double& load,
              double& damp) const;
  int m1_ = 0;
  Eigen::VectorXd m_, c_, k_, f1_, P01_;
  double sd_ = 0, w_p_ = 0, g_p_ = 0, l_p_ = 0;  // s', w . p_s, f2c . p_s, P0_c . p_s
  double piece_ = 0;                            // the longest quadrature piece [s]
  double h_ = 1;
  Cubic W_, Ag_;  // B^T w and B^T f2c on the segment (m1 rows)
  Eigen::VectorXd d_, v_, a_;  // scratch
};

}  // namespace flextrack::detail
