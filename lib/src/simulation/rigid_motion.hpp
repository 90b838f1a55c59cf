#pragma once
// The rigid-body motion of a free structure and its elastic deformation apart (docs/theory.md,
// "Rigid and elastic motion of a free structure"): the rigid fit of the structure's
// displacement in the mass metric, its centre of mass and attitude, the centre of mass of both
// bodies, the modal amplitudes (output.rigid_body, output.modal_amplitudes), and the probe rows
// relative to the rigid fit (Probe::relative_to_rigid). Internal to simulate().

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flextrack/simulation/observers.hpp"
#include "simulation/run_setup.hpp"

namespace flextrack::detail {

/// The rigid fit of the structure's displacement phi_1 eta_1: the rigid field t + theta x X
/// (about the origin) nearest to it in the mass metric, [t; theta] = Fit eta_1 with
/// Fit = (R^T M_1 R)^-1 R^T M_1 phi_1 (R the rigid fields; planar: t_x, t_y, theta_z).
/// R^T M_1 R = P_r^T P_r from the rigid modes' rows P_r of phi_1^T M_1 R, which holds when the
/// kept rigid modes span every rigid field.
struct RigidFit {
  Eigen::MatrixXd fit;      ///< k x m1 (k = 6 in 3D: t_x, t_y, t_z, theta_x, theta_y, theta_z; 3 in 2D)
  Eigen::MatrixXd moment;   ///< dim x m1: r_c^T M_1 phi_1, the first mass moment along each axis
  double mass = 0;          ///< the structure's mass r^T M_1 r [kg]
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< its centre of mass at rest [m]
  int rigid = 0;            ///< the kept rigid modes: the first `rigid` entries of eta_1
};

/// @throws std::invalid_argument, the message starting with `what`, when the structure's kept
/// modes do not include a rigid mode per rigid field (a supported structure).
RigidFit rigidFit(const ReducedModel& model, const std::string& what);

/// Makes the displacement rows of probe `p` (named `name`) relative to the structure's rigid
/// fit: a structure DOF or rail point keeps the flexible modes only; a vehicle DOF subtracts
/// the rigid field at its travelling position X + s e (the rows r1 and r1_s).
/// @throws std::invalid_argument for a section force, a vehicle velocity or acceleration, or a
/// structure without its rigid modes.
void makeRelativeToRigid(const ReducedModel& model, const Probe& p, const std::string& name, ProbeRows& r);

/// output.rigid_body: cm_x.. [m] (the structure's centre of mass), theta_x.. [rad] (its rigid
/// fit's rotation), cm_total_x.. [m] (the displacement of the centre of mass of both bodies,
/// the travel included, since the run's start);
/// output.modal_amplitudes: eta1_K [kg^1/2 m], the structure's modal coordinates (the rigid
/// modes first), and eta2_K for the vehicle's kept internal modes.
class RigidMotionColumns final : public RunObserver {
 public:
  RigidMotionColumns(const ReducedModel& model, const RunSpec& run);
  void addColumns(const ReducedModel& model, const RunSpec& run, std::vector<std::string>& columns) override;
  void start(const RunState& x) override;
  void fill(const RunState& x, Eigen::Ref<Eigen::VectorXd> own) override;
  bool readsWheelState() const override { return rigid_body_; }  // the vehicle's share: rec.q2b

 private:
  void totalMoment(const RunState& x, Eigen::Ref<Eigen::VectorXd> out) const;
  const ReducedModel& model_;
  bool rigid_body_, modal_;
  RigidFit fit_;
  Eigen::MatrixXd total_c_, total_n_;  // dim x n_c, dim x m2: r_c^T M_2 phi~_2, r_c^T M_2 phi_2n
  double total_mass_ = 0;
  Eigen::VectorXd total0_;  // dim: the first mass moment of both bodies at the start
};

}  // namespace flextrack::detail
