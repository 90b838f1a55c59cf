#pragma once
// Plausibility checks of a scene that reads (Scene::notes, docs/scene-format.md "Warnings"),
// made by parseScene once the whole scene is known (addSceneNotes: scene_notes.cpp; speedNote and
// unitsNote: report/plausibility_units.cpp). Internal to the library: not installed.

#include <string>
#include <vector>

#include "flextrack/scene/scene.hpp"

namespace flextrack::detail {

/// What the checks need besides the Scene: the wheels' offsets (rail coordinate at s = 0),
/// the rail lengths, and the scene text of the field that sets the direction of travel, for
/// the messages (e.g. "motion.speed = -10 m/s").
struct SceneCheckInput {
  std::vector<double> offsets;       ///< per wheel [m]
  std::vector<double> rail_lengths;  ///< per rail [m]
  std::string travel_field;          ///< e.g. "motion.speed = -10 m/s"
  std::string speed_field = "motion"; ///< the field(s) that set the speed, e.g. "motion.v_max"
};

/// Append to scene.notes: nothing loads the structure (no gravity, no nodal loads, at rest:
/// the response is identically zero); a vehicle that starts partly on the structure (each
/// wheel on it with its rail coordinate; a vehicle wholly on it is taken as parked there); no wheel on the structure during the run (a backward motion named by its
/// field); rho l = 0 (mu undefined); a speed above kMaxVehicleSpeed (speedNote); a structure
/// that cannot be SI (unitsNote).
void addSceneNotes(Scene& scene, const SceneCheckInput& in);

/// Append to scene.notes: the largest speed |s'| of the run exceeds kMaxVehicleSpeed, named by
/// in.speed_field, in m/s and km/h, with the speed it would be if the number were km/h.
void speedNote(Scene& scene, const SceneCheckInput& in);

/// A structure's mass per length below this is taken as not SI [kg/m]: a structure that
/// carries a rail vehicle carries at least its rails, about 60 kg/m each (UIC 60: 60.2 kg/m),
/// so 1 kg/m is 60 times below the lightest one.
constexpr double kMinMassPerLength = 1.0;
/// With a mass per length below kMinMassPerLength, a rail longer than this [m] means lengths
/// in mm (and masses in t): the longest railway bridges are about 160 km long, but their models
/// are of a few spans, and a 10 km rail at under 1 kg/m is 1000 times too long and 1000 times
/// too light.
constexpr double kMaxStructureLength = 1e4;

/// Append to scene.notes: the structure's length, mass and gravity cannot be SI (|g| is g in
/// mm/s^2 or in/s^2; a mass per length below kMinMassPerLength, with a rail longer than
/// kMaxStructureLength: lengths in mm and masses in t), naming the unit system it looks like
/// with l and rho l in it and the structure.units that converts it.
void unitsNote(Scene& scene);

}  // namespace flextrack::detail
