// The scene's "structure" section (docs/scene-format.md): body 1, its modes and damping.

#include "scene/scene_context.hpp"
#include "scene/scene_modal.hpp"
#include "scene/structure_cache_access.hpp"

namespace flextrack::detail {

void readStructureSection(SceneContext& cx) {
  ModelSpec& spec = cx.scene.model;
  cx.structure = cx.root.at("structure", "an object");
  const JsonValue& st = *cx.structure;
  if (isModalStructure(st)) {
    readModalStructure(cx.path, st, spec, cx.sinfo);  // scene_modal.cpp: modes given, no K and M
  } else {
    spec.structure = StructureCacheAccess::readStructure(cx.cache, cx.path, st, cx.sinfo);
    readStructureModes(st, spec);
    spec.structure_solved = cx.sinfo.solved;  // the build's modes, when the check solved enough of them
  }
  cx.scene.structure_type = cx.sinfo.type;
  cx.dim = spec.structure.dim;
  if (auto d = st.find("damping"))
    spec.structure_damping = readDamping(*d, spec.structure, spec.structure_modes, true, cx.sinfo.type);
}

}  // namespace flextrack::detail
