// time.end "exit" (scene_readers.hpp): the time at which the last wheel leaves the structure,
// forwards (past the end of its rail) or, for a vehicle running backwards from past the far
// end, past the start of its rail.

#include <algorithm>
#include <cmath>
#include <string>

#include "scene/scene_readers.hpp"

namespace flextrack::detail {

namespace {

/// First time after t0 with s(t) >= target (the motion assumed non-decreasing), or -1.
/// direction -1: the first time with s(t) <= target (a motion assumed non-increasing).
double timeToReach(const MotionProfile& mp, double t0, double target, int direction = +1) {
  auto reached = [&](double t) { return direction * mp.s(t) >= direction * target; };
  if (reached(t0)) return t0;
  double lo = t0, hi = t0;
  double h = 1e-3;
  bool found = false;
  for (int k = 0; k < 60; ++k) {
    hi = t0 + h;
    if (reached(hi)) {
      found = true;
      break;
    }
    lo = hi;
    h *= 2;
  }
  if (!found) return -1;
  for (int k = 0; k < 200 && hi - lo > 1e-13 * (1 + std::abs(hi)); ++k) {
    const double mid = 0.5 * (lo + hi);
    (reached(mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace

double exitTime(const MotionProfile& motion, double t0, const std::vector<Wheel>& wheels,
                const std::vector<double>& offsets, const std::vector<RailGeometry>& geo,
                const JsonValue& end_v, const std::optional<JsonValue>& travel_v) {
  const bool backward = motion.sDot(t0) < 0;
  if (backward) {
    bool reaches = false;
    for (std::size_t k = 0; k < wheels.size(); ++k) reaches = reaches || motion.s(t0) + offsets[k] > 0;
    if (!reaches) {
      const std::string m = "the vehicle runs backwards (rail coordinate decreasing) from s = " + fmt(motion.s(t0)) +
                            " m, where every wheel is at or before the start of its rail: it never reaches the "
                            "structure (rail 0 runs from 0 to " + fmt(geo[0].length) +
                            " m); give a positive speed, or start past the far end (motion.s0) to run backwards "
                            "across it";
      if (travel_v) travel_v->fail("a motion towards the structure: " + m);
      end_v.failMessage(m);
    }
  }
  double t_exit = t0;
  for (std::size_t k = 0; k < wheels.size(); ++k) {
    const double target = backward ? -offsets[k] : geo[wheels[k].rail].length - offsets[k];
    const double t = timeToReach(motion, t0, target, backward ? -1 : +1);
    if (t < 0) {
      const std::string m = "the motion never takes wheel " + std::to_string(k) +
                            " off the structure (it must reach s = " + fmt(target) + " m)";
      // The field that sets the travel (motion.speed 0, say) is the one to change, not time.end.
      if (travel_v) travel_v->fail("a motion that takes every wheel off the structure, as time.end \"exit\" needs: " + m);
      end_v.failMessage(m);
    }
    t_exit = std::max(t_exit, t);
  }
  return t_exit;
}

}  // namespace flextrack::detail
