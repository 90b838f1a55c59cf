// The plausibility notes of a free-floating structure (docs/scene-format.md, "Warnings"): gravity
// on a structure without supports is free fall, named as such; without gravity the vehicle's
// prescribed acceleration loads the pair (no "nothing loads the structure", and never a
// suggestion to add gravity to a free structure); no "static" wheel loads without supports.
#include <boost/test/unit_test.hpp>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "common/bridge_scene.hpp"
#include "flextrack/report/plausibility.hpp"
#include "flextrack/scene/scene.hpp"

using namespace flextrack;
using nlohmann::json;

namespace {

std::string joined(const std::vector<std::string>& notes) {
  std::string s;
  for (const std::string& n : notes) s += n + "\n";
  return s;
}

// The bridge scene's beam with free ends, a point-mass-like two-wheel vehicle parked on it,
// moving 5 m on a trapezoidal profile and stopping.
json freeScene() {
  json j = testing::bridgeScene();
  j["structure"]["ends"] = "free-free";
  j["vehicle"] = {{"type", "wheels"}, {"masses", {2000, 2000}}, {"offsets", {0, -2}}};
  j["motion"] = {{"type", "trapezoidal"}, {"distance", 5.0}, {"v_max", 1.0}, {"accel", 0.5}, {"decel", 0.5},
                 {"s0", 10.0}};
  j["initial"] = {{"type", "rest"}};
  j["time"] = {{"end", 20.0}};
  return j;
}

}  // namespace

BOOST_AUTO_TEST_CASE(gravity_on_a_free_structure_is_free_fall) {
  const json j = freeScene();  // the bridge's gravity [0, -9.81]
  const Scene s = parseScene(j.dump(), "orbit.json");
  const std::string all = joined(s.notes);
  BOOST_TEST_MESSAGE(all);
  BOOST_TEST(all.find("fall freely") != std::string::npos, all);
  // g t^2 / 2 over the 20 s run: 1962 m.
  BOOST_TEST(all.find("1962 m") != std::string::npos, all);
  // No static wheel loads (and so no "contact nearly lost" against them) without supports.
  BOOST_TEST(staticWheelLoads(s).empty());
}

BOOST_AUTO_TEST_CASE(without_gravity_the_drive_loads_a_free_structure) {
  json j = freeScene();
  j.erase("loads");
  const Scene s = parseScene(j.dump(), "orbit.json");
  const std::string all = joined(s.notes);
  BOOST_TEST_MESSAGE(all);
  BOOST_TEST(all.find("nothing loads the structure") == std::string::npos, all);
  BOOST_TEST(all.find("gravity") == std::string::npos, all);
  // Control: at constant speed nothing loads it; the note stays, without the gravity hint.
  j["motion"] = {{"type", "constant_speed"}, {"speed", 1.0}, {"s0", 10.0}};
  j["time"] = {{"end", 5.0}};
  const std::string c = joined(parseScene(j.dump(), "orbit.json").notes);
  BOOST_TEST(c.find("nothing loads the structure") != std::string::npos, c);
  BOOST_TEST(c.find("\"gravity\"") == std::string::npos, c);
}
