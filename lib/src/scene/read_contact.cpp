// The scene's "contact" section (docs/scene-format.md): what a lift-off does to the run.

#include "scene/scene_context.hpp"

namespace flextrack::detail {

void readContactSection(SceneContext& cx) {
  auto cv = cx.root.find("contact");
  if (!cv) return;
  cv->requireKeys({"on_lift_off"});
  if (cv->has("on_lift_off"))
    cx.scene.run.on_lift_off =
        cv->at("on_lift_off").choice({"warn", "stop"}) == "stop" ? LiftOffPolicy::Stop : LiftOffPolicy::Warn;
}

}  // namespace flextrack::detail
