#pragma once
/// @file
/// The scene hook of the structure type "modal" (modal_input.hpp).

#include <string>

#include "flextrack/model/reduced_model.hpp"
#include "common/json_value.hpp"
#include "scene/scene_readers.hpp"

namespace flextrack::detail {

/// true if the structure object says "type": "modal".
bool isModalStructure(const JsonValue& structure);

/// Read a "modal" structure: spec.structure (the partial mesh), spec.structure_given,
/// spec.structure_modes and the structure info (type, rho l). @throws InputError naming the
/// file (the scene or modal.json, mesh.json, shapes.mtx) and the JSON path or entry.
void readModalStructure(const std::string& scene_path, const JsonValue& structure, ModelSpec& spec,
                        StructureInfo& info);

/// omega of the first flexible given mode [rad/s] (nondimensional.alpha). @throws InputError
/// at `where` if the modal input has no flexible mode.
double givenFirstOmega(const GivenModes& given, const JsonValue& where);

}  // namespace flextrack::detail
