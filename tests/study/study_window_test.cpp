// output.window in a sweep (docs/scene-format.md, docs/studies.md): a case keeps no rows, and
// its window metrics come from the run loop's WindowRecorder. Against the independent path,
// the window of the rows of a single run of the same case scene (windowMetrics): the cells
// "X window peak" and "X window rms" of cases.csv and the case summary's `window` equal the
// single run's figures.
#include <boost/test/unit_test.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "common/bridge_scene.hpp"
#include "common/csv_table.hpp"
#include "flextrack/report/output.hpp"
#include "flextrack/report/run_report.hpp"
#include "flextrack/study/study.hpp"
#include "flextrack/study/study_sweep.hpp"

using namespace flextrack;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const fs::path kWork = fs::path(FLEXTRACK_BINARY_DIR) / "study_window_test";

}  // namespace

BOOST_AUTO_TEST_CASE(the_window_columns_of_a_sweep_equal_the_window_of_single_runs) {
  fs::remove_all(kWork);
  fs::create_directories(kWork);
  // The bridge crossed at two speeds to t = 1.6 s, the window from 0.5 + 0.3 s on.
  json scene = testing::bridgeScene();
  scene["time"]["end"] = 1.6;
  scene["output"]["window"] = {{"from", 0.5}, {"after", 0.3}};
  const json st = {{"scene", scene}, {"axes", json::array({{{"key", "motion.speed"}, {"values", {15.0, 30.0}}}})}};
  const Study study = parseStudy(st.dump(), (kWork / "window_study.json").string());
  SweepOptions o;
  o.out = (kWork / "sweep").string();
  o.jobs = 1;
  o.plots = false;
  const SweepRun run = runSweep(planSweep(study, 1), o);
  BOOST_REQUIRE_EQUAL(run.failed, 0u);
  const testing::Csv table = testing::readCsv(kWork / "sweep" / "cases.csv");
  BOOST_REQUIRE_EQUAL(table.rows.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    // The single run of the case's scene, with its history.
    const Scene cs = caseScene(study, i);
    BOOST_REQUIRE(cs.window_from.has_value());
    BOOST_TEST(*cs.window_from == 0.8);
    const ReducedModel model(cs.model);
    RunResult single = simulate(model, cs.run);
    BOOST_REQUIRE_MESSAGE(single.ok, single.message);
    const std::vector<WindowMetric> w = windowMetrics(single, *cs.window_from);
    BOOST_REQUIRE(!w.empty());
    int compared = 0;
    for (const WindowMetric& m : w) {
      if (m.column == "tau [-]" || m.column == "s [m]") continue;  // the travel: no window columns
      // cases.csv holds the shortest text that reads back to the same double (formatDouble).
      BOOST_TEST(table.num(i, m.column + " window peak") == m.peak, m.column);
      BOOST_TEST(table.num(i, m.column + " window rms") == m.rms, m.column);
      ++compared;
    }
    BOOST_TEST(compared >= 5);  // mid [m] and the four wheels' forces at least
    BOOST_TEST(table.num(i, "mid [m] window peak") > 0);
    // The case's summary.json has the window the single run's summary has.
    std::ifstream in(kWork / "sweep" / "cases" / ("000" + std::to_string(i)) / "summary.json");
    const json summary = json::parse(in);
    BOOST_REQUIRE(summary.contains("window"));
    BOOST_TEST(summary["window"]["from [s]"].get<double>() == 0.8);
    BOOST_TEST(summary["window"]["to [s]"].get<double>() == single.rows.back()(0));
  }
}
