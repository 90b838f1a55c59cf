// The scene's "loads" section (docs/scene-format.md): gravity, gravity on the structure and
// nodal loads.

#include "scene/scene_context.hpp"

namespace flextrack::detail {

void readGravity(SceneContext& cx) {
  ModelSpec& spec = cx.scene.model;
  const int dim = cx.dim;
  // Gravity first: the vehicle's weights and mast direction need it.
  cx.loads = cx.root.find("loads");
  const std::optional<JsonValue>& loads_v = cx.loads;
  if (loads_v) loads_v->requireKeys({"gravity", "gravity_on_structure", "nodal"});
  if (loads_v && loads_v->has("gravity")) {
    const JsonValue g = loads_v->at("gravity");
    // [gx, gy] on a structure whose dim was left out: say that it defaulted to 3.
    if (dim == 3 && !cx.structure->has("dim") && g.json().is_array() && g.json().size() == 2)
      g.fail("[gx, gy, gz]: structure.dim is not given, and a \"" + cx.sinfo.type +
             "\" structure defaults to dim 3; for a planar model give \"dim\": 2 in the structure object "
             "(structure.dim)");
    spec.gravity = g.vector3(dim == 2);
    if (dim == 2 && spec.gravity.z() != 0) g.fail("gz = 0 for a planar (dim 2) model");
  }
  if (loads_v) spec.structure_gravity = loads_v->boolean("gravity_on_structure", true);
  readTrackNormal(cx);  // the track frame needs gravity and the track's up
  readRailOffsets(cx.root, spec.structure, spec.gravity, spec.track_up, spec.rails, cx.geo);
}

void readNodalLoads(SceneContext& cx) {
  if (!cx.loads || !cx.loads->has("nodal")) return;
  ModelSpec& spec = cx.scene.model;
  for (const JsonValue& l : cx.loads->at("nodal").array()) {
    l.requireKeys({"body", "node", "component", "value", "time"});
    NodalLoad nl;
    nl.body = l.at("body", "\"structure\" or \"vehicle\"").choice({"structure", "vehicle"}) == "structure"
                  ? NodalLoad::Body::Structure
                  : NodalLoad::Body::Vehicle;
    const bool on_structure = nl.body == NodalLoad::Body::Structure;
    const FeModel& body = on_structure ? spec.structure : spec.vehicle;
    nl.node = cx.nodeIndex(l.at("node"), on_structure ? 1 : 2);
    nl.component = static_cast<Component>(readComponent(l.at("component", "a component name"), cx.dim));
    if (body.dof(nl.node, nl.component) < 0)
      l.at("component").failMessage(
          "node " + (on_structure ? structureNodeName(nl.node, cx.sinfo) : std::to_string(nl.node)) + " has no free " +
          kComponentNames[nl.component] + " DOF (fixed by a support?)");
    nl.value = l.at("value", "force [N] or moment [N m]").number();
    if (auto t = l.find("time")) nl.shape = readTimeFunction(*t);
    spec.loads.push_back(std::move(nl));
  }
}

}  // namespace flextrack::detail
