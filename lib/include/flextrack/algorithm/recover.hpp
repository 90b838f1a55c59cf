#pragma once
/// @file
/// The physical quantities of a step recovered from the modal coordinates: wheel kinematics,
/// contact forces, energies and powers.

#include <Eigen/Core>

#include "flextrack/model/workspace.hpp"

namespace flextrack {

class ReducedModel;

/// Physical quantities recovered from (eta, eta', eta'') after evaluate() at the same s.
struct Recovered {
  /// Wheel displacements, velocities, accelerations (Eq. 63: G q1b + p and its derivatives).
  /// At a component the wheel leaves free (Wheel::constrained) this is the motion of the rail
  /// point under the wheel, not the wheel's own (an internal DOF: probe the vehicle node).
  Eigen::VectorXd q2b, q2b_dot, q2b_ddot;
  Eigen::VectorXd q2b_rel_dot;  ///< q2b' - s' p_s: wheel velocities relative to the rigid travel (damped)
  /// What strains the vehicle through Kcc: q2b without the travel, less the structure's rigid
  /// modes' part B phi_r eta_r when TermSet::k0_rigid is off (that part strains nothing).
  Eigen::VectorXd q2b_strain;
  Eigen::VectorXd contact_force;          ///< F_c (n_c): force of body 2 on body 1 [N], Eq. (9); 0 at a free component
  double kinetic = 0, potential = 0;      ///< energies [J] (potential includes gravity)
  /// Vibration energy [J]: the kinetic energy relative to the rigid travel plus the elastic
  /// energy of both bodies (no gravity, no travel). The scale of the energy balance.
  double vibration = 0;
  double damping_power = 0;               ///< v_rel^T D v_rel [W] (>= 0), v_rel relative to the travel
  /// Power of the drive [W]: the constraint forces, -s' F_c.(G_s q_1b + p_s), plus the power
  /// it spends on the vehicle's dampers through the travelling frame, -s' p~^T D2 v_rel.
  double drive_power = 0;
  double load_power = 0;                  ///< power of time-varying nodal loads [W]
  Eigen::VectorXd work;                   ///< scratch (G_s q_1b), sized once
  Eigen::VectorXd tmp_c, tmp_1, tmp_2;    ///< scratch of sizes n_c, m1, m2
  /// A free structure: the generalized force of the traction on the turned vehicle position
  /// (free_rotation.hpp), m1 + m2 (zero otherwise), and its 3 x (m1 + m2) scratch.
  Eigen::VectorXd rot_force;
  Eigen::MatrixXd rot_Dv;
  explicit Recovered(const ReducedModel& model);
};

/// Contact forces (Eq. 9 with E_2 of Eq. 11, projected on phi~2), energies and powers.
void recover(const ReducedModel& model, const Workspace& ws, const Eigen::VectorXd& eta,
             const Eigen::VectorXd& eta_dot, const Eigen::VectorXd& eta_ddot, double t,
             Recovered& out);

/// The wheels' kinematics (q2b, q2b_dot, q2b_ddot, q2b_rel_dot) and contact forces of
/// recover(), without the energies and powers: what a check of the normal forces needs.
void recoverContact(const ReducedModel& model, const Workspace& ws, const Eigen::VectorXd& eta,
                    const Eigen::VectorXd& eta_dot, const Eigen::VectorXd& eta_ddot, double t, Recovered& out);

}  // namespace flextrack
