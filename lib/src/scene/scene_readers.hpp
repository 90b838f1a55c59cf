#pragma once
// Readers of the scene file's sections (structure, rails, damping, time functions, motion
// helpers) used by parseScene's section readers (scene_context.hpp), grouped below by the file
// that implements them. Internal to the library: not installed.

#include <nlohmann/json.hpp>

#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flextrack/track/contact.hpp"
#include "flextrack/fe/fe_model.hpp"
#include "flextrack/track/irregularity.hpp"
#include "flextrack/reduction/mode_kinds.hpp"
#include "flextrack/track/motion.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "common/json_value.hpp"
#include "common/text_detail.hpp"

namespace flextrack {
struct Scene;
}  // namespace flextrack

namespace flextrack::detail {

inline constexpr double kPi = 3.14159265358979323846;
/// Moving force (vehicle inertia dropped): the wheel masses are this fraction of their weight
/// mass, small enough to be invisible in the results (relative 1e-9) and large enough to keep
/// the body-2 mass matrix positive definite.
inline constexpr double kMovingForceMassFraction = 1e-9;

inline const std::vector<std::string> kComponentNames{"Ux", "Uy", "Uz", "Rx", "Ry", "Rz"};

struct StructureInfo {
  std::string type;
  double total_mass = 0;  // rho l of the unsupported structure [kg]
  std::string mass_source;  // how total_mass was found (SceneScales::structure_mass_source)
  int bays = 0;           // trusses
  /// Models from FE codes (nastran_dmig, abaqus_matrix, ansys_hbmat): the FE code's label of each node
  /// (ascending); the scene names nodes by these labels. Empty for the other types.
  std::vector<long long> node_labels;
  std::string labels_file;  // the file the labels come from, for messages
  /// The lowest modes the mechanism check solved (checkRigidBodyModes), for the build to reuse
  /// (ModelSpec::structure_solved); null when the check did not run.
  std::shared_ptr<const SolvedModes> solved;
};

struct RailGeometry {
  std::vector<int> nodes;  // chain of body-1 nodes in travel order
  Eigen::Vector3d origin, direction;
  double length = 0;
  std::optional<double> approach, exit;  // given, else automatic
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // contact offset (Rail::offset), from readRailOffsets
};

/// Rethrow a library std::invalid_argument as an InputError at `where`.
template <class F>
auto wrap(const JsonValue& where, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    where.failMessage(e.what());
  }
}

inline std::string fmt(double x) { return num(x, 12); }

// ---- common readers (scene_readers.cpp)

/// Component name -> Component, valid in `dim`.
int readComponent(const JsonValue& v, int dim);

BeamSection readSection(const JsonValue& v, int dim, bool bending_optional);

MassKind readMassKind(const JsonValue& o);

/// Total translational mass of a model over its free DOFs: r^T M r with r the unit rigid
/// translation along an axis (1 on that axis's DOFs), the largest over the axes (a model
/// with every translation DOF gives the same value along each; one without Ux DOFs, a
/// bending-only beam, gives it along y). `axis` (optional) receives that axis (0, 1, 2).
double totalMass(const FeModel& m, int* axis = nullptr);

std::string resolvePath(const std::string& scene_path, const JsonValue& v);

/// `structure`: a structure, whose eigen-solve tests K (readFeModel's factorise_stiffness =
/// false); a vehicle's K is factorised by the reader.
FeModel readMatrixMarketBody(const std::string& scene_path, const JsonValue& o, bool structure);

/// A `damping` object. `structure`: the object may also say `"rigid_body_modes": true` (damp
/// the structure's rigid-body modes too, as against an inertial ground; default false).
/// `type`: the body's structure.type or vehicle.type, for the message when `"matrix": true`
/// asks for a damping matrix the body does not have.
DampingSpec readDamping(const JsonValue& v, const FeModel& body, int modes, bool structure, const std::string& type);

std::function<double(double)> readTimeFunction(const JsonValue& v);

int readModes(const JsonValue& o, const std::string& key, int fallback, int available,
              const std::string& what);

/// structure.modes: an integer (the lowest m1 modes), or {"count": N, "kind": K or [K, ...]}
/// (the rigid modes and the lowest N flexible modes of kinds K, mode_kinds.hpp). Fills
/// spec.structure_modes and spec.structure_mode_kinds.
void readStructureModes(const JsonValue& structure, ModelSpec& spec);

/// vehicle.axle_loads = {"kN": [F...]} or {"N": [F...]}, one load per wheel: the wheel masses
/// F / g [kg] (g = |loads.gravity|, which must be given).
std::vector<double> readAxleLoadMasses(const JsonValue& v, int count, double g);

/// A speed: a number [m/s], {"m/s": v} or {"km/h": v} (v 1000 / 3600 m/s, one rounding from
/// an integral km/h, so {"km/h": 360} is exactly 100 m/s). Returns m/s.
/// @throws InputError naming the key and the value for another unit or a non-number
double readSpeed(const JsonValue& v);

/// First flexible frequency of the structure [rad/s].
double firstFlexibleOmega(const FeModel& m, const JsonValue& where);

// ---- the structure body (structure_body.cpp)

/// The number of rigid-body (zero-frequency) modes must match the supports: `rigid_body_modes`
/// when given, else 0 for a structure with `supports` or a beam with supported ends. A
/// mismatch is a mechanism (a missing support, a node held by nothing) or a support where none
/// was meant. Free structures without the key are not checked.
std::shared_ptr<const SolvedModes> checkRigidBodyModes(const FeModel& m, const JsonValue& o, const std::string& type);

FeModel readStructure(const std::string& scene_path, const JsonValue& o, StructureInfo& info);

// ---- rails (rail_paths.cpp)

/// Element chain -> node chain, checking connectivity.
std::vector<int> chainNodes(const FeModel& m, const std::vector<int>& elements, const JsonValue& where);

/// The element joining two nodes (preferring Beam elements), or -1.
int elementBetween(const FeModel& m, int a, int b);

std::vector<int> elementsOfPath(const FeModel& m, const std::vector<int>& path, const JsonValue& where);

std::vector<Rail> readRails(const std::optional<JsonValue>& rails_v, const JsonValue& root,
                            FeModel& m, StructureInfo& info,
                            std::vector<RailGeometry>& geo);

// ---- models from FE codes (scene_import.cpp)

/// readGravityLoad from the Matrix Market file named by `v` (a path relative to the scene),
/// its errors naming the scene field too.
void readGravityLoadFile(FeModel& m, const std::string& scene_path, const JsonValue& v);

/// "nastran_dmig", "abaqus_matrix" or "ansys_hbmat".
bool isImportedType(const std::string& type);

/// The type's own keys of the structure object.
std::vector<std::string> importedKeys(const std::string& type);

/// The structure of an imported type (docs/scene-format.md); fills info.node_labels.
FeModel readImportedStructure(const std::string& scene_path, const JsonValue& o, StructureInfo& info);

/// A structure node named in the scene: an index, or for imported models the FE code's label.
int structureNode(const JsonValue& v, const FeModel& m, const StructureInfo& info);

/// How messages name structure node `node`: its index, or "label L" for imported models.
std::string structureNodeName(int node, const StructureInfo& info);

/// Rails on an imported model: the node chain `path` (indices) gets Beam elements between
/// consecutive nodes (the imported model has none). Without `beam`, each node must carry the
/// rotations a rail needs; with it, the rail's own frame elements of that section are added
/// (addRailBeams) and their mass to info.total_mass (unless rho_l is given). Returns the
/// elements.
std::vector<int> importedRailElements(FeModel& m, const std::vector<int>& path, StructureInfo& info,
                                      const std::optional<BeamSection>& beam, const JsonValue& where);

// ---- rail beams on imported models (scene_rail_beams.cpp)

/// Frame elements of `section` (consistent mass) between consecutive nodes of `path`, added
/// to K and M (scene_rail_beams.cpp). A node without any rotational DOF gets the rotations of the
/// model's dim as new DOFs (appended); rigid_load gains each element's consistent load (its
/// mass times the unit translations of both nodes, fixed DOFs included). Returns the added
/// mass [kg]; `elements` receives the rail's elements.
double addRailBeams(FeModel& m, const std::vector<int>& path, const BeamSection& section, std::vector<int>& elements);

// ---- rail offsets (scene_rail_offset.cpp)

/// rails[r].offset = {"normal": h, "lateral": e} [m] (scene_rail_offset.cpp): the running line of
/// each rail in the track frame of `gravity` and `up` (mode_kinds.hpp, trackFrame), into
/// rails[r].offset and geo[r].offset as a global vector. Needs gravity and the track's up
/// (ModelSpec::track_up), so it runs after loads.gravity and the track normal are read.
void readRailOffsets(const JsonValue& root, const FeModel& structure, const Eigen::Vector3d& gravity,
                     const Eigen::Vector3d& up, std::vector<Rail>& rails, std::vector<RailGeometry>& geo);

// ---- wheels and their constraints (scene_wheel_constraints.cpp)

/// One wheel's "constrain" list (component names "along", "normal", "lateral" of the track
/// frame, or "Ux", "Uy", "Uz") -> Wheel::constrained (scene_wheel_constraints.cpp).
std::array<bool, 3> readWheelConstraint(const JsonValue& v, int dim, const TrackFrame& frame);

/// The vehicle's "constrain": one list for every wheel, or one list (or null: all) per wheel;
/// checked by checkWheelConstraints. @throws InputError naming the file, key and value.
std::vector<std::array<bool, 3>> readWheelConstraints(const JsonValue& v, int count, int dim,
                                                      const Eigen::Vector3d& travel, const Eigen::Vector3d& gravity,
                                                      const Eigen::Vector3d& up);

/// A free component must be along or across the travel (else item(k) fails), and some wheel
/// must be constrained along the travel (else `where` fails: s(t) would not be prescribed).
void checkWheelConstraints(const JsonValue& where, const std::vector<std::array<bool, 3>>& constrained, int dim,
                           const Eigen::Vector3d& travel, const std::function<JsonValue(int)>& item);

/// The matrix_market vehicle's "wheels": [{"node", "rail", "constrain"}], checked as above.
std::vector<Wheel> readVehicleWheels(const JsonValue& wv, int vehicle_nodes, int rails, int dim,
                                     const Eigen::Vector3d& travel, const Eigen::Vector3d& gravity,
                                     const Eigen::Vector3d& up);

/// A rigid wheel set (makeWheelSet) whose wheels leave components free: join each free
/// component to the same component of the wheels that constrain it (its constraint mode is
/// then their mean motion, a rigid translation; the stiffness does not enter).
void linkFreeWheels(FeModel& wheel_set, const std::vector<Wheel>& wheels);

// ---- integrator (scene_integrator.cpp)

/// The keys an `integrator` object may hold with `"type": type` (scene_integrator.cpp): the
/// common ones (type, dt, steps, velocity_jumps) and that method's parameters; type "" gives
/// the keys of every method.
std::vector<std::string> integratorKeys(const std::string& type);

/// The `integrator` object into run.integrator and run.velocity_jumps; span = time.end -
/// time.start [s] (for `steps`). A key of another method than the chosen one is an error
/// naming the key and the methods that read it.
void readIntegrator(const JsonValue& integrator, double span, RunSpec& run);
/// A scene with integrator.type "modal_exact" whose assumptions fail (a vehicle with inertia, a
/// motion other than constant speed, a track irregularity, time-varying nodal loads): @throws
/// InputError naming integrator.type and why. Nothing for the other integrators.
void checkModalExact(const JsonValue& root, const Scene& scene);

// ---- track irregularity (scene_irregularity.cpp)

/// The "track" object: its "irregularity" (scene_irregularity.cpp), or null. sigma_lo/hi: per
/// rail, the rail coordinates the wheels visit during the run (tables must cover them; PSD
/// profiles are generated over them). @throws InputError naming the file, key and value.
std::shared_ptr<const TrackIrregularity> readTrackIrregularity(const std::string& scene_path, const JsonValue& track,
                                                               int dim, const std::vector<double>& sigma_lo,
                                                               const std::vector<double>& sigma_hi);

// ---- motion (read_motion.cpp)

/// s(t) range over [t0, t1] (sampled; motions are smooth between breakpoints).
void motionRange(const MotionProfile& mp, double t0, double t1, double& s_min, double& s_max);

// ---- time.end "exit" (scene_exit.cpp)

/// time.end "exit": the first time every wheel has passed the end of its rail, or, for a
/// motion running backwards at t0 (s' < 0), the start of its rail (scene_exit.cpp).
/// @throws InputError at `travel_v` (the field that sets the direction, when known) or
///   `end_v` when a backward motion starts with every wheel at or before its rail, at `end_v`
///   when the motion never takes a wheel off the structure.
double exitTime(const MotionProfile& motion, double t0, const std::vector<Wheel>& wheels,
                const std::vector<double>& offsets, const std::vector<RailGeometry>& geo,
                const JsonValue& end_v, const std::optional<JsonValue>& travel_v);

}  // namespace flextrack::detail
