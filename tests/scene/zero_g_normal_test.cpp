// The track normal of a spatial scene without gravity (docs/scene-format.md, "track", and
// docs/theory.md, "Mode kinds"): it is the vehicle's `up` (or `track.normal`) made
// perpendicular to the rails, not a global axis. A free box truss in orbit with its rails on the
// two top longerons (z = w) and a frame vehicle whose mast points along +z: the "transverse"
// modes are then the bending modes in the x-z plane, a rail offset along the normal lifts the
// running line along z, and where gravity and `up` disagree a warning says so.
#include <boost/test/unit_test.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "common/frame_vehicle_scene.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"

using namespace flextrack;
using nlohmann::json;

namespace {

using testing::section;

// A free 3D beam (20 m) in orbit whose bending in the x-z plane (Iy) is 10 times as stiff as
// in the x-y plane (Iz), so the two families of bending modes are apart (omega ratio
// sqrt(10)); two rails on its elements, 1 m either side of the axis, carry a frame vehicle whose
// mast points along +z. In the track frame of up = z, lateral = x cross z = -y: the rail at
// lateral -1 is at y = +1.
json orbitScene() {
  json j;
  j["structure"] = {{"type", "beam"}, {"dim", 3},    {"length", 20.0}, {"elements", 20}, {"E", 7e10},
                    {"A", 0.01},      {"Iz", 1e-4},  {"Iy", 1e-3},     {"J", 2e-4},      {"G", 2.7e10},
                    {"rho", 2700.0},  {"ends", "free-free"},
                    {"modes", {{"count", 3}, {"kind", "transverse"}}}};
  j["rails"] = {{{"along", "beam"}, {"offset", {{"lateral", -1.0}}}},
                {{"along", "beam"}, {"offset", {{"lateral", 1.0}}}}};
  testing::addFrameTransporter(j);
  j["integrator"] = {{"type", "generalized_alpha"}, {"dt", 0.01}};
  j["time"] = {{"end", 14.0}};
  return j;
}

std::string joined(const std::vector<std::string>& notes) {
  std::string s;
  for (const std::string& n : notes) s += n + "\n";
  return s;
}

// The mass-weighted squared translations of mode j along global axis c (read from the mode
// shape and the diagonal of M directly, not through the track frame).
double translationEnergy(const FeModel& body, const Modes& m, int j, int c) {
  double e = 0;
  for (int node = 0; node < body.numNodes(); ++node) {
    const int d = body.dof(node, c);
    if (d >= 0) e += body.M.coeff(d, d) * m.phi(d, j) * m.phi(d, j);
  }
  return e;
}

}  // namespace

BOOST_AUTO_TEST_CASE(transverse_modes_follow_the_vehicle_up_without_gravity) {
  const Scene scene = parseScene(orbitScene().dump(), "orbit.json");
  const ReducedModel model(scene.model);
  const Modes& m = model.structureModes();
  BOOST_REQUIRE_EQUAL(m.rigid, 6);
  BOOST_REQUIRE_EQUAL(m.lambda.size(), 9);
  for (int j = m.firstFlexible(); j < m.lambda.size(); ++j) {
    const double ex = translationEnergy(scene.model.structure, m, j, Ux);
    const double ey = translationEnergy(scene.model.structure, m, j, Uy);
    const double ez = translationEnergy(scene.model.structure, m, j, Uz);
    BOOST_TEST_MESSAGE("kept mode " << j << ": omega " << std::sqrt(m.lambda(j)) << " rad/s, translation energy x "
                                    << ex << ", y " << ey << ", z " << ez << ", kind "
                                    << modeKindName(model.structureModeKinds()[j]));
    // A bending mode in the x-z plane: its z translations carry nearly all of its translational
    // energy (the beam's bending planes are uncoupled: a y-bending mode has ez = 0 to round-off).
    BOOST_TEST(ez > 0.99 * (ex + ey + ez));
    BOOST_TEST((model.structureModeKinds()[j] == ModeKind::Transverse));
  }
}

BOOST_AUTO_TEST_CASE(a_rail_offset_along_the_normal_lifts_the_running_line_along_up) {
  json j = orbitScene();
  for (auto& r : j["rails"]) r["offset"]["normal"] = 0.15;
  const Scene scene = parseScene(j.dump(), "orbit.json");
  // By hand: the beam axis is the x axis; up = +z, lateral = -y, so {"normal": 0.15,
  // "lateral": -+1} is the line (y, z) = (+-1, 0.15).
  const double y_of_rail[2] = {1.0, -1.0};
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d c = scene.model.rails[k].offset;
    BOOST_TEST_MESSAGE("rail " << k << " offset " << c.transpose());
    BOOST_TEST(std::abs(c.x()) < 1e-15);
    BOOST_TEST(std::abs(c.y() - y_of_rail[k]) < 1e-15);
    BOOST_TEST(std::abs(c.z() - 0.15) < 1e-15);
  }
  // The frame vehicle's wheels stand on those lines.
  for (const Wheel& w : scene.model.wheels) {
    const Eigen::Vector3d X = scene.model.vehicle.nodes.row(w.node).transpose();
    BOOST_TEST_MESSAGE("wheel node on rail " << w.rail << " at " << X.transpose());
    BOOST_TEST(std::abs(X.z() - 0.15) < 1e-12);
    BOOST_TEST(std::abs(X.y() - y_of_rail[w.rail]) < 1e-12);
  }
}

// track.normal (any length) sets the normal for every vehicle type; here it agrees with `up`.
BOOST_AUTO_TEST_CASE(track_normal_gives_the_normal) {
  json j = orbitScene();
  j["track"] = {{"normal", {0, 0, 2}}};
  for (auto& r : j["rails"]) r["offset"]["normal"] = 0.15;
  const Scene scene = parseScene(j.dump(), "orbit.json");
  BOOST_TEST(std::abs(scene.model.rails[0].offset.z() - 0.15) < 1e-15);
  BOOST_TEST(std::abs(scene.model.rails[0].offset.y() - 1.0) < 1e-15);
  BOOST_TEST(joined(scene.notes).find("disagree") == std::string::npos, joined(scene.notes));
  // A normal along the rails says nothing: an error naming the key.
  j["track"]["normal"] = {3, 0, 0};
  BOOST_CHECK_EXCEPTION(parseScene(j.dump(), "orbit.json"), std::exception, [](const std::exception& e) {
    const std::string what = e.what();
    BOOST_TEST_MESSAGE(what);
    return what.find("track.normal") != std::string::npos;
  });
}

BOOST_AUTO_TEST_CASE(gravity_across_up_is_a_warning) {
  json j = orbitScene();
  j["loads"] = {{"gravity", {0, -9.81, 0}}};  // gravity along -y, the mast along +z
  const Scene scene = parseScene(j.dump(), "orbit.json");
  const std::string all = joined(scene.notes);
  BOOST_TEST_MESSAGE(all);
  BOOST_TEST(all.find("disagree") != std::string::npos, all);
  // Agreeing gravity: no such warning.
  j["loads"] = {{"gravity", {0, 0, -9.81}}};
  const std::string agree = joined(parseScene(j.dump(), "orbit.json").notes);
  BOOST_TEST(agree.find("disagree") == std::string::npos, agree);
}
