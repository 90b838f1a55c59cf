#pragma once
// The state parseScene's section readers share (scene.cpp): the scene being filled, the
// document, and what one section finds for the later ones (the structure's dim and mass, the
// rails' geometry, the nondimensional parameters, the wheels' offsets, the time span).
// Internal to the library: not installed.
//
// Reading order (later sections need earlier ones): structure, rails, loads.gravity,
// nondimensional (omega_1 of the structure), vehicle, loads.nodal, motion, time, integrator,
// contact, initial, output, the rigid approach/exit lengths (they depend on the motion and the
// time span), track, scales.

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/json_value.hpp"
#include "flextrack/railway/coach.hpp"
#include "flextrack/scene/scene.hpp"
#include "scene/scene_readers.hpp"

namespace flextrack::detail {

/// The "nondimensional" object and the parameters it gives (read_nondimensional.cpp).
struct NondimensionalInput {
  std::optional<JsonValue> v;  ///< the object, when given
  std::optional<double> alpha, mu, gamma, load_mu;
};

struct SceneContext {
  SceneContext(Scene& s, const JsonValue& r, StructureCache* c) : scene(s), root(r), path(s.path), cache(c) {}

  Scene& scene;
  const JsonValue& root;
  const std::string& path;  ///< the scene file, for messages and relative file paths
  StructureCache* cache;    ///< may be nullptr

  std::optional<JsonValue> structure;  ///< root.structure (read_structure.cpp)
  StructureInfo sinfo;
  int dim = 0;                         ///< the structure's dim
  std::vector<RailGeometry> geo;       ///< per rail (read_rails.cpp)
  Eigen::Vector3d e = Eigen::Vector3d::Zero();  ///< the travel direction of rail 0
  std::optional<JsonValue> loads;      ///< root.loads, when given (read_loads.cpp)
  NondimensionalInput nd;
  std::vector<double> weight_mass;     ///< per wheel, rigid-wheel vehicles only
  std::map<std::string, int> vehicle_node_names;  ///< frame vehicle: "payload", "mast_base", ...
  std::vector<CarBody> car_bodies;     ///< rail vehicle: its car bodies (comfort probes)
  std::vector<double> offsets;         ///< per wheel: its rail coordinate at s = 0 [m]
  /// The field that sets the direction of travel, for messages about a backward motion.
  std::optional<JsonValue> travel_v;
  std::string travel_field = "motion";
  std::string speed_field = "nondimensional.alpha";  ///< the field(s) that set the speed
  double span = 0;                     ///< time.end - time.start [s]
  double s_lo = 0, s_hi = 0;           ///< the range of s(t) over the run (read_rails.cpp)

  /// A rail index in [0, rails).
  int railIndex(const JsonValue& v) const { return v.index(static_cast<int>(geo.size()), "a rail"); }
  /// The point of rail `rail`'s running line `offset` along it from its origin.
  Eigen::Vector3d onRail(int rail, double offset) const {
    return geo[rail].origin + geo[rail].offset + offset * geo[rail].direction;
  }
  /// A node of body 1 or 2: an index, or (frame vehicle) a name such as "payload".
  int nodeIndex(const JsonValue& v, int body) const;
};

// ---- read_structure.cpp
/// structure: the FE model (through the cache), its modes and damping; fills dim and sinfo.
void readStructureSection(SceneContext& cx);

// ---- read_rails.cpp
/// rails: the rails on the structure and their geometry (geo, e, the scales' length and mass).
void readRailsSection(SceneContext& cx);
/// The rigid approach and exit track of each rail: as given, else long enough for the whole
/// motion (fills s_lo, s_hi). @throws InputError when a given length is too short.
void readApproachAndExit(SceneContext& cx);

// ---- read_loads.cpp
/// loads.gravity and loads.gravity_on_structure, then the rails' offsets (the track frame
/// needs gravity).
void readGravity(SceneContext& cx);
/// The track normal's up (scene_track_normal.cpp): track.normal, else the frame vehicle's up,
/// into ModelSpec::track_up, with the warnings where it and gravity disagree. After the rails
/// and gravity, before the rail offsets.
void readTrackNormal(SceneContext& cx);
/// loads.nodal (after the vehicle: a load may name a vehicle node).
void readNodalLoads(SceneContext& cx);

// ---- read_nondimensional.cpp
/// nondimensional: alpha, mu, gamma, load_mu, and omega_1 of the structure when alpha is given.
void readNondimensional(SceneContext& cx);

// ---- read_vehicle.cpp
/// vehicle: the body-2 model, its wheels, modes and damping; fills offsets and the scales'
/// vehicle mass and wheel spacing.
void readVehicleSection(SceneContext& cx);

// ---- read_train.cpp
/// vehicle.type "train": one wheel per axle (weight mass load / |g|, offset vehicle.offset
/// minus the axle's position, rail vehicle.rail); inertia true for "model": "masses".
void readTrainWheels(SceneContext& cx, const JsonValue& ve, std::vector<double>& masses, std::vector<double>& offsets,
                     std::vector<int>& rails, bool& inertia);
// ---- read_rail_vehicle.cpp
/// vehicle.type "rail_vehicle" (`ve`): the coach or train, its wheels on one rail, its
/// suspension damping matrix, the static wheel loads (weight_mass), the named parts.
void readRailVehicleSection(SceneContext& cx, const JsonValue& ve);

// ---- read_motion.cpp
/// motion (or nondimensional.alpha): the motion profile and the speed of tau.
void readMotionSection(SceneContext& cx);

// ---- read_time.cpp
/// time: the time span (an end time or "exit"); fills span.
void readTimeSection(SceneContext& cx);

// ---- read_contact.cpp
/// contact: the lift-off policy.
void readContactSection(SceneContext& cx);

// ---- read_initial.cpp
/// initial: rest, static or a structure mode.
void readInitialSection(SceneContext& cx);

// ---- read_output.cpp
/// output: sampling, the optional columns and the probes.
void readOutputSection(SceneContext& cx);

// ---- read_track.cpp
/// track: the irregularity over the rail coordinates each rail's wheels visit during the run.
void readTrackSection(SceneContext& cx);

}  // namespace flextrack::detail
