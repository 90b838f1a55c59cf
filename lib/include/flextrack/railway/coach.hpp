#pragma once
/// @file
/// Rail vehicles as FE vehicles: the planar coach of the vehicle-bridge literature (car body
/// bounce and pitch, two bogies bounce and pitch, four wheelsets on the rail: ten DOFs) and
/// trains of them, conventional (two bogies per coach, car bodies coupled at their ends) or
/// articulated (a bogie shared by neighbouring car bodies). docs/theory.md, "Rail vehicles";
/// docs/scene-format.md, vehicle type "rail_vehicle".

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "flextrack/fe/fe_model.hpp"

namespace flextrack {

/// One coach: masses, suspension and geometry (SI units).
struct CoachSpec {
  double car_body_mass = 0;           ///< [kg]
  double car_body_pitch_inertia = 0;  ///< about the transverse axis through its centre [kg m^2]
  double bogie_mass = 0;              ///< [kg]
  double bogie_pitch_inertia = 0;     ///< [kg m^2]
  double wheelset_mass = 0;           ///< [kg]
  double primary_stiffness = 0;       ///< per wheelset, bogie to wheelset [N/m]
  double primary_damping = 0;         ///< per wheelset [N s/m]
  double secondary_stiffness = 0;     ///< per bogie (per car-body end), car body to bogie [N/m]
  double secondary_damping = 0;       ///< [N s/m]
  double bogie_distance = 0;          ///< 2a, between the bogie centres [m]
  double axle_distance = 0;           ///< 2b, between the axles of a bogie [m]
  double length = 0;                  ///< car-body length over its ends (couplings of a conventional train) [m]
  // Spatial coaches only (makeRailVehicle3d): the rolls and the lateral spring positions.
  double car_body_roll_inertia = 0;   ///< about the travel direction through its centre [kg m^2]
  double bogie_roll_inertia = 0;      ///< [kg m^2]
  /// Lateral half-distance of the two secondary springs of a bogie from the centre line [m];
  /// 0: the half gauge (above the rails).
  double secondary_half_spacing = 0;
};

/// A train of coaches, front to rear.
struct TrainSpec {
  std::vector<CoachSpec> coaches;
  /// false: two bogies per coach, coach k + 1 starts where coach k ends (lengths).
  /// true: car body k rests on bogies k and k + 1 (its rear pivot is the next one's front).
  bool articulated = false;
  /// Vertical spring-damper between neighbouring car bodies: at their touching ends
  /// (conventional) or at the shared pivot (articulated). 0: uncoupled.
  double coupling_stiffness = 0, coupling_damping = 0;  ///< [N/m], [N s/m]
  /// Per wheel, a linearised Hertz spring between the wheelset mass and its contact point
  /// [N/m]; 0 (the default) makes the wheelset the contact point (rigid contact).
  double contact_stiffness = 0;
  /// Per wheel (in RailVehicle::contact_nodes order), contact stiffnesses that replace
  /// contact_stiffness (withHertzContact fills them from the static loads), one per wheel;
  /// empty: none.
  std::vector<double> wheel_contact_stiffness;
  double offset = 0;  ///< rail coordinate of the first car body's centre at s = 0 [m]
};

/// A car body's node and the rail-coordinate lever arms of its bogie pivots.
struct CarBody {
  int node = -1;
  double front_pivot = 0, rear_pivot = 0;  ///< +a and -a [m]
};

/// The built vehicle: the FE model and where its parts are.
struct RailVehicle {
  FeModel model;
  /// Named parts ("car_body", "bogie_1", "wheelset_1", ...; a train numbers the car bodies
  /// "car_body_1" .. too) and their nodes.
  std::vector<std::pair<std::string, int>> parts;
  std::vector<CarBody> car_bodies;  ///< front to rear
  std::vector<int> contact_nodes;   ///< one per wheelset, front to rear (the wheels)
  std::vector<double> contact_offsets;  ///< their rail coordinates at s = 0 [m]
  /// Per contact node: 0 on the left rail (planar: the one rail), 1 on the right (spatial).
  std::vector<int> contact_sides;
};

/// Build a train (or one coach) on a straight rail through `origin` (the running line at rail
/// coordinate 0) along the unit `direction` e, with `up` the unit vertical n. Every node lies on
/// the running line (the planar model has no heights: no longitudinal DOF couples to them).
/// Car bodies and bogies have the translation along n and the rotation about e x n; the
/// wheels (contact points) every translation of `dim`; with contact springs the wheelset is a
/// separate node with the translation along n. Masses: the wheelset mass on each translation
/// of its node. Springs: secondary from each car-body end (+-a) to its bogie's centre, primary
/// from each axle position (+-b) of a bogie to its wheelset, the contact spring from the
/// wheelset to its contact point, couplings between car bodies.
/// @throws std::invalid_argument naming the coach and the field on a non-positive mass,
///   inertia, stiffness or distance, a negative damping, axle_distance >= bogie_distance
///   (conventional), a length shorter than bogie_distance + axle_distance where a coupling
///   needs it, a wheel_contact_stiffness list that is not one entry per wheel, n and e not
///   perpendicular unit vectors along coordinate axes, or dim != 2.
RailVehicle makeRailVehicle(const TrainSpec& train, int dim, const Eigen::Vector3d& origin,
                            const Eigen::Vector3d& direction, const Eigen::Vector3d& up);

/// The spatial train (dim 3) on two parallel straight rails: `left` and `right` are the points
/// of their running lines at rail coordinate 0 (facing the travel e with the vertical n up, the
/// right rail lies at +h l, l = e x n, the left one at -h l from the centre line; h the half
/// gauge). Car bodies and bogies are nodes on the centre line with bounce, pitch and roll (about
/// e); each suspension element of the planar coach is two springs of half its stiffness and
/// damping, one per side: the secondary at -+ secondary_half_spacing (0: h), the primary above
/// the wheels (-+ h). With rigid contact a wheelset is two wheel nodes (left, right) with every
/// translation and m_w / 2 each (its roll inertia m_w h^2 / 2); with contact springs it is a node
/// with bounce and roll (m_w, m_w h^2 / 2) on two massless contact nodes. Wheels are numbered
/// front to rear, left before right (RailVehicle::contact_sides).
/// @throws std::invalid_argument as makeRailVehicle, and on a non-positive roll inertia, rails
///   not side by side across the travel (their points at rail coordinate 0 differ along e or
///   n), the left rail not on the -l side, or e, n, l not along coordinate axes.
RailVehicle makeRailVehicle3d(const TrainSpec& train, const Eigen::Vector3d& left, const Eigen::Vector3d& right,
                              const Eigen::Vector3d& direction, const Eigen::Vector3d& up);

/// The static load Q0 of each wheel [N], along gravity (> 0 in compression): the vehicle's
/// weight (g on every translation, M g) carried to its contact points held fixed, F_c - K_cn
/// K_nn^-1 F_n projected on g / |g|. Its sum is the total weight.
/// @throws std::invalid_argument if g is zero or K_nn is singular.
std::vector<double> staticWheelLoads(const RailVehicle& vehicle, const Eigen::Vector3d& g);

}  // namespace flextrack
