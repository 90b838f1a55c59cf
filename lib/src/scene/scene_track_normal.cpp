// The track normal of a spatial scene (docs/scene-format.md, "track"): `track.normal`, else the
// frame vehicle's `up`, else -gravity, each made perpendicular to the rails; without any of them
// global y. It sets ModelSpec::track_up, the frame of the mode kinds, the rail offsets, the
// track irregularity and the wheel constraints' "normal" and "lateral" (trackFrame,
// mode_kinds.hpp). Read before the rail offsets, which need it.

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <string>

#include "common/text_detail.hpp"
#include "flextrack/reduction/mode_kinds.hpp"
#include "scene/scene_context.hpp"

namespace flextrack::detail {
namespace {

// Two normals count as the same direction to 1e-6 (a direction typed to 7 digits, such as
// [0, 0.7071068, 0.7071068], is off by 5e-8; a real disagreement, a vehicle tilted on purpose or
// gravity along the wrong axis, is far larger).
constexpr double kSameDirection = 1e-6;

std::string direction(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os << "[" << num(v.x(), 6) << ", " << num(v.y(), 6) << ", " << num(v.z(), 6) << "]";
  return os.str();
}

// `up` made perpendicular to the travel e and normalised; fails at v when nothing is left.
Eigen::Vector3d acrossTheRails(const JsonValue& v, const Eigen::Vector3d& up, const Eigen::Vector3d& e) {
  const Eigen::Vector3d n = up - up.dot(e) * e;
  if (!(up.norm() > 0) || !(n.norm() > kSameDirection * up.norm()))
    v.fail("a non-zero direction across the rails (the travel direction is " + direction(e) +
           "; the track normal is this vector made perpendicular to it)");
  return n.normalized();
}

// The angle between two unit vectors [rad].
double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

// Whether anything of the scene reads the track frame: a choice of modes by kind, a rail
// offset, a track irregularity, or a wheel constraint named in the frame.
bool usesTheFrame(const JsonValue& root) {
  const nlohmann::json& j = root.json();
  auto has = [](const nlohmann::json& o, const char* key) { return o.is_object() && o.contains(key); };
  if (has(j, "structure") && has(j["structure"], "modes") && has(j["structure"]["modes"], "kind")) return true;
  if (has(j, "track") && has(j["track"], "irregularity")) return true;
  if (has(j, "rails") && j["rails"].is_array())
    for (const nlohmann::json& r : j["rails"])
      if (has(r, "offset")) return true;
  if (has(j, "vehicle")) {
    const std::string text = j["vehicle"].dump();
    if (text.find("\"normal\"") != std::string::npos || text.find("\"lateral\"") != std::string::npos) return true;
  }
  return false;
}

}  // namespace

void readTrackNormal(SceneContext& cx) {
  ModelSpec& spec = cx.scene.model;
  std::optional<JsonValue> given, up;
  if (auto tr = cx.root.find("track"); tr && tr->json().is_object()) given = tr->find("normal");
  if (auto ve = cx.root.find("vehicle"); ve && ve->json().is_object()) up = ve->find("up");
  if (cx.dim == 2) {
    if (given) given->failMessage("not used on a planar (dim 2) model: its track normal is the in-plane normal");
    return;  // a planar frame vehicle is refused by its own reader
  }
  const Eigen::Vector3d e = cx.e;
  std::optional<Eigen::Vector3d> n_given, n_up;
  if (given) n_given = acrossTheRails(*given, given->vector3(), e);
  if (up && up->json().is_array()) n_up = acrossTheRails(*up, up->vector3(), e);
  const std::optional<Eigen::Vector3d> n = n_given ? n_given : n_up;
  const std::string source = n_given ? "track.normal" : "vehicle.up";
  if (n) spec.track_up = *n;

  const Eigen::Vector3d& g = spec.gravity;
  const Eigen::Vector3d g_across = -g + g.dot(e) * e;
  const bool gravity_across = g.norm() > 0 && g_across.norm() > kSameDirection * g.norm();
  auto warn = [&](const std::string& what, const Eigen::Vector3d& a, const std::string& other,
                  const Eigen::Vector3d& b) {
    cx.scene.notes.push_back(
        "the track normal follows " + what + ", " + direction(a) + " across the rails, and " + other + " gives " +
        direction(b) + ": they disagree by " + num(angle(a, b) * 180 / 3.141592653589793, 4) +
        " degrees. The mode kinds (\"transverse\" is along " + what +
        "), the rail offsets, the track irregularity and the wheel constraints \"normal\" and \"lateral\" use " +
        what + "; the weights, the static wheel loads and the lift-off check act along gravity");
  };
  if (n && gravity_across && angle(*n, g_across.normalized()) > kSameDirection)
    warn(source, *n, "-gravity (loads.gravity made perpendicular to the rails)", g_across.normalized());
  if (n_given && n_up && angle(*n_given, *n_up) > kSameDirection) warn("track.normal", *n_given, "vehicle.up", *n_up);
  if (!n && !gravity_across && usesTheFrame(cx.root)) {
    const TrackFrame f = trackFrame(3, e, g);
    cx.scene.notes.push_back("no gravity across the rails, no track.normal and no vehicle.up: the track normal is " +
                             direction(f.normal) +
                             " (global y made perpendicular to the rails, z for rails along y), and the mode kinds, "
                             "rail offsets, track irregularity and wheel constraints use it; give \"track\": "
                             "{\"normal\": [x, y, z]} if the structure's up is another direction");
  }
}

}  // namespace flextrack::detail
