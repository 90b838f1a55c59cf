// The envelope of a study along the deck (docs/studies.md; lib/src/study/study_envelope.cpp):
// DIR/envelope.csv against the envelopes of its cases, read back from the case directories
// (per point the max and min over the cases, the governing case and its time); the same file
// for 1 and 2 threads, for two shards merged and for a resumed sweep; DIR/deck_acceleration.json against the
// study envelope; a failed case gives envelope.incomplete.csv, never an envelope.csv.
#include <boost/test/unit_test.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/bridge_scene.hpp"
#include "flextrack/study/study.hpp"
#include "flextrack/study/study_sweep.hpp"
#include "common/csv_table.hpp"

using namespace flextrack;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const fs::path kWork = fs::path(FLEXTRACK_BINARY_DIR) / "study_envelope_test";

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

using testing::Csv;
using testing::readCsv;

/// The bridge crossed at three speeds, with an envelope every 3 nodes and the ballasted limit.
Study bridgeStudy() {
  json scene = testing::bridgeScene();
  scene["output"]["envelope"] = {{"every", 3}, {"acceleration_cutoff", "en1990"}, {"deck", "ballasted"}};
  json st = {{"scene", scene}, {"axes", json::array({{{"key", "motion.speed"}, {"values", {15.0, 30.0, 45.0}}}})}};
  return parseStudy(st.dump(), (kWork / "bridge_study.json").string());
}

SweepRun sweep(const SweepPlan& plan, const std::string& name, int jobs, std::size_t shard = 0, std::size_t shards = 1) {
  SweepOptions o;
  o.out = (kWork / name).string();
  o.jobs = jobs;
  o.plots = false;
  o.shard_index = shard;
  o.shard_count = shards;
  return runSweep(plan, o);
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_study_envelope_is_the_envelope_of_its_cases) {
  fs::remove_all(kWork);
  fs::create_directories(kWork);
  const SweepPlan plan = planSweep(bridgeStudy(), 1);
  const SweepRun one = sweep(plan, "j1", 1);
  BOOST_REQUIRE_EQUAL(one.failed, 0u);
  BOOST_REQUIRE_EQUAL(one.table.envelope, (kWork / "j1" / "envelope.csv").string());
  const Csv study = readCsv(kWork / "j1" / "envelope.csv");
  std::vector<Csv> cases;
  for (int i = 0; i < 3; ++i) cases.push_back(readCsv(kWork / "j1" / "cases" / ("000" + std::to_string(i)) / "envelope.csv"));
  BOOST_REQUIRE_EQUAL(study.rows.size(), 6u);  // 15 elements, every 3: nodes 0, 3, ..., 15
  for (const std::string q : {"displacement [m]", "acceleration [m/s^2]"}) {
    int governing_max_differs = 0;
    for (std::size_t p = 0; p < study.rows.size(); ++p) {
      BOOST_TEST(study.rows[p][0] == cases[0].rows[p][0]);  // s [m]
      // Over the cases in order, the first on ties.
      std::size_t imax = 0, imin = 0;
      for (std::size_t i = 1; i < cases.size(); ++i) {
        if (cases[i].num(p, q + " max") > cases[imax].num(p, q + " max")) imax = i;
        if (cases[i].num(p, q + " min") < cases[imin].num(p, q + " min")) imin = i;
      }
      BOOST_TEST(study.num(p, q + " max") == cases[imax].num(p, q + " max"));
      BOOST_TEST(study.num(p, q + " max case") == double(imax));
      BOOST_TEST(study.num(p, q + " max t [s]") == cases[imax].num(p, q + " max t [s]"));
      BOOST_TEST(study.num(p, q + " min") == cases[imin].num(p, q + " min"));
      BOOST_TEST(study.num(p, q + " min case") == double(imin));
      BOOST_TEST(study.num(p, q + " min t [s]") == cases[imin].num(p, q + " min t [s]"));
      governing_max_differs += imax != 0 ? 1 : 0;
    }
    BOOST_TEST_MESSAGE(q << ": " << governing_max_differs << " interior points governed by a case other than 0");
  }
  // The governing case of the deck acceleration: the largest |acceleration| of the study
  // envelope, against 3.5 m/s^2.
  const json d = json::parse(readText(kWork / "j1" / "deck_acceleration.json"));
  double peak = 0, s = 0;
  std::size_t governing = 0;
  for (std::size_t p = 0; p < study.rows.size(); ++p)
    for (const char* e : {"max", "min"}) {
      const double a = std::abs(study.num(p, std::string("acceleration [m/s^2] ") + e));
      if (a > peak) peak = a, s = study.num(p, "s [m]"), governing = study.num(p, std::string("acceleration [m/s^2] ") + e + " case");
    }
  BOOST_TEST(d["peak [m/s^2]"].get<double>() == peak);
  BOOST_TEST(d["s [m]"].get<double>() == s);
  BOOST_TEST(d["governing_case"].get<std::size_t>() == governing);
  BOOST_TEST(d["label"].get<std::string>() == caseLabel(plan.study, governing));
  BOOST_TEST(d["axes"]["motion.speed"].get<double>() == std::vector<double>({15, 30, 45})[governing]);
  BOOST_TEST(d["limit [m/s^2]"].get<double>() == 3.5);
  BOOST_TEST(d["margin [m/s^2]"].get<double>() == 3.5 - peak);
  BOOST_TEST(d["complete"].get<bool>());
  // The governing case's row (its cells of cases.csv) carries its peak and margin.
  const json row = json::parse(readText(kWork / "j1" / "cases" / ("000" + std::to_string(governing)) / "row.json"));
  std::map<std::string, double> cells;
  for (std::size_t c = 0; c < row["columns"].size(); ++c)
    cells[row["columns"][c].get<std::string>()] = std::strtod(row["cells"][c].get<std::string>().c_str(), nullptr);
  BOOST_TEST(cells.at("deck acceleration [m/s^2]") == peak);
  BOOST_TEST(cells.at("deck acceleration margin [m/s^2]") == 3.5 - peak);
  BOOST_TEST(cells.at("deck acceleration ratio [-]") == peak / 3.5);

  // Two threads, and two shards merged: the same files byte for byte.
  BOOST_REQUIRE_EQUAL(sweep(plan, "j2", 2).failed, 0u);
  BOOST_TEST(readText(kWork / "j2" / "envelope.csv") == readText(kWork / "j1" / "envelope.csv"));
  BOOST_TEST(readText(kWork / "j2" / "deck_acceleration.json") == readText(kWork / "j1" / "deck_acceleration.json"));
  sweep(plan, "shards", 1, 1, 2);
  BOOST_TEST(!fs::exists(kWork / "shards" / "envelope.csv"));  // one shard: no table, no envelope
  sweep(plan, "shards", 1, 0, 2);
  const TableOutcome merged = writeSweepTable(plan.study, (kWork / "shards").string(), false);
  BOOST_TEST(merged.envelope == (kWork / "shards" / "envelope.csv").string());
  BOOST_TEST(readText(kWork / "shards" / "envelope.csv") == readText(kWork / "j1" / "envelope.csv"));
  BOOST_TEST(readText(kWork / "shards" / "deck_acceleration.json") == readText(kWork / "j1" / "deck_acceleration.json"));
  // A sweep resumed after one shard's cases: the same files.
  sweep(plan, "resumed", 1, 0, 2);
  SweepOptions o;
  o.out = (kWork / "resumed").string();
  o.jobs = 2;
  o.plots = false;
  o.resume = true;
  const SweepRun resumed = runSweep(plan, o);
  BOOST_TEST(resumed.todo.size() == 1u);  // case 1 only
  BOOST_TEST(readText(kWork / "resumed" / "envelope.csv") == readText(kWork / "j1" / "envelope.csv"));
  BOOST_TEST(readText(kWork / "resumed" / "deck_acceleration.json") == readText(kWork / "j1" / "deck_acceleration.json"));
}

BOOST_AUTO_TEST_CASE(a_failed_case_gives_an_incomplete_study_envelope) {
  // The adaptive RK45 limited to 3 steps gives up: case 1 fails (as study_test's fails.json).
  const json study = json::parse(R"({"scene": {
      "structure": {"type": "beam", "length": 10.0, "elements": 10, "E": 2e11, "A": 0.01,
                    "I": 1e-4, "rho": 7800, "modes": 6},
      "vehicle": {"type": "point_mass", "mass": 100},
      "motion": {"type": "constant_speed", "speed": 10},
      "loads": {"gravity": [0, -9.81]},
      "integrator": {"type": "rk45", "dt": 1e-4, "max_steps": 3},
      "time": {"end": "exit"},
      "output": {"samples": 50, "envelope": {"every": 5}}},
    "axes": [{"key": "integrator.max_steps", "values": [100000, 3]}]})");
  fs::create_directories(kWork);
  const SweepPlan plan = planSweep(parseStudy(study.dump(), (kWork / "fails.json").string()), 1);
  const SweepRun r = sweep(plan, "fails", 1);
  BOOST_TEST(r.failed == 1u);
  BOOST_TEST(!fs::exists(kWork / "fails" / "envelope.csv"));
  BOOST_TEST(r.table.envelope == (kWork / "fails" / "envelope.incomplete.csv").string());
  BOOST_TEST(fs::exists(kWork / "fails" / "cases" / "0001" / "envelope.incomplete.csv"));
  bool noted = false;
  for (const std::string& n : r.table.notes) noted = noted || n.find("1 case(s) failed or have no envelope.csv (1)") != std::string::npos;
  BOOST_TEST(noted);
  // Over the complete case only: its envelope.
  const Csv env = readCsv(kWork / "fails" / "envelope.incomplete.csv");
  const Csv c0 = readCsv(kWork / "fails" / "cases" / "0000" / "envelope.csv");
  BOOST_REQUIRE_EQUAL(env.rows.size(), c0.rows.size());
  for (std::size_t p = 0; p < env.rows.size(); ++p)
    BOOST_TEST(env.num(p, "displacement [m] min") == c0.num(p, "displacement [m] min"));
}
