#pragma once
// The scene reader's access to StructureCache (flextrack/scene/structure_cache.hpp):
// readStructure and firstFlexibleOmega of scene_readers.hpp, through the cache when there is one.

#include <optional>
#include <string>

#include "flextrack/scene/structure_cache.hpp"
#include "scene/scene_readers.hpp"

namespace flextrack::detail {

struct StructureCacheAccess {
  /// readStructure(scene_path, st, info), or a copy of the model an earlier call read from the
  /// same structure JSON (without "modes" and "damping") and scene path. cache may be nullptr.
  static FeModel readStructure(StructureCache* cache, const std::string& scene_path, const JsonValue& st,
                               StructureInfo& info);
  /// firstFlexibleOmega(m, where), or the value an earlier call found for the same structure
  /// and rails JSON. cache may be nullptr.
  static double firstFlexibleOmega(StructureCache* cache, const std::string& scene_path, const JsonValue& st,
                                   const std::optional<JsonValue>& rails, const FeModel& m, const JsonValue& where);
};

}  // namespace flextrack::detail
