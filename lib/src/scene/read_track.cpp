// The scene's "track" section (docs/scene-format.md): the track irregularity
// (scene_irregularity.cpp) over the rail coordinates each rail's wheels visit during the run.

#include <algorithm>

#include "scene/scene_context.hpp"

namespace flextrack::detail {

void readTrackSection(SceneContext& cx) {
  auto tr = cx.root.find("track");
  if (!tr) return;
  ModelSpec& spec = cx.scene.model;
  const std::size_t rails = cx.geo.size();
  std::vector<double> lo(rails, 0.0), hi(rails, 0.0);
  std::vector<bool> used(rails, false);
  for (std::size_t k = 0; k < spec.wheels.size(); ++k) {
    const int r = spec.wheels[k].rail;
    const double a = cx.s_lo + cx.offsets[k], b = cx.s_hi + cx.offsets[k];
    lo[r] = used[r] ? std::min(lo[r], a) : a;
    hi[r] = used[r] ? std::max(hi[r], b) : b;
    used[r] = true;
  }
  spec.irregularity = readTrackIrregularity(cx.path, *tr, cx.dim, lo, hi);
}

}  // namespace flextrack::detail
