// The scene's "time" section (docs/scene-format.md): the start and end time, or "exit" (the
// last wheel has left the structure, scene_exit.cpp) with an optional time after.

#include "scene/scene_context.hpp"

namespace flextrack::detail {

void readTimeSection(SceneContext& cx) {
  RunSpec& run = cx.scene.run;
  const JsonValue tv = cx.root.at("time", "{\"start\", \"end\"}");
  tv.requireKeys({"start", "end", "after"});
  run.t_start = tv.number("start", 0.0);
  const JsonValue end_v = tv.at("end", "an end time [s] or \"exit\"");
  if (end_v.json().is_string()) {
    end_v.choice({"exit"});
    cx.scene.end_at_exit = true;
    // The last wheel has left: past the end of its rail (backwards: past its start).
    const double t_exit =
        exitTime(*run.motion, run.t_start, cx.scene.model.wheels, cx.offsets, cx.geo, end_v, cx.travel_v);
    const double after = tv.has("after") ? tv.at("after").nonNegative() : 0.0;
    run.t_end = t_exit + after;
    if (!(run.t_end > run.t_start))
      end_v.failMessage("every wheel has already left the structure at time.start = " + fmt(run.t_start) +
                        " s (add time.after or start earlier)");
  } else {
    if (tv.has("after")) tv.at("after").failMessage("\"after\" is only used with \"end\": \"exit\"");
    run.t_end = end_v.number();
    if (!(run.t_end > run.t_start)) end_v.fail("an end time > time.start = " + fmt(run.t_start) + " s");
  }
  cx.span = run.t_end - run.t_start;
}

}  // namespace flextrack::detail
