#pragma once
/// @file
/// The flexible "frame" vehicle of scene files (docs/scene-format.md, vehicle.type = "frame"):
/// its parameters and its FE model (makeFrameVehicle, frame_vehicle.cpp).

#include <Eigen/Core>
#include <vector>

#include "flextrack/fe/fe_model.hpp"

namespace flextrack {

/// Parameters of the flexible "frame" vehicle (docs/scene-format.md, vehicle.type = "frame"):
/// a rectangular chassis of beam members whose four corners are the wheels (two on each of two
/// parallel rails), a central cross member carrying a vertical mast, an optional arm at the
/// mast top (along e or any vector, optionally on an elastic joint), and a payload mass and
/// inertia tensor at the arm (or mast) tip.
/// An elastic joint between the mast top and the arm's root (frame_payload.cpp): two nodes at the
/// same place joined by translational and rotational springs along and about the global axes.
struct FrameJoint {
  bool present = false;
  double translational = 0;                              ///< [N/m], each global axis
  Eigen::Vector3d rotational = Eigen::Vector3d::Zero();  ///< about the global x, y, z [N m/rad]
};

struct FrameVehicleSpec {
  Eigen::Vector3d left_front;    ///< wheel 0 position at s = 0 (on the left rail) [m]
  Eigen::Vector3d right_front;   ///< wheel 1 position at s = 0 (on the right rail) [m]
  Eigen::Vector3d direction;     ///< unit travel direction e
  Eigen::Vector3d up;            ///< unit mast direction (perpendicular to e)
  double wheelbase = 0;          ///< distance front to rear wheels along e [m]
  int elements_per_member = 2;   ///< beam elements per chassis member / mast / arm
  BeamSection chassis;           ///< side and cross members
  BeamSection mast;              ///< mast and arm
  double mast_height = 0;        ///< [m]
  double arm_length = 0;         ///< along e from the mast top, 0 = no arm [m]
  /// The arm from the mast top in global components, any direction [m]; zero: arm_length along
  /// e. Not both.
  Eigen::Vector3d arm = Eigen::Vector3d::Zero();
  FrameJoint arm_joint;          ///< the joint at the arm's root (needs an arm)
  double payload_mass = 0;       ///< [kg], at the arm tip (or mast top)
  double payload_inertia = 0;    ///< rotary inertia of the payload about each axis [kg m^2]
  /// The payload's inertia tensor about its centre in global axes, added to payload_inertia
  /// times the identity [kg m^2]: symmetric, positive semi-definite, its principal values
  /// obeying the triangle inequality of a rigid body (I1 <= I2 + I3).
  Eigen::Matrix3d payload_inertia_tensor = Eigen::Matrix3d::Zero();
  double wheel_mass = 0;         ///< concentrated mass at each wheel node [kg]
  MassKind mass = MassKind::Consistent;
};

/// Built frame vehicle: the FE model (3D, free-free) and its node indices.
struct FrameVehicle {
  FeModel model;
  std::vector<int> wheel_nodes;  ///< left-front, right-front, left-rear, right-rear
  int payload_node = -1;
  int mast_base_node = -1;
  int mast_top_node = -1;
  int arm_root_node = -1;  ///< the arm's first node: the mast top, or its own node with a joint
};

/// Build the frame vehicle. @throws std::invalid_argument on bad geometry or sections.
FrameVehicle makeFrameVehicle(const FrameVehicleSpec& spec);

}  // namespace flextrack
