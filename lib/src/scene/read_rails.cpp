// The scene's "rails" section (docs/scene-format.md): the rails on the structure, and the
// rigid approach and exit track before and after each.

#include <algorithm>

#include "scene/scene_context.hpp"

namespace flextrack::detail {

void readRailsSection(SceneContext& cx) {
  ModelSpec& spec = cx.scene.model;
  SceneScales& sc = cx.scene.scales;
  spec.rails = readRails(cx.root.find("rails"), cx.root, spec.structure, cx.sinfo, cx.geo);
  sc.length = cx.geo[0].length;
  sc.structure_mass = cx.sinfo.total_mass;
  sc.structure_mass_source = cx.sinfo.mass_source;
  cx.e = cx.geo[0].direction;
}

void readApproachAndExit(SceneContext& cx) {
  ModelSpec& spec = cx.scene.model;
  const RunSpec& run = cx.scene.run;
  const std::vector<RailGeometry>& geo = cx.geo;
  motionRange(*run.motion, run.t_start, run.t_end, cx.s_lo, cx.s_hi);
  for (std::size_t r = 0; r < geo.size(); ++r) {
    double need_before = 0, need_after = 0;
    for (std::size_t k = 0; k < spec.wheels.size(); ++k) {
      if (spec.wheels[k].rail != static_cast<int>(r)) continue;
      need_before = std::max(need_before, -(cx.s_lo + cx.offsets[k]));
      need_after = std::max(need_after, cx.s_hi + cx.offsets[k] - geo[r].length);
    }
    const double margin = 0.01 * geo[r].length;  // sampling of s(t) and the last step's overshoot
    Rail& rail = spec.rails[r];
    rail.approach_length = geo[r].approach ? *geo[r].approach : std::max(0.0, need_before) + margin;
    rail.exit_length = geo[r].exit ? *geo[r].exit : std::max(0.0, need_after) + margin;
    const std::string rp = "rails[" + std::to_string(r) + "]";
    if (need_before > rail.approach_length)
      throw InputError(cx.path, rp + ".approach",
                       "found " + fmt(rail.approach_length) + ", expected at least " + fmt(need_before) +
                           " m (a wheel starts that far before the rail)");
    if (need_after > rail.exit_length)
      throw InputError(cx.path, rp + ".exit",
                       "found " + fmt(rail.exit_length) + ", expected at least " + fmt(need_after) +
                           " m (a wheel runs that far past the rail)");
  }
}

}  // namespace flextrack::detail
