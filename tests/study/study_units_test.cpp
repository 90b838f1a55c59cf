// Tests of the railway axes of a study (docs/studies.md): a speed axis in km/h ("unit") sets
// {"km/h": v} in each case's scene, names its cases.csv column and plot axis
// "motion.speed [km/h]" and runs as the same speed in m/s; an axis over trains by name; bad
// units named with the axis.
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include "common/bridge_scene.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "flextrack/common/errors.hpp"
#include "flextrack/railway/hslm.hpp"
#include "flextrack/study/study.hpp"
#include "flextrack/study/study_sweep.hpp"

using namespace flextrack;
using json = nlohmann::json;

namespace {

/// A study over the bridge of bridge_scene.hpp (a short end time: the cases are read, or run
/// briefly) with the given axes.
std::string studyText(const json& axes) {
  json scene = flextrack::testing::bridgeScene();
  scene["time"]["end"] = 0.05;
  scene["integrator"]["dt"] = 5e-3;
  scene["initial"]["type"] = "rest";
  return json{{"scene", scene}, {"axes", axes}}.dump();
}

std::string errorOf(const json& axes) {
  try {
    parseStudy(studyText(axes), "s.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

BOOST_AUTO_TEST_CASE(speed_axis_in_km_per_h) {
  const Study st = parseStudy(
      studyText(json::array({{{"key", "motion.speed"}, {"unit", "km/h"}, {"from", 144}, {"to", 432}, {"step", 18}}})),
      "s.json");
  BOOST_REQUIRE_EQUAL(caseCount(st), 17u);  // 144, 162, ..., 432
  BOOST_TEST(axisColumn(st.axes[0]) == "motion.speed [km/h]");
  BOOST_TEST(json::parse(caseSceneText(st, 0))["motion"]["speed"] == json({{"km/h", 144.0}}));
  // 144 km/h = 40 m/s, 360 km/h = 100 m/s exactly (case 12: 144 + 12 x 18).
  BOOST_TEST(caseScene(st, 0).scales.speed == 40.0);
  BOOST_TEST(caseScene(st, 12).scales.speed == 100.0);
  BOOST_TEST(contains(caseLabel(st, 12), "motion.speed = 360.0 km/h"));
  BOOST_TEST(contains(st.canonical, "\"unit\": \"km/h\""));
}

BOOST_AUTO_TEST_CASE(bad_units_are_named) {
  std::string e = errorOf(json::array({{{"key", "motion.speed"}, {"unit", "mph"}, {"values", {100, 200}}}}));
  BOOST_TEST(contains(e, "s.json:axes[0].unit"));
  BOOST_TEST(contains(e, "mph"));
  e = errorOf(json::array({{{"key", "motion.speed"}, {"unit", "km/h"}, {"values", {100, "fast"}}}}));
  BOOST_TEST(contains(e, "axes[0].values[1]"));
  e = errorOf(json::array({{{"key", "motion"}, {"unit", "km/h"}, {"merge", true}, {"values", {json::object()}}}}));
  BOOST_TEST(contains(e, "axes[0].unit"));
}

BOOST_AUTO_TEST_CASE(train_axis_by_name) {
  json names = json::array();
  for (int i = 1; i <= 10; ++i) names.push_back("HSLM-A" + std::to_string(i));
  json scene = flextrack::testing::bridgeScene();
  scene["vehicle"] = {{"type", "train"}, {"name", "HSLM-A1"}};
  scene["time"]["end"] = 0.05;
  const Study st = parseStudy(json{{"scene", scene}, {"axes", json::array({{{"key", "vehicle.name"}, {"values", names}}})}}.dump(),
                              "s.json");
  BOOST_REQUIRE_EQUAL(caseCount(st), 10u);
  for (int i = 1; i <= 10; ++i) {
    const HslmAParameters p = hslmAParameters(i);
    BOOST_TEST(caseScene(st, i - 1).model.wheels.size() == static_cast<std::size_t>(8 + 4 + 2 * (p.coaches + 1)));
  }
}

// A run of two cases: cases.csv's column is "motion.speed [km/h]" with the values in km/h, and
// the 360 km/h case's row equals the row of a 100 m/s study cell for cell (the same run).
BOOST_AUTO_TEST_CASE(cases_csv_column_in_km_per_h) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "flextrack_study_units_test";
  std::filesystem::remove_all(dir);
  auto table = [&](const json& axes, const std::string& name) {
    const Study st = parseStudy(studyText(axes), (dir / (name + ".json")).string());
    SweepOptions o;
    o.out = (dir / name).string();
    o.jobs = 1;
    o.plots = false;
    const SweepRun r = runSweep(planSweep(st, 1), o);
    BOOST_REQUIRE(r.table_attempted);
    BOOST_REQUIRE_EQUAL(r.failed, 0u);
    std::ifstream f(r.table.table);
    std::string header, row;
    std::getline(f, header);
    std::vector<std::string> rows;
    while (std::getline(f, row)) rows.push_back(row);
    return std::make_pair(header, rows);
  };
  std::filesystem::create_directories(dir);
  const auto kmh = table(json::array({{{"key", "motion.speed"}, {"unit", "km/h"}, {"values", {288, 360}}}}), "kmh");
  const auto ms = table(json::array({{{"key", "motion.speed"}, {"values", {100.0}}}}), "ms");
  BOOST_TEST(contains(kmh.first, "case,motion.speed [km/h],"));
  BOOST_REQUIRE_EQUAL(kmh.second.size(), 2u);
  BOOST_TEST(kmh.second[1].rfind("1,360,", 0) == 0);
  // Past the case index and the axis value, the rows are the same text.
  auto tail = [](const std::string& r) { return r.substr(r.find(',', r.find(',') + 1)); };
  BOOST_REQUIRE_EQUAL(ms.second.size(), 1u);
  BOOST_TEST(tail(kmh.second[1]) == tail(ms.second[0]));
  std::filesystem::remove_all(dir);
}
