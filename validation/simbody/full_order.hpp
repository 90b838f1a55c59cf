#pragma once
/// @file
/// Full-order reference model of the validation harness: the unreduced system of Eqs. (12) and
/// (1) (structure + vehicle + Lagrange multipliers F_c), built and integrated by Simbody.
///
/// It shares only the INPUT side of flextrack (FeModel: nodes, DOF map, M, K, D, elements). It
/// does not use the library's reduction, contact kinematics (rails, G matrix) or integrators:
/// the rail interpolation of Eqs. (65)-(75) is written again here (full_order.cpp), the
/// constraint is enforced by Simbody's multipliers, and the time integration is Simbody's.
///
/// Model construction (one Simbody body per coordinate, all on Ground):
///  - Nodal coordinates (a body whose M is diagonal, e.g. HRZ-lumped): one
///    MobilizedBody::Slider per FE DOF, mass M_ii, so Simbody's q is exactly the absolute
///    nodal displacement (q-dot = u). A rotational DOF is a slider whose mass is the rotary
///    inertia. Every M_ii must be positive.
///  - Modal coordinates (any SPD M, e.g. consistent mass): q = Phi eta with ALL the modes of
///    the unconstrained FE body (Phi^T M Phi = I), one unit-mass slider per eta. Still full
///    order; the contact rows become G(s) Phi.
///  - Elastic, damping and external (gravity) forces: one Force::Custom applying the
///    mobility forces F - K z - D z-dot in the chosen coordinates z.
///  - Contacts: one Constraint::Custom (rheonomic, holonomic), one equation per held wheel
///    translation (FullOrderScene::wheel_constrained; all dim of them by default),
///    q_2b = G(s) q_1b + p(s), Eq. (1), G from Hermite (bending) and linear (axial)
///    interpolation over the rail element under the wheel, G = 0 off the rails (rigid
///    approach/exit track, q_2b = p(s)).
///
/// Instants where G(s) is only C0 in s (a wheel crossing a rail node: the axial rows of dG/ds
/// jump at every node, and entering or leaving the rail over a support with nonzero slope makes
/// the wheel's transverse velocity jump by s-dot times the slope) are treated explicitly: the
/// integration is split there, the velocity jump is applied by an impulsive projection (see
/// JumpTreatment) and reported in FullOrderResult::events, and the integrator is restarted.

#include <flextrack/fe/fe_model.hpp>

#include <Eigen/Core>
#include <array>
#include <functional>
#include <string>
#include <vector>

namespace flextrack::validation {

/// Damping of one body in the full-order model.
struct FullOrderDamping {
  enum class Kind {
    None,      ///< no damping
    Rayleigh,  ///< D = alpha M + beta K
    Modal,     ///< modal damping ratio zeta for every flexible mode (D = M Phi 2 zeta Omega Phi^T M)
    Explicit,  ///< the FeModel's own D (throws if absent)
  };
  Kind kind = Kind::None;
  double alpha = 0;  ///< [1/s], Rayleigh
  double beta = 0;   ///< [s], Rayleigh
  double zeta = 0;   ///< [-], Modal
};

/// One wheel's rail: an ordered chain of Beam elements of the structure, collinear (the paper's
/// rectilinear track, Sec. IV.A), traversed from the chain's first node.
struct FullOrderRail {
  std::vector<int> elements;  ///< indices into structure.elements, consecutive ones share a node
  /// Rail coordinate (distance from the chain's first node along the rail) of the wheel at
  /// s = 0 [m]; at time t the wheel is at sigma = s(t) + offset. Off [0, rail length] the wheel
  /// runs on the rigid approach/exit track.
  double offset = 0;
  /// Contact offset: the rail's running line relative to the beam axis of its elements [m],
  /// global components, perpendicular to the rail (a rail on top of or beside a chord). The
  /// wheel touches the point of the rotating cross-section at this offset (its motion along
  /// the rail is measured along the axis). Zero: the wheel runs on the beam axis.
  Eigen::Vector3d contact_offset = Eigen::Vector3d::Zero();
};

/// Coordinates used for one body.
enum class FullOrderCoordinates {
  Auto,   ///< Nodal if M is diagonal, else Modal
  Nodal,  ///< one slider per FE DOF (M must be diagonal and positive)
  Modal,  ///< all modes of the unconstrained body, one unit-mass slider per mode
};

/// The scene: two FE bodies, rails, prescribed motion s(t), loads and initial conditions.
struct FullOrderScene {
  FeModel structure;  ///< body 1 (dim 2 or 3)
  FeModel vehicle;    ///< body 2, same dim (point masses at wheel nodes, or flexible with K)
  std::vector<int> wheel_nodes;     ///< vehicle nodes in contact, one per rail
  std::vector<FullOrderRail> rails;  ///< rails[k]: the rail of wheel_nodes[k]
  /// Which global translations (x, y, z) of wheel k the contact holds (one entry per wheel, or
  /// empty: every translation of every wheel). A free component has no constraint equation and
  /// no multiplier (contact force 0): e.g. a wheel that rolls along the rail.
  std::vector<std::array<bool, 3>> wheel_constrained;
  std::function<double(double)> s;      ///< s(t) [m]
  std::function<double(double)> s_dot;  ///< ds/dt [m/s]
  std::function<double(double)> s_ddot; ///< d2s/dt2 [m/s^2]
  std::vector<double> motion_breakpoints;  ///< times where s-ddot jumps (integration restarts)
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  ///< uniform acceleration [m/s^2], both bodies
  Eigen::VectorXd structure_load;  ///< constant extra load on structure DOFs (n1, or empty)
  Eigen::VectorXd vehicle_load;    ///< constant extra load on vehicle DOFs (n2, or empty) [N]
  FullOrderDamping structure_damping;
  FullOrderDamping vehicle_damping;
  FullOrderCoordinates structure_coordinates = FullOrderCoordinates::Auto;
  FullOrderCoordinates vehicle_coordinates = FullOrderCoordinates::Auto;
  /// Initial absolute structure displacement and velocity at t0 (n1 each, or empty = zero).
  Eigen::VectorXd structure_q0, structure_u0;
  /// Initial vehicle deformation (n2, or empty = zero), added to the rigid travel of wheel 0;
  /// the wheel DOFs are then set from the constraint, Eq. (1), and its time derivative.
  Eigen::VectorXd vehicle_q0;
};

/// How a velocity jump imposed by the rail kinematics (see the file comment) is applied.
enum class JumpTreatment {
  /// Perfectly plastic contact impulse: u+ = u- - M^-1 A^T (A M^-1 A^T)^-1 (A u- + c), A the
  /// constraint Jacobian; the structure receives the reaction.
  PlasticImpulse,
  /// Structure velocities are kept; only vehicle coordinates change (M-weighted least change).
  /// This is what a transformation q-bar = T q + p-bar, Eq. (15), with continuous q-dot does.
  KeepStructureVelocity,
};

/// Numerical options.
/// Environment: FLEXTRACK_SIMBODY_TRACE set prints the integrator's progress at every report
/// time and every segment boundary (velocity error, impulse) to stderr.
struct FullOrderOptions {
  std::string integrator = "cpodes";  ///< "rkm", "rkf", "rk3", "rk2", "cpodes", "verlet", "see2"
  double accuracy = 1e-6;             ///< Simbody integrator accuracy (relative)
  double constraint_tolerance = 1e-9; ///< Simbody constraint tolerance
  double t0 = 0;                      ///< start time [s]
  std::vector<double> output_times;   ///< increasing, > = t0 [s]
  std::vector<int> probes;            ///< structure DOF indices recorded (displacement, velocity)
  std::vector<int> vehicle_probes;    ///< vehicle DOF indices recorded (displacement)
  JumpTreatment jump = JumpTreatment::PlasticImpulse;
  bool restart_at_rail_nodes = true;  ///< split the integration at every rail-node crossing
  double max_step = 0;                ///< > 0: integrator maximum step [s]
};

/// A velocity jump applied at a C0 instant of the rail kinematics.
struct FullOrderEvent {
  double time = 0;
  int wheel = 0;
  int rail_node = 0;          ///< position of the crossed node in the rail's node chain
  double velocity_error = 0;  ///< |A u- + c| before the jump [m/s]
  double impulse = 0;         ///< |(A M^-1 A^T)^-1 (A u- + c)| [N s] (PlasticImpulse)
};

/// Histories and statistics of one run. When ok is false the histories hold the output times
/// reached before the failure and message says what failed (e.g. CPodes "error test failed").
struct FullOrderResult {
  bool ok = false;
  std::string message;
  Eigen::VectorXd times;                        ///< output times reached [s]
  Eigen::MatrixXd probes;                       ///< times x probes, structure displacement
  Eigen::MatrixXd probe_velocities;             ///< times x probes
  Eigen::MatrixXd vehicle_probes;               ///< times x vehicle probes
  /// times x vehicle probes, the second time derivative of the same DOFs (absolute, Simbody's
  /// constrained u-dot at the output time: e.g. a car body's vertical acceleration)
  Eigen::MatrixXd vehicle_probe_accelerations;
  /// contact_forces[k]: times x dim, force of wheel k ON the structure, global components,
  /// positive along +axis (the paper's F_c; a parked mass m under gravity g gives m g);
  /// 0 while the wheel is on the rigid approach/exit track.
  std::vector<Eigen::MatrixXd> contact_forces;
  Eigen::VectorXd constraint_error;             ///< max |position error| at each output time [m]
  std::vector<FullOrderEvent> events;
  double wall_seconds = 0;
  double cpu_seconds = 0;    ///< CPU time of the process during the run (harness/cpu_time.hpp)
  long steps = 0;            ///< integrator steps taken (all segments)
  long realizations = 0;     ///< state realizations (a cost measure)
  int segments = 0;          ///< integration segments (restarts + 1)
  int num_bodies = 0;        ///< Simbody mobilized bodies (Ground excluded)
  int num_coordinates = 0;   ///< Simbody q
  int num_constraints = 0;   ///< constraint equations (multipliers)
  std::string structure_coordinates;  ///< "nodal" or "modal"
  std::string vehicle_coordinates;
};

/// Build the Simbody model of `scene` and integrate it over the output times.
/// @throws std::invalid_argument on an inconsistent scene (sizes, rails not Beam chains, a rail
///         not straight, zero mass on a nodal DOF, unknown integrator); integration failures are
///         returned in the result (ok = false), never thrown.
FullOrderResult runFullOrder(const FullOrderScene& scene, const FullOrderOptions& options);

/// Static equilibrium of the Simbody model at time t (s = s(t), u = 0), found by Newton
/// iteration on the residuals Simbody computes: the constrained accelerations u-dot (zero at
/// equilibrium, where M u-dot = F - K z - A^T lambda) and the contact position errors, with a
/// finite-difference Jacobian (exact up to rounding: the model is linear in z at fixed t).
struct FullOrderStatic {
  Eigen::VectorXd structure_q;                ///< n1, absolute displacement
  Eigen::VectorXd vehicle_q;                  ///< n2
  std::vector<Eigen::Vector3d> contact_forces; ///< per wheel, on the structure (see above)
  double constraint_error = 0;                ///< max |position error| [m]
  double residual_acceleration = 0;           ///< max |u-dot| at the solution [m/s^2, rad/s^2]
  int iterations = 0;
  int num_bodies = 0, num_coordinates = 0, num_constraints = 0;
};
/// @param tolerance  stop when max |u-dot| is below this [m/s^2] (at most 4 Newton steps)
FullOrderStatic solveStaticFullOrder(const FullOrderScene& scene, double t, double tolerance);

}  // namespace flextrack::validation
