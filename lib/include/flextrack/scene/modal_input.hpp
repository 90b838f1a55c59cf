#pragma once
/// @file
/// Modal input: a structure given by its modes (frequencies, modal masses, mode shapes at the
/// rail nodes, probes and loaded nodes) instead of K and M, the scene structure type "modal"
/// (docs/scene-format.md, "type modal"). The paper's method needs phi_1 only at the DOFs the
/// wheels, probes and loads touch, so a large FE model's crossing can start from its modes.
///
/// Files (the paths inside modal.json are relative to it):
///  - modal.json: {"mesh": "mesh.json", "shapes": "shapes.mtx", "eigenvalues": [omega^2 ...]
///    or "frequencies_hz": [f ...], "modal_masses": [mu_j ...] (default 1), "rigid_modes": r
///    (default 0), "participation": [[6 numbers] per mode], "gravity_load": [[3 numbers] per
///    mode] (default: the first three participation columns), "dof_masses": [...] (optional),
///    "total_mass": kg (optional)};
///  - mesh.json: nodes, DOF map and the rail elements in readFeModel's mesh format;
///  - shapes.mtx: Matrix Market, one row per mesh DOF (its index), one column per mode.

#include <string>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"

namespace flextrack {

/// Write the modal input of a scene's structure into `dir` (created if needed): modal.json,
/// mesh.json, shapes.mtx and scene.json, the same scene with the structure replaced by the
/// modal type (rails, structure probes and nodal loads renumbered to the partial mesh). The
/// nodes kept are the rail nodes, the structure-DOF probe nodes and the loaded structure nodes.
/// @param scene_text the scene file's JSON text (scene.json keeps its other sections)
/// @param model built from scene.model WITHOUT prune_phi1 (the whole phi_1 is read)
/// @throws std::invalid_argument for what modal input cannot carry (a damping matrix, a
///   pruned model); std::runtime_error if a file cannot be written.
void writeModalInput(const std::string& scene_text, const Scene& scene, const ReducedModel& model,
                     const std::string& dir);

}  // namespace flextrack
