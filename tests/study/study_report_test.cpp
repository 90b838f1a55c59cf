// The sweep report (study_report.hpp) against the cases' own summaries: the peak of each group
// over the speeds, the governing case and the margin to a limit are recomputed here from every
// case's summary.json maxima (what `flextrack run` writes for that case), not from cases.csv.
#include <boost/test/unit_test.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "flextrack/common/errors.hpp"
#include "flextrack/study/study.hpp"
#include "flextrack/study/study_report.hpp"
#include "flextrack/study/study_sweep.hpp"

using namespace flextrack;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The report's number format (4 significant digits).
std::string g4(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

/// The line of `md` that starts with `start`, or "".
std::string lineStarting(const std::string& md, const std::string& start) {
  std::istringstream in(md);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(start, 0) == 0) return line;
  return "";
}

const char* kStudy = R"({
  "scene": {
    "description": "Two wheel sets crossing a pinned beam",
    "structure": {"type": "beam", "length": 10.0, "elements": 10, "E": 2.0e11, "A": 0.01,
                  "I": 1.0e-4, "rho": 7800.0, "ends": "pinned-pinned", "modes": 4,
                  "damping": {"modal_ratio": 0.02}},
    "vehicle": {"type": "wheels", "masses": [50, 50], "offsets": [0, -1], "inertia": false},
    "rails": [{"along": "beam"}],
    "motion": {"type": "constant_speed", "speed": 10.0},
    "loads": {"gravity": [0.0, -9.81]},
    "initial": {"type": "static"},
    "integrator": {"dt": 5e-4},
    "time": {"end": "exit"},
    "output": {"dt": 1e-3, "probes": [{"label": "mid", "rail": 0, "fraction": 0.5}]}
  },
  "axes": [{"key": "motion.speed", "values": [5.0, 20.0, 40.0]},
           {"key": "vehicle.masses", "values": [[50, 50], [200, 100]]}],
  "plots": [{"column": "mid [m] peak", "limit": 0.002, "limit_label": "l / 5000"}]
})";

}  // namespace

BOOST_AUTO_TEST_CASE(the_report_gives_each_groups_peak_the_governing_case_and_the_margin) {
  const fs::path dir = fs::path(FLEXTRACK_BINARY_DIR) / "study_report_test" / "sweep";
  fs::remove_all(dir);
  const Study st = parseStudy(kStudy, (fs::path(FLEXTRACK_BINARY_DIR) / "study_report_test" / "study.json").string());
  SweepOptions o;
  o.out = dir.string();
  o.jobs = 1;
  o.plots = false;
  const SweepRun run = runSweep(planSweep(st, 1), o);
  BOOST_REQUIRE_EQUAL(run.failed, 0u);
  const StudyReport rep = writeStudyReport(st, dir.string(), false);
  const std::string md = readText(rep.path);
  BOOST_TEST_MESSAGE(md);

  // Independent: the largest |mid| of each case from its own summary.json.
  const double speeds[3] = {5.0, 20.0, 40.0};
  double overall = -1;
  std::size_t overall_case = 0;
  for (std::size_t m = 0; m < 2; ++m) {
    double best = -1, at = 0;
    for (std::size_t v = 0; v < 3; ++v) {
      const std::size_t i = v * 2 + m;  // grid: the last axis fastest
      char name[8];
      std::snprintf(name, sizeof name, "%04zu", i);
      const json s = json::parse(readText(dir / "cases" / name / "summary.json"));
      const double peak = s.at("maxima").at("mid [m]").at("abs_max").get<double>();
      if (peak > best) best = peak, at = speeds[v];
      if (peak > overall) overall = peak, overall_case = i;
    }
    const std::string group = m == 0 ? "| vehicle.masses = [50,50] |" : "| vehicle.masses = [200,100] |";
    const std::string row = lineStarting(md, group);
    BOOST_TEST_INFO(row);
    char at_text[32];
    std::snprintf(at_text, sizeof at_text, "%.1f", at);
    BOOST_TEST(row.find(" " + g4(best) + " at " + at_text + " |") != std::string::npos);
  }
  // The heavier train at some speed governs; the margin is the limit minus that peak.
  const std::string gov = lineStarting(md, "| mid [m] peak | " + g4(overall) + " | " + caseLabel(st, overall_case));
  BOOST_TEST(!gov.empty());
  const std::string lim = lineStarting(md, "| mid [m] peak (l / 5000) | 0.002 | " + g4(overall) + " | " + g4(0.002 - overall));
  BOOST_TEST(!lim.empty());
  // The scene and the modes: the beam's first frequency, (pi / (2 l^2)) sqrt(EI / m) for a
  // pinned beam, 4.53 Hz here; the FE value of 10 consistent elements is within 1e-4 of it
  // (Hermite elements converge as h^4: (1/10)^4 relative), so its 4 digits are those.
  const double f1 = std::numbers::pi / (2 * 100.0) * std::sqrt(2.0e11 * 1.0e-4 / (7800.0 * 0.01));
  BOOST_TEST(lineStarting(md, "| 1 | " + g4(f1) + " |") != "");
  BOOST_TEST(md.find("| structure | type = \"beam\"") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(a_report_of_an_unfinished_sweep_is_an_error) {
  const fs::path dir = fs::path(FLEXTRACK_BINARY_DIR) / "study_report_test" / "empty";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Study st = parseStudy(kStudy, "study.json");
  try {
    writeStudyReport(st, dir.string(), false);
    BOOST_ERROR("no error for a sweep without cases.csv");
  } catch (const InputError& e) {
    BOOST_TEST(std::string(e.what()).find("cases.csv") != std::string::npos);
    BOOST_TEST(std::string(e.what()).find("has not finished") != std::string::npos);
  }
  BOOST_TEST(!fs::exists(dir / "report.md"));
}
