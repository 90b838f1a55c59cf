// rails[r].offset of the scene file (docs/scene-format.md, "rails"): the
// running line of a rail relative to the beam axis of its elements, in the track frame.

#include "flextrack/reduction/mode_kinds.hpp"
#include "scene/scene_readers.hpp"

namespace flextrack::detail {

void readRailOffsets(const JsonValue& root, const FeModel& structure, const Eigen::Vector3d& gravity,
                     const Eigen::Vector3d& up, std::vector<Rail>& rails, std::vector<RailGeometry>& geo) {
  const std::optional<JsonValue> rv = root.find("rails");
  if (!rv) return;  // the default rail along a beam has no offset
  const std::vector<JsonValue> items = rv->array(1);
  const int dim = structure.dim;
  for (std::size_t r = 0; r < items.size() && r < rails.size(); ++r) {
    const std::optional<JsonValue> ov = items[r].find("offset");
    if (!ov) continue;
    if (!ov->json().is_object()) ov->fail("an object {\"normal\": h, \"lateral\": e} [m] (the running line in the track frame)");
    ov->requireKeys({"normal", "lateral"});
    const double h = ov->number("normal", 0.0);
    double lateral = 0;
    if (const std::optional<JsonValue> lv = ov->find("lateral")) {
      lateral = lv->number();
      if (dim == 2 && lateral != 0)
        lv->fail("0 on a planar (dim 2) model: it has no lateral direction (give the in-plane \"normal\" only)");
    }
    // The frame of the track irregularity and of the mode kinds: n = the track's up (else -g)
    // made perpendicular to the travel (planar: the in-plane normal), l = e x n.
    const TrackFrame f = trackFrame(dim, geo[r].direction, gravity, up);
    Eigen::Vector3d c = h * f.normal + lateral * f.lateral;
    if (dim == 2) c.z() = 0;
    if (c.isZero(0.0)) continue;
    bool rotates = false;
    for (int node : geo[r].nodes)
      for (int comp = dim == 2 ? Rz : Rx; comp <= Rz; ++comp) rotates = rotates || structure.dof(node, comp) >= 0;
    if (!rotates)
      ov->fail("a rail whose sections can rotate: no node of rail " + std::to_string(r) +
               " has a free rotational DOF, and the offset moves the contact point only by the rail's rotation "
               "(theta x offset)");
    rails[r].offset = c;
    geo[r].offset = c;
  }
}

}  // namespace flextrack::detail
