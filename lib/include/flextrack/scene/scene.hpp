#pragma once
/// @file
/// Scene files: one JSON document that defines a whole run (structure, vehicle, rails, motion,
/// loads, initial state, integrator, time span, outputs). The format is documented key by key
/// in docs/scene-format.md. The reader is strict: unknown keys (with the nearest valid key as
/// a suggestion), missing or wrongly typed fields, non-positive lengths, masses, stiffnesses or
/// steps, non-finite numbers, an end time before the start and more modes than DOFs are all
/// errors that name the file, the JSON path and the offending value.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flextrack/common/errors.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/frame_vehicle.hpp"
#include "flextrack/scene/structure_cache.hpp"
#include "flextrack/simulation/deck_envelope.hpp"
#include "flextrack/simulation/simulation.hpp"

namespace flextrack {

/// Reference scales of a scene, for the nondimensional parameters of the paper (Sec. V):
///   tau = v t / l (Eq. 79), alpha = pi v / (omega_1 l) (Eq. 82; docs/theory.md, "Corrections to the paper"),
///   mu = m / (rho l) (Eq. 83), gamma = b / l (Eq. 81).
/// Quantities that a scene does not determine are 0 (omega_1 is only computed when the scene
/// is given in nondimensional form; the CLI fills it from the reduced model otherwise).
struct SceneScales {
  double length = 0;           ///< l: length of rail 0 [m]
  double structure_mass = 0;   ///< rho l: total mass of the unsupported structure [kg]
  /// How rho l was found, for reports: "mass per length x length" (beam), "r^T M r along y"
  /// (the mass of a unit rigid translation of the unsupported structure, the largest over the
  /// axes: a model without Ux DOFs takes it from Uy), or "structure.rho_l" (given).
  std::string structure_mass_source;
  double omega1 = 0;           ///< first flexible structure frequency [rad/s] (0 = not computed)
  /// v [m/s], the speed of tau = v t / l: the constant speed, v0 of a constant acceleration,
  /// v_max of a trapezoidal motion, the mean speed of a table (end minus start position over
  /// the table's time span); signed as the motion (negative backwards)
  double speed = 0;
  double vehicle_mass = 0;     ///< m: total vehicle mass [kg] (weight mass for moving forces)
  double wheel_spacing = 0;    ///< b: largest minus smallest wheel offset [m]
  bool nondimensional = false; ///< the scene gave alpha, mu, gamma instead of SI values
  double alpha = 0, mu = 0, gamma = 0;  ///< as given (nondimensional) or derived (else 0)
};

/// A scene read from a file: the reduced-model spec, the run spec and what the CLI reports.
struct Scene {
  std::string path;             ///< the scene file as given
  ModelSpec model;              ///< body 1, body 2, rails, wheels, loads (supports applied)
  RunSpec run;                  ///< motion, integrator, initial state, time span, probes
  /// output.envelope: the envelope along the deck (DeckEnvelope) that `flextrack run` and a
  /// sweep case keep besides the history; empty when the scene asks for none.
  std::optional<DeckEnvelopeSpec> envelope;
  /// output.window: the summary's peak and RMS of every column from this time on [s] (the
  /// vehicle's stop or a given time, plus "after"); none without the key.
  std::optional<double> window_from;
  SceneScales scales;
  std::string structure_type;   ///< "beam", "planar_truss", "box_truss", "matrix_market", "nastran_dmig", "abaqus_matrix"
  std::string vehicle_type;     ///< "point_mass", "wheels", "frame", "matrix_market", "rail_vehicle"
  /// Static weight carried by each wheel [N] along the gravity direction, when the vehicle is
  /// a set of rigid wheel masses (point_mass, wheels) or a rail vehicle (its static wheel loads
  /// Q0, staticWheelLoads); empty otherwise. Used for the static
  /// deflection ratio.
  std::vector<double> wheel_weights;
  /// output.determinant_length: L_Phi [m] of EN 1991-2 6.4.5.3 for the summary's Phi_2 and
  /// Phi_3 beside the dynamic factors (0: not given).
  double determinant_length = 0;
  /// Rail vehicle: the labels of the car-body vertical acceleration probes at the bogie pivots
  /// ("comfort_car_body_1_front", ...), added to run.probes after the scene's own; what the
  /// passenger-comfort check of the report reads. Empty for other vehicles.
  std::vector<std::string> comfort_probes;
  /// How the wheel loads were given, for messages on loads in the wrong unit: e.g.
  /// "vehicle.axle_loads in \"kN\"", "vehicle.masses [kg] under loads.gravity"; "" for a
  /// flexible vehicle (its loads are its mass matrix under gravity).
  std::string wheel_loads_source;
  bool moving_force = false;    ///< wheel inertia dropped, weights kept as nodal loads
  bool end_at_exit = false;     ///< time.end was "exit"
  /// Plausibility warnings on a scene that reads (docs/scene-format.md, "Warnings"): nothing
  /// loads the structure, a vehicle that starts partly on it, one that never reaches it, rho l = 0.
  /// The run is still made; the CLI prints each on stderr and puts it in the summary's notes.
  std::vector<std::string> notes;
};

/// Read and validate a scene file. Relative file paths inside it (Matrix Market matrices) are
/// resolved against the scene file's directory.
/// @throws InputError naming the file, the JSON path and the offending value (bad content,
///   unknown keys, malformed JSON with line and column); std::runtime_error if unreadable.
Scene loadScene(const std::string& path);

/// Parse a scene from text (tests); `path` names it in messages and is the base for relative
/// file paths. @throws as loadScene.
Scene parseScene(const std::string& text, const std::string& path);

/// parseScene that takes the structure from `cache` when an earlier scene read the same one
/// (nullptr: no cache). The scene is the one parseScene(text, path) gives.
Scene parseScene(const std::string& text, const std::string& path, StructureCache* cache);

// The text helpers of the readers' messages (defined in the library's common/suggest.cpp).

/// Convert a byte offset (0-based) of `text` into 1-based line and column.
void lineColumn(const std::string& text, std::size_t offset, int& line, int& column);

/// Levenshtein edit distance between two strings.
int editDistance(const std::string& a, const std::string& b);

/// The candidate nearest to `word` by edit distance, or "" if none is close (distance more
/// than max(2, |word| / 3)).
std::string nearestKey(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace flextrack
