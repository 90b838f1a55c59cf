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
/// parallel rails), a central cross member carrying a vertical mast, an optional horizontal
/// arm at the mast top, and a payload mass at the arm (or mast) tip.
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
  double payload_mass = 0;       ///< [kg], at the arm tip (or mast top)
  double payload_inertia = 0;    ///< rotary inertia of the payload about each axis [kg m^2]
  double wheel_mass = 0;         ///< concentrated mass at each wheel node [kg]
  MassKind mass = MassKind::Consistent;
};

/// Built frame vehicle: the FE model (3D, free-free) and its node indices.
struct FrameVehicle {
  FeModel model;
  std::vector<int> wheel_nodes;  ///< left-front, right-front, left-rear, right-rear
  int payload_node = -1;
  int mast_base_node = -1;
};

/// Build the frame vehicle. @throws std::invalid_argument on bad geometry or sections.
FrameVehicle makeFrameVehicle(const FrameVehicleSpec& spec);

}  // namespace flextrack
