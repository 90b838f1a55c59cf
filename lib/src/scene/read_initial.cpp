// The scene's "initial" section (docs/scene-format.md): rest, the static deflection, or a mode.

#include "scene/scene_context.hpp"

namespace flextrack::detail {

void readInitialSection(SceneContext& cx) {
  auto in = cx.root.find("initial");
  if (!in) return;
  RunSpec& run = cx.scene.run;
  const std::string k = in->at("type", "\"rest\", \"static\" or \"mode\"").choice({"rest", "static", "mode"});
  if (k == "mode") {
    in->requireKeys({"type", "mode", "amplitude"});
    run.initial.kind = InitialState::Kind::Mode;
    run.initial.mode = in->has("mode") ? in->at("mode").integerAtLeast(1) : 1;
    const int modes = cx.scene.model.structure_modes;
    if (run.initial.mode > modes)
      in->at("mode").fail("a flexible mode number <= structure.modes = " + std::to_string(modes));
    run.initial.amplitude = in->at("amplitude", "largest structure displacement [m]").number();
  } else {
    in->requireKeys({"type"});
    run.initial.kind = k == "rest" ? InitialState::Kind::Rest : InitialState::Kind::Static;
  }
}

}  // namespace flextrack::detail
