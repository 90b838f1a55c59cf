// Tests of the railway keys of a scene (docs/scene-format.md): vehicle.type "train", speeds in
// km/h and structure.damping.en1991_additional. A train scene builds the same model and the
// same history, bit for bit, as the "wheels" scene with its axles written out by hand; a speed
// in km/h runs as the same speed in m/s; the additional damping is the formula's value; bad
// input names the key, the file and the value.
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include "common/bridge_scene.hpp"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/railway/hslm.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;
using json = nlohmann::json;

namespace {

/// The 30 m bridge of bridge_scene.hpp at 100 m/s with a coarser step (the history is compared
/// between two scenes, not against a reference: the step only sets the run's length).
json bridge() {
  json j = flextrack::testing::bridgeScene();
  j["motion"]["speed"] = 100.0;
  j["integrator"]["dt"] = 5e-3;
  j["initial"]["type"] = "rest";
  return j;
}

RunResult run(const json& j, const std::string& name) {
  const Scene s = parseScene(j.dump(), name);
  return simulate(ReducedModel(s.model), s.run);
}

/// Every entry of every row equal (==): the same model and the same arithmetic.
void requireBitIdentical(const RunResult& a, const RunResult& b) {
  BOOST_REQUIRE(a.ok);
  BOOST_REQUIRE(b.ok);
  BOOST_REQUIRE_EQUAL(a.rows.size(), b.rows.size());
  BOOST_REQUIRE(a.rows.size() > 50u);  // a run, not a few steps
  std::size_t differing = 0;
  double peak = 0;
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    BOOST_REQUIRE_EQUAL(a.rows[i].size(), b.rows[i].size());
    for (Eigen::Index c = 0; c < a.rows[i].size(); ++c) {
      differing += a.rows[i](c) != b.rows[i](c);
      peak = std::max(peak, std::abs(a.rows[i](c)));
    }
  }
  BOOST_TEST(peak > 0.0);
  BOOST_TEST(differing == 0u);
}

/// The message of the error parseScene throws ("" if none).
std::string errorOf(const json& j) {
  try {
    parseScene(j.dump(), "t.json");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// The "wheels" vehicle of HSLM-A`index`: offsets minus the axle positions, loads in kN.
json handWrittenWheels(int index, bool inertia) {
  json offsets = json::array(), loads = json::array();
  const HslmAParameters p = hslmAParameters(index);
  for (const TrainAxle& a : hslmAAxles(index)) {
    offsets.push_back(-a.position);
    loads.push_back(p.axle_load / 1e3);
  }
  return {{"type", "wheels"}, {"offsets", offsets}, {"axle_loads", {{"kN", loads}}}, {"inertia", inertia}};
}

}  // namespace

BOOST_AUTO_TEST_CASE(hslm_train_equals_its_wheels_written_out) {
  for (int index : {1, 4}) {
    for (bool masses : {false, true}) {
      BOOST_TEST_CONTEXT("HSLM-A" << index << (masses ? " masses" : " forces")) {
        json t = bridge(), w = bridge();
        t["vehicle"] = {{"type", "train"}, {"name", "HSLM-A" + std::to_string(index)}};
        if (masses) t["vehicle"]["model"] = "masses";
        w["vehicle"] = handWrittenWheels(index, masses);
        const Scene st = parseScene(t.dump(), "train.json");
        BOOST_TEST(st.model.wheels.size() == hslmAAxles(index).size());
        requireBitIdentical(run(t, "train.json"), run(w, "wheels.json"));
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(offset_and_hslm_b) {
  json t = bridge();
  t["vehicle"] = {{"type", "train"}, {"name", "HSLM-B"}, {"N", 12}, {"d", 3.0}, {"offset", 5.0}};
  json w = bridge();
  json offsets = json::array(), loads = json::array();
  for (int k = 0; k < 12; ++k) {
    offsets.push_back(5.0 - 3.0 * k);
    loads.push_back(170.0);
  }
  w["vehicle"] = {{"type", "wheels"}, {"offsets", offsets}, {"axle_loads", {{"kN", loads}}}, {"inertia", false}};
  requireBitIdentical(run(t, "b.json"), run(w, "w.json"));
}

BOOST_AUTO_TEST_CASE(train_from_a_file) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "flextrack_train_scene_test";
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "train.csv");
    f << "position [m], load [kN]\n0, 200\n2.5, 200\n10.5, 160\n13, 160\n";
  }
  json t = bridge(), w = bridge();
  t["vehicle"] = {{"type", "train"}, {"file", (dir / "train.csv").string()}};
  w["vehicle"] = {{"type", "wheels"}, {"offsets", {0, -2.5, -10.5, -13}}, {"axle_loads", {{"kN", {200, 200, 160, 160}}}},
                  {"inertia", false}};
  requireBitIdentical(run(t, "f.json"), run(w, "w.json"));
  {
    std::ofstream f(dir / "bad.csv");
    f << "position [m], load [kN]\n0, 200\n2.5, x\n";
  }
  t["vehicle"]["file"] = (dir / "bad.csv").string();
  const std::string e = errorOf(t);
  BOOST_TEST(contains(e, "bad.csv:line 3"));
  BOOST_TEST(contains(e, "2.5, x"));
  std::filesystem::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(bad_train_keys_are_named) {
  json t = bridge();
  t["vehicle"] = {{"type", "train"}, {"name", "HSLM-A11"}};
  std::string e = errorOf(t);
  BOOST_TEST(contains(e, "vehicle.name"));
  BOOST_TEST(contains(e, "HSLM-A11"));
  t["vehicle"] = {{"type", "train"}, {"name", "HSLM-B"}, {"d", 3.0}};
  BOOST_TEST(contains(errorOf(t), "vehicle.N"));
  t["vehicle"] = {{"type", "train"}, {"name", "HSLM-A1"}, {"N", 10}};
  BOOST_TEST(contains(errorOf(t), "vehicle.N"));
  t["vehicle"] = {{"type", "train"}, {"name", "HSLM-A1"}, {"model", "springs"}};
  BOOST_TEST(contains(errorOf(t), "vehicle.model"));
  t["vehicle"] = {{"type", "train"}, {"name", "HSLM-A1"}, {"file", "x.csv"}};
  BOOST_TEST(!errorOf(t).empty());
  t["vehicle"] = {{"type", "train"}, {"name", "HSLM-A1"}, {"inertia", false}};
  BOOST_TEST(contains(errorOf(t), "inertia"));
  t["vehicle"] = {{"type", "train"}, {"name", "HSLM-A1"}};
  t["loads"]["gravity"] = {0.0, 0.0};
  BOOST_TEST(contains(errorOf(t), "gravity"));
}

// {"km/h": 360} is 360 x 1000 / 3600 = 100 m/s exactly (one rounding of an exact quotient).
BOOST_AUTO_TEST_CASE(km_per_h_runs_bit_identical_to_m_per_s) {
  json a = bridge(), b = bridge(), c = bridge();
  a["motion"]["speed"] = 100.0;
  b["motion"]["speed"] = {{"km/h", 360}};
  c["motion"]["speed"] = {{"m/s", 100}};
  const RunResult ra = run(a, "a.json");
  requireBitIdentical(ra, run(b, "b.json"));
  requireBitIdentical(ra, run(c, "c.json"));
  // 300 km/h: the double nearest 250 / 3 m/s, as a user would type it in m/s.
  b["motion"]["speed"] = {{"km/h", 300}};
  BOOST_TEST(parseScene(b.dump(), "b.json").scales.speed == 250.0 / 3.0);
}

BOOST_AUTO_TEST_CASE(km_per_h_in_every_speed_key) {
  json a = bridge();
  a["motion"] = {{"type", "constant_acceleration"}, {"v0", {{"km/h", 72}}}, {"accel", 1.0}};
  a["time"]["end"] = 0.5;
  BOOST_TEST(parseScene(a.dump(), "a.json").scales.speed == 20.0);
  a["motion"] = {{"type", "trapezoidal"}, {"distance", 60.0}, {"v_max", {{"km/h", 108}}}, {"accel", 1.0}, {"decel", 1.0}};
  BOOST_TEST(parseScene(a.dump(), "a.json").scales.speed == 30.0);
  a["motion"]["v_max"] = {{"km/h", -10}};
  BOOST_TEST(contains(errorOf(a), "motion.v_max"));
}

BOOST_AUTO_TEST_CASE(unknown_speed_unit_names_key_and_value) {
  json a = bridge();
  a["motion"]["speed"] = {{"mph", 200}};
  std::string e = errorOf(a);
  BOOST_TEST(contains(e, "t.json:motion.speed"));
  BOOST_TEST(contains(e, "mph"));
  BOOST_TEST(contains(e, "km/h"));
  a["motion"]["speed"] = {{"km/h", "fast"}};
  e = errorOf(a);
  BOOST_TEST(contains(e, "motion.speed.km/h"));
  BOOST_TEST(contains(e, "fast"));
  a["motion"]["speed"] = {{"km/h", 300}, {"m/s", 83}};
  BOOST_TEST(contains(errorOf(a), "motion.speed"));
}

// Delta zeta of EN 1991-2 6.4.6.3.1 by hand (the formula in en1991_damping_test.cpp):
//   L = 15 m: (0.2805 - 0.144) / (1 - 0.6615 - 0.99 + 0.860625) = 0.1365 / 0.209125 %
//   L = 10 m: 0.123 / 0.374 %
// added to 2 %; the same rounding argument as there: 1e-10 % (1e-12 relative).
BOOST_AUTO_TEST_CASE(en1991_additional_damping) {
  json a = bridge();
  a["structure"]["length"] = 15.0;
  a["structure"]["damping"] = {{"modal_ratio", 0.02}, {"en1991_additional", true}};
  Scene s = parseScene(a.dump(), "a.json");
  BOOST_CHECK_CLOSE(s.model.structure_damping.ratio, 0.02 + 0.1365 / 0.209125 / 100, 1e-10);
  a["structure"]["damping"]["span"] = 10.0;
  s = parseScene(a.dump(), "a.json");
  BOOST_CHECK_CLOSE(s.model.structure_damping.ratio, 0.02 + 0.123 / 0.374 / 100, 1e-10);
  a["structure"]["damping"] = {{"modal_ratios", {0.01, 0.02}}, {"en1991_additional", true}};
  s = parseScene(a.dump(), "a.json");
  BOOST_REQUIRE_EQUAL(s.model.structure_damping.ratios.size(), 2);
  BOOST_CHECK_CLOSE(s.model.structure_damping.ratios(1), 0.02 + 0.1365 / 0.209125 / 100, 1e-10);
  BOOST_CHECK_CLOSE(s.model.structure_damping.ratio, 0.1365 / 0.209125 / 100, 1e-10);
  // 30 m and over: not given by the standard.
  a["structure"]["length"] = 30.0;
  std::string e = errorOf(a);
  BOOST_TEST(contains(e, "structure.damping.en1991_additional"));
  BOOST_TEST(contains(e, "L = 30 m"));
  a["structure"]["damping"] = {{"rayleigh", {0.1, 1e-4}}, {"en1991_additional", true}};
  BOOST_TEST(contains(errorOf(a), "modal ratios"));
  a["structure"]["damping"] = {{"modal_ratio", 0.02}, {"span", 10.0}};
  BOOST_TEST(contains(errorOf(a), "structure.damping.span"));
  // Off: the modal ratio as given.
  a["structure"]["damping"] = {{"modal_ratio", 0.02}, {"en1991_additional", false}};
  BOOST_TEST(parseScene(a.dump(), "a.json").model.structure_damping.ratio == 0.02);
}
