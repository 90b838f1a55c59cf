#pragma once
// Plausibility checks of a scene that reads (Scene::notes, docs/scene-format.md "Warnings"),
// made by parseScene once the whole scene is known. Internal to the library: not installed.

#include <string>
#include <vector>

#include "flextrack/scene.hpp"

namespace flextrack::detail {

/// What the checks need besides the Scene: the wheels' offsets (rail coordinate at s = 0),
/// the rail lengths, and the scene text of the field that sets the direction of travel, for
/// the messages (e.g. "motion.speed = -10 m/s").
struct SceneCheckInput {
  std::vector<double> offsets;       ///< per wheel [m]
  std::vector<double> rail_lengths;  ///< per rail [m]
  std::string travel_field;          ///< e.g. "motion.speed = -10 m/s"
};

/// Append to scene.notes: nothing loads the structure (no gravity, no nodal loads, at rest:
/// the response is identically zero); a vehicle that starts partly on the structure (each
/// wheel on it with its rail coordinate; a vehicle wholly on it is taken as parked there); no wheel on the structure during the run (a backward motion named by its
/// field); rho l = 0 (mu undefined).
void addSceneNotes(Scene& scene, const SceneCheckInput& in);

}  // namespace flextrack::detail
