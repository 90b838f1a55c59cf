#pragma once
/// @file
/// A probe: one quantity of a run sampled at every output time (a structure or vehicle DOF, a
/// rail point, a section force), what simulate() samples (simulation.hpp) and what the static
/// response and the section forces are computed for (static_response.hpp, section_forces.hpp).

#include <Eigen/Core>
#include <string>

#include "flextrack/fe/fe_model.hpp"
#include "flextrack/algorithm/acceleration_cutoff.hpp"

namespace flextrack {

/// A quantity sampled at every output time.
struct Probe {
  enum class Kind { StructureDof, VehicleDof, RailPoint };
  /// What is sampled: the displacement, or its first or second time derivative. Structure DOFs
  /// and rail points: absolute (the structure's reference is fixed). Vehicle DOFs: the
  /// displacement relative to the rigid travel, but the velocity and acceleration absolute, as
  /// a passenger feels them (the travel's s' and s'' included along the track; gravity not).
  /// Section forces of the structure (section_forces.hpp, by mode acceleration): at a rail
  /// point or a structure node, the bending moment [N m] (sagging positive) and the shear force
  /// [N] of the cut normal to the rail there, `component` the direction of the shear force and
  /// of the bending plane; Reaction: the force [N] (moment [N m]) of the support of `node` on
  /// the structure along its fixed `component`.
  enum class Quantity { Displacement, Velocity, Acceleration, BendingMoment, ShearForce, Reaction };
  /// true for BendingMoment, ShearForce and Reaction.
  bool sectionForce() const { return quantity >= Quantity::BendingMoment; }
  Kind kind = Kind::StructureDof;
  int node = 0;          ///< StructureDof / VehicleDof: node index of that body
  int component = Uy;    ///< Component
  int rail = 0;          ///< RailPoint: rail index
  double position = 0;   ///< RailPoint: rail coordinate sigma [m]
  std::string label;     ///< column name stem (e.g. "midspan_uy"); units are appended:
                         ///< [m] [m/s] [m/s^2] (translations), [rad] [rad/s] [rad/s^2] (rotations)
  /// Last, so that positional initialisers Probe{kind, node, component, rail, position, label} stay valid.
  Quantity quantity = Quantity::Displacement;
  /// Acceleration of the structure only: the modes summed (acceleration_cutoff.hpp).
  AccelerationCutoff acceleration_cutoff;
  /// VehicleDof translations: the point at `arm` [m] from the node on the node's rigid body,
  /// whose translation is u + theta x arm (small rotations theta, the node's rotational DOFs;
  /// e.g. a car body's acceleration above a bogie). Zero: the node itself.
  Eigen::Vector3d arm = Eigen::Vector3d::Zero();
  /// Relative to the free structure's rigid motion (rigid_motion.hpp, docs/theory.md "Rigid
  /// and elastic motion of a free structure"): a structure DOF or rail point gives its elastic
  /// part (the flexible modes' sum, the rigid fit removed); a vehicle displacement is taken from
  /// the structure's rigid field at the vehicle point instead of the rigid travel alone.
  bool relative_to_rigid = false;
};

}  // namespace flextrack
