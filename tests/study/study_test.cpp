// Studies and sweeps (study.hpp, study_sweep.hpp, case_envelope.hpp; `flextrack sweep`).
// The sweep is checked against an independent path: `flextrack run` of each case's scene on
// its own model (built from scratch, not shared); tables of different thread counts, of a
// killed and resumed sweep, of merged shards and of MPI ranks against the uninterrupted one,
// byte for byte (the cells are shortest round-trip numbers, so equal text = equal doubles).

#include <boost/test/unit_test.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <map>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <sstream>
#include <sys/wait.h>

#include "common/text_detail.hpp"
#include "flextrack/simulation/case_envelope.hpp"
#include "flextrack/report/output.hpp"
#include "flextrack/report/run_report.hpp"
#include "flextrack/study/study.hpp"
#include "flextrack/study/study_sweep.hpp"

using namespace flextrack;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const std::string kModels = std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models";
const fs::path kWork = fs::path(FLEXTRACK_BINARY_DIR) / "study_test";

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path writeFile(const std::string& name, const std::string& text) {
  fs::create_directories(kWork);
  const fs::path p = kWork / name;
  std::ofstream(p) << text;
  return p;
}

/// Example 1 (the paper's pinned beam, 40 elements, 12 modes) with 200 steps: alpha x mu,
/// 3 x 2 = 6 cases, two models (mu changes the vehicle mass, alpha only the speed).
std::string smallStudy() {
  return R"({"scene": ")" + kModels + R"(/example1_alpha0.25_mu0.2_gamma0.json",
    "axes": [{"key": "nondimensional.alpha", "from": 0.1, "to": 0.3, "step": 0.1},
             {"key": "nondimensional.mu", "values": [0.1, 0.5]},
             {"key": "integrator.steps", "values": [200]},
             {"key": "output.samples", "values": [100]}]})";
}

std::string g_last_out;  ///< stdout of the last sweepTable run

struct Cmd {
  int code = -1;
  std::string out, err;
};

Cmd sh(const std::string& args, const std::string& env = "") {
  const char* exe = std::getenv("FLEXTRACK_CLI");
  BOOST_REQUIRE_MESSAGE(exe != nullptr, "FLEXTRACK_CLI is not set (tests/cmake/sweep.cmake)");
  fs::create_directories(kWork);
  const std::string cmd = env + " " + std::string(exe) + " " + args + " > " + (kWork / "o.txt").string() + " 2> " +
                          (kWork / "e.txt").string();
  const int rc = std::system(cmd.c_str());
  Cmd c;
  c.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  c.out = readText(kWork / "o.txt");
  c.err = readText(kWork / "e.txt");
  return c;
}

/// Run the small study into a fresh kWork/NAME with extra options; return the table text.
std::string sweepTable(const std::string& name, const std::string& options, const std::string& env = "") {
  const fs::path study = writeFile("small.json", smallStudy());
  fs::remove_all(kWork / name);
  const Cmd c = sh("sweep " + study.string() + " --out " + (kWork / name).string() + " --quiet " + (name == "whole" ? "" : "--no-plots ") + options, env);
  BOOST_TEST_MESSAGE(c.out << c.err);
  BOOST_REQUIRE_MESSAGE(c.code == 0, "sweep " << options << " exit " << c.code << ": " << c.err);
  g_last_out = c.out;
  return readText(kWork / name / "cases.csv");
}

/// cases.csv as rows of name -> cell (the library's own field splitter: quoted fields, "" escapes).
std::vector<std::map<std::string, std::string>> readTable(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> lines;
  std::string line;
  while (std::getline(in, line)) {
    lines.push_back(detail::csvFields(line));
  }
  std::vector<std::map<std::string, std::string>> rows;
  for (std::size_t r = 1; r < lines.size(); ++r) {
    std::map<std::string, std::string> m;
    for (std::size_t c = 0; c < lines[0].size() && c < lines[r].size(); ++c) m[lines[0][c]] = lines[r][c];
    rows.push_back(m);
  }
  return rows;
}

}  // namespace

BOOST_AUTO_TEST_CASE(ranges_are_rounded_and_end_on_to) {
  const Study st = parseStudy(R"({"scene": {}, "axes": [
      {"key": "a", "from": 0.05, "to": 1, "step": 0.05},
      {"key": "b", "from": 1, "to": 100, "count": 3, "spacing": "log"},
      {"key": "c", "from": 0, "to": 1, "count": 5}]})", "s.json");
  BOOST_REQUIRE_EQUAL(st.axes[0].values.size(), 20u);
  BOOST_TEST(st.axes[0].values[2] == "0.15");  // 0.05 + 2 x 0.05 = 0.15000000000000002 unrounded
  BOOST_TEST(st.axes[0].values[19] == "1.0");
  BOOST_TEST(st.axes[1].values[1] == "10.0");
  BOOST_TEST(st.axes[1].values[2] == "100.0");
  BOOST_TEST(st.axes[2].values[1] == "0.25");
  BOOST_TEST(caseCount(st) == 20u * 3u * 5u);
  // Grid order: the last axis fastest.
  const std::vector<std::size_t> v = caseValueIndices(st, 5 * 3 + 5 + 2);  // a = 1, b = 1, c = 2
  BOOST_TEST((v == std::vector<std::size_t>{1, 1, 2}));
}

BOOST_AUTO_TEST_CASE(bad_studies_are_refused_at_parse) {
  auto refused = [](const std::string& text, const std::string& expect) {
    try {
      parseStudy(text, "s.json");
    } catch (const InputError& e) {
      BOOST_TEST_MESSAGE(e.what());
      BOOST_CHECK_MESSAGE(std::string(e.what()).find(expect) != std::string::npos, e.what() << " lacks " << expect);
      return;
    }
    BOOST_ERROR("not refused: " << text);
  };
  refused(R"({"scene": {}, "axes": [{"key": "a", "values": []}]})", "s.json:axes[0].values: found an empty list");
  refused(R"({"scene": {}, "axes": [{"key": "a", "from": 0, "to": 1, "step": 0}]})", "axes[0].step");
  refused(R"({"scene": {}, "axes": [{"key": "a", "from": 1, "to": 0, "step": 0.1}]})", "axes[0].to");
  refused(R"({"scene": {}, "axes": []})", "s.json:axes");
  refused(R"({"scene": {}, "axis": []})", "did you mean \"axes\"");
  // An unknown key with no near valid one gets the list of the valid keys, as in a scene.
  refused(R"({"scene": {}, "axes": [{"key": "a", "values": [1], "label": "m"}]})",
          "s.json:axes[0].label: unknown key \"label\"; valid keys here: \"key\", \"values\", \"from\"");
  refused(R"({"scene": {}, "axes": [{"key": "a", "values": [1]}, {"key": "b", "values": [1, 2]}], "combine": "zip"})",
          "zipped axes need as many values");
  refused(R"({"scene": {"x": [1, 2]}, "axes": [{"key": "x.5", "values": [1]}]})",
          "axes[0].key: \"x.5\": index 5 is past the end of \"x\"");
  refused(R"({"scene": {"x": 3}, "axes": [{"key": "x.y", "values": [1]}]})", "\"x\" is 3, which has no key \"y\"");
}

// docs/studies.md: axis values are any JSON values, null included (it becomes the scene's
// null: here wheel 1's default constraint, every translation), and a "merge" axis patches an
// object (RFC 7386: keys set, a null key removed, the others kept).
BOOST_AUTO_TEST_CASE(axis_values_may_be_null_and_merge_patches_an_object) {
  const std::string scene = R"({
    "structure": {"type": "beam", "length": 10.0, "elements": 10, "E": 2.0e11, "A": 0.01,
                  "I": 1.0e-4, "rho": 7800.0, "modes": 4},
    "vehicle": {"type": "wheels", "masses": [50, 50], "offsets": [0, -1],
                "constrain": [["along", "normal"], ["normal"]]},
    "motion": {"type": "constant_speed", "speed": 10.0},
    "loads": {"gravity": [0.0, -9.81]},
    "integrator": {"dt": 1e-3},
    "time": {"end": 0.5}})";
  const Study st = parseStudy(R"({"scene": )" + scene + R"(,
      "axes": [{"key": "vehicle.constrain.1", "values": [null, ["normal"]]},
               {"key": "motion", "merge": true, "values": [{"speed": 5.0, "s0": null}, {"s0": -1.0}]}]})",
                              "s.json");
  BOOST_TEST_REQUIRE(caseCount(st) == 4u);
  const Scene c0 = caseScene(st, 0), c3 = caseScene(st, 3);
  // Case 0: wheel 1 back to the default (all translations), the speed patched to 5 m/s.
  BOOST_TEST(c0.model.wheels[1].constrained[0]);
  BOOST_TEST(c0.model.wheels[1].constrained[1]);
  BOOST_TEST(c0.run.motion->s(1.0) == 5.0);
  // Case 3: wheel 1 rolls (free along x), the speed kept at 10 m/s and s0 set to -1 m.
  BOOST_TEST(!c3.model.wheels[1].constrained[0]);
  BOOST_TEST(c3.model.wheels[1].constrained[1]);
  BOOST_TEST(c3.run.motion->s(1.0) == 9.0);
  BOOST_TEST(json::parse(caseSceneText(st, 0))["vehicle"]["constrain"][1].is_null());
}

BOOST_AUTO_TEST_CASE(a_bad_case_is_an_error_before_any_case_runs) {
  // Case 3 of 4 has alpha = -0.5: planSweep refuses the study naming the axis, the value and
  // the case, with the scene reader's own message.
  const Study st = parseStudy(R"({"scene": ")" + kModels + R"(/example1.json",
      "axes": [{"key": "nondimensional.alpha", "values": [0.1, 0.2, 0.3, -0.5]}]})", "s.json");
  try {
    planSweep(st, 2);
    BOOST_ERROR("not refused");
  } catch (const InputError& e) {
    const std::string w = e.what();
    BOOST_TEST_MESSAGE(w);
    BOOST_TEST(w.find("s.json:axes[0]: key \"nondimensional.alpha\", value -0.5, case 3") != std::string::npos);
    BOOST_TEST(w.find("nondimensional.alpha: found -0.5") != std::string::npos);
  }
  // A misspelt key below an existing section: the scene reader's suggestion reaches the user.
  const Study typo = parseStudy(R"({"scene": ")" + kModels + R"(/example1.json",
      "axes": [{"key": "structure.damping.modal_ratoi", "values": [0.01]}]})", "s.json");
  try {
    planSweep(typo, 1);
    BOOST_ERROR("not refused");
  } catch (const InputError& e) {
    BOOST_TEST_MESSAGE(e.what());
    BOOST_TEST(std::string(e.what()).find("s.json:axes[0]: key \"structure.damping.modal_ratoi\"") != std::string::npos);
    BOOST_TEST(std::string(e.what()).find("modal_ratio") != std::string::npos);
  }
}

BOOST_AUTO_TEST_CASE(run_keys_share_a_model_and_model_keys_do_not) {
  // alpha sets the speed (a run key), mu the vehicle mass (a model key): 2 models for 6 cases.
  const SweepPlan p = planSweep(parseStudy(smallStudy(), "small.json"), 2);
  BOOST_TEST(p.groups.size() == 2u);
  BOOST_TEST(p.structures == 1u);  // one beam: the second model takes the first one's modes
  for (const ModelGroup& g : p.groups) BOOST_TEST(g.cases == 3u);
  for (std::size_t i = 0; i < 6; ++i) BOOST_TEST(p.group[i] == i % 2);  // mu is the fastest axis
  // A speed sweep with a fixed end time: the rails' rigid exit length grows with the speed
  // (the scene reader sizes it), yet the cases share one model, with the longest exit.
  const SweepPlan q = planSweep(parseStudy(R"({"scene": ")" + kModels + R"(/example1.json",
      "axes": [{"key": "nondimensional.alpha", "values": [0.1, 0.4]}, {"key": "time.end", "values": [0.6]}]})",
                                           "s.json"),
                                1);
  BOOST_TEST(q.groups.size() == 1u);
  const double e0 = caseScene(q.study, 0).model.rails[0].exit_length;
  const double e1 = caseScene(q.study, 1).model.rails[0].exit_length;
  BOOST_TEST(e1 > e0);
  BOOST_TEST(q.groups[0].exit[0] == e1);
  // Damping of the structure is a model key.
  const SweepPlan d = planSweep(parseStudy(R"({"scene": ")" + kModels + R"(/example1.json",
      "axes": [{"key": "structure.damping.modal_ratio", "values": [0.0, 0.02]}]})", "s.json"), 1);
  BOOST_TEST(d.groups.size() == 2u);
  BOOST_TEST(d.structures == 1u);  // damping is applied to the modes, not part of them
}

BOOST_AUTO_TEST_CASE(envelope_agrees_with_column_maxima) {
  // columnMaxima (output.cpp) is the summary's own, separate scan of the history.
  RunResult r;
  r.columns = {"t [s]", "tau [-]", "s [m]", "w [m]", "F_w0_x [N]", "F_w0_y [N]"};
  for (int i = 0; i < 50; ++i) {
    Eigen::VectorXd row(6);
    const double t = 0.01 * i;
    row << t, t, 3 * t, std::sin(7 * t) * std::exp(-t), 0.0, -1000 + 1500 * std::sin(9 * t);
    r.rows.push_back(row);
  }
  const CaseEnvelope env = envelopeOf(r, Eigen::Vector3d(0, -9.81, 0), 2);
  const std::vector<ColumnMaximum> cm = columnMaxima(r);
  BOOST_REQUIRE_EQUAL(env.columns.size(), 5u);  // every column but t
  BOOST_TEST(env.rows == 50);
  BOOST_TEST(env.t_first == 0.0);
  BOOST_TEST(env.t_last == 0.49);
  for (const ColumnEnvelope& e : env.columns) {
    const auto it = std::find_if(cm.begin(), cm.end(), [&](const ColumnMaximum& m) { return m.column == e.column; });
    BOOST_REQUIRE(it != cm.end());
    BOOST_TEST(e.max == it->max);
    BOOST_TEST(e.t_max == it->t_max);
    BOOST_TEST(e.min == it->min);
    BOOST_TEST(e.s_min == 3 * it->t_min);
    BOOST_TEST(e.abs_max == it->abs_max);
    BOOST_TEST(e.t_abs == it->t);
  }
  BOOST_REQUIRE_EQUAL(env.wheels.size(), 1u);
  // Normal force = F . g/|g| = -F_y: smallest where F_y is largest, 500 N of tension there.
  BOOST_TEST(env.has_wheel_force);
  BOOST_TEST(env.min_wheel_force == -cm[4].max);
  BOOST_TEST(env.liftOff());
}

// A sweep case keeps no rows: its summary, DAF, wheel-force notes and table row come from the
// run loop's EnvelopeRecorder. Against the independent path, the history of the same run
// (both recorders on one run, so that the wall time is the same): summary.json text equal,
// report numbers and notes equal.
BOOST_AUTO_TEST_CASE(a_summary_from_the_envelope_is_the_summary_from_the_history) {
  // example1: gravity, wheel forces and a rail probe (DAF); extreme/heavy_mu10: a contact
  // force that falls below 10 % (a wheel-force note); example2: no gravity (no wheels kept).
  for (const std::string name : {"example1.json", "extreme/heavy_mu10.json", "example2_alpha0.2_mu1.json"}) {
    const bool gravity = name != "example2_alpha0.2_mu1.json";
    const Scene scene = loadScene(kModels + "/" + name);
    const ReducedModel model(scene.model);
    HistoryRecorder history;
    EnvelopeRecorder extremes;
    RunResult with_rows = simulate(model, scene.run, {&extremes, &history});
    BOOST_REQUIRE_MESSAGE(with_rows.ok, with_rows.message);
    BOOST_REQUIRE(with_rows.rows.size() > 100);
    RunResult no_rows = with_rows;
    no_rows.rows.clear();
    const CaseEnvelope env = envelopeOf(extremes, no_rows.columns);
    const CaseEnvelope from_rows = envelopeOf(with_rows, scene.model.gravity, scene.model.structure.dim);
    BOOST_REQUIRE_EQUAL(env.wheels.size(), from_rows.wheels.size());
    BOOST_TEST(env.wheels.empty() == !gravity);
    for (std::size_t k = 0; k < env.wheels.size(); ++k) {
      BOOST_TEST(env.wheels[k].min_normal == from_rows.wheels[k].min_normal);
      BOOST_TEST(env.wheels[k].t == from_rows.wheels[k].t);
    }
    BOOST_TEST(env.min_wheel_force == from_rows.min_wheel_force);
    const RunReport a = reportRun(scene, model, with_rows), b = reportRun(scene, model, no_rows, env);
    BOOST_TEST(a.warnings == b.warnings);
    BOOST_TEST(a.static_lines == b.static_lines);
    BOOST_REQUIRE_EQUAL(a.extra.numbers.size(), b.extra.numbers.size());
    bool has_daf = false;
    for (std::size_t i = 0; i < a.extra.numbers.size(); ++i) {
      BOOST_TEST(a.extra.numbers[i].first == b.extra.numbers[i].first);
      BOOST_TEST(a.extra.numbers[i].second == b.extra.numbers[i].second);
      has_daf = has_daf || a.extra.numbers[i].first.find("DAF") != std::string::npos;
    }
    BOOST_TEST(has_daf == gravity);  // both gravity scenes have a rail-point probe
    if (name == "extreme/heavy_mu10.json") BOOST_TEST(!b.warnings.empty());  // the wheel-force notes
    BOOST_TEST(summaryJsonText(with_rows, a.extra) == summaryJsonText(no_rows, b.extra, env));
  }
}

BOOST_AUTO_TEST_CASE(sweep_rows_equal_separate_runs) {
  const std::string table = sweepTable("whole", "--jobs 2");
  const auto rows = readTable(kWork / "whole" / "cases.csv");
  BOOST_REQUIRE_EQUAL(rows.size(), 6u);
  // Reuse: 2 models for 6 cases (alpha is a run key), one eigen-solve of the beam for both.
  BOOST_TEST(g_last_out.find("built 2 reduced model(s) with 1 structure eigen-solve(s)") != std::string::npos);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const fs::path cdir = kWork / "whole" / "cases" / ("000" + std::to_string(i));
    const fs::path rdir = kWork / ("run" + std::to_string(i));
    fs::remove_all(rdir);
    const Cmd c = sh("run " + (cdir / "scene.json").string() + " --out " + rdir.string());
    BOOST_REQUIRE_MESSAGE(c.code == 0, c.err);
    json run = json::parse(readText(rdir / "summary.json"));
    json swp = json::parse(readText(cdir / "summary.json"));
    // The whole summary is the one `flextrack run` writes, but for the timings.
    for (json* j : {&run, &swp}) {
      j->erase("wall_seconds");
      j->erase("build_seconds");
      j->erase("build_peak_rss_mb");  // a measurement of the process, as the timings
      j->erase("scene");
    }
    BOOST_CHECK_MESSAGE(run == swp, "case " << i << " summary differs from flextrack run's");
    const auto& row = rows[i];
    BOOST_TEST(row.at("status") == "ok");
    for (const auto& [col, m] : run.at("maxima").items()) {
      if (col == "tau [-]" || col == "s [m]") continue;
      BOOST_TEST(std::stod(row.at(col + " max")) == m.at("max").get<double>());
      BOOST_TEST(std::stod(row.at(col + " min")) == m.at("min").get<double>());
      BOOST_TEST(std::stod(row.at(col + " max t [s]")) == m.at("t_max [s]").get<double>());
    }
    const std::string daf = "midspan: DAF max|w - w_self| / max_s|w_vehicle,static(s)|";
    BOOST_TEST(std::stod(row.at(daf)) == run.at("scene_info").at(daf).get<double>());
    BOOST_TEST(row.at("lift-off") == "no");
  }
  BOOST_TEST(fs::exists(kWork / "whole" / "plots" / "midspan_m_peak.png"));
}

// A study plot of a probe's peak (with a limit line) replaces the default plot of that column:
// before, both were drawn to the same file and "wrote .../midspan_m_peak.png" was printed twice.
BOOST_AUTO_TEST_CASE(a_study_plot_replaces_the_default_plot_of_its_column) {
  std::string text = smallStudy();
  text.insert(text.rfind('}'), R"(, "plots": [{"column": "midspan [m] peak", "limit": 0.005, "limit_label": "L/2000"}])");
  const fs::path study = writeFile("limit.json", text);
  fs::remove_all(kWork / "limit");
  const Cmd c = sh("sweep " + study.string() + " --out " + (kWork / "limit").string() + " --quiet --jobs 2");
  BOOST_REQUIRE_MESSAGE(c.code == 0, c.err);
  if (c.err.find("gnuplot is not on PATH") != std::string::npos) {
    BOOST_TEST_MESSAGE("gnuplot not on PATH: no plots to check");
    return;
  }
  std::vector<std::string> wrote;
  std::istringstream lines(c.out);
  for (std::string l; std::getline(lines, l);)
    if (l.rfind("wrote ", 0) == 0 && l.find(".png") != std::string::npos) wrote.push_back(l);
  std::vector<std::string> unique = wrote;
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
  BOOST_TEST(unique.size() == wrote.size(), "a plot file written twice:\n" << c.out);
  BOOST_TEST(readText(kWork / "limit" / "plots" / "midspan_m_peak.gp").find("L/2000") != std::string::npos);
}

// A misspelt plot column is an input error once the first case of each model has run, not a
// note after every case: the small study has 6 cases in 2 model groups, so at most 2 run.
BOOST_AUTO_TEST_CASE(a_misspelt_plot_column_stops_the_sweep_after_the_first_cases) {
  std::string text = smallStudy();
  text.insert(text.rfind('}'), R"(, "plots": [{"column": "midspan [m] peek", "limit": 0.005}])");
  const fs::path study = writeFile("misspelt.json", text);
  fs::remove_all(kWork / "misspelt");
  const Cmd c = sh("sweep " + study.string() + " --out " + (kWork / "misspelt").string() + " --quiet --jobs 1");
  BOOST_TEST(c.code == 2, c.err);
  BOOST_TEST(c.err.find("plots[0].column") != std::string::npos, c.err);
  BOOST_TEST(c.err.find("did you mean \"midspan [m] peak\"") != std::string::npos, c.err);
  BOOST_TEST(!fs::exists(kWork / "misspelt" / "cases.csv"));
  std::size_t done = 0;
  for (const auto& e : fs::directory_iterator(kWork / "misspelt" / "cases"))
    if (fs::exists(e.path() / "row.json")) ++done;
  BOOST_TEST(done <= 2u);  // the first case of each of the 2 models, not all 6
  // The same over 2 MPI ranks (when the tool was built with it): rank 0 runs the first cases.
  if (const char* mpirun = std::getenv("FLEXTRACK_MPIRUN"); mpirun && *mpirun) {
    fs::remove_all(kWork / "misspelt_mpi");
    const std::string cmd = std::string(mpirun) + " --allow-run-as-root --oversubscribe -np 2 " +
                            std::getenv("FLEXTRACK_CLI") + " sweep " + study.string() + " --out " +
                            (kWork / "misspelt_mpi").string() + " --quiet > " + (kWork / "mpi.txt").string() + " 2>&1";
    const int rc = std::system(cmd.c_str());
    BOOST_TEST((WIFEXITED(rc) ? WEXITSTATUS(rc) : -1) == 2, readText(kWork / "mpi.txt"));
    BOOST_TEST(readText(kWork / "mpi.txt").find("plots[0].column") != std::string::npos, readText(kWork / "mpi.txt"));
    BOOST_TEST(!fs::exists(kWork / "misspelt_mpi" / "cases.csv"));
  }
  // Corrected, the same directory resumes: the cases already run are kept.
  text.replace(text.find("peek"), 4, "peak");
  writeFile("misspelt.json", text);
  const Cmd r = sh("sweep " + study.string() + " --out " + (kWork / "misspelt").string() + " --quiet --jobs 1 --resume");
  BOOST_TEST(r.code == 0, r.err);
  BOOST_TEST(r.out.find("; 4 to run") != std::string::npos, r.out);
  BOOST_TEST(fs::exists(kWork / "misspelt" / "cases.csv"));
}

BOOST_AUTO_TEST_CASE(tables_are_identical_for_any_way_of_running) {
  const std::string whole = sweepTable("j1", "--jobs 1");
  BOOST_TEST(sweepTable("j2", "--jobs 2") == whole);

  // Killed after 2 cases (the hook stops the process dead, mid-way through the others):
  // no table, then --resume runs only the missing cases and gives the same table.
  const fs::path study = kWork / "small.json";
  fs::remove_all(kWork / "killed");
  const std::string out = " --out " + (kWork / "killed").string() + " --quiet --no-plots --jobs 2";
  Cmd c = sh("sweep " + study.string() + out, "FLEXTRACK_SWEEP_STOP_AFTER=2");
  BOOST_TEST(c.code != 0);
  BOOST_TEST(!fs::exists(kWork / "killed" / "cases.csv"));
  c = sh("sweep " + study.string() + out);
  BOOST_TEST(c.code == 2);  // without --resume a started sweep is not overwritten
  BOOST_TEST(c.err.find("--resume") != std::string::npos);
  c = sh("sweep " + study.string() + out + " --resume");
  BOOST_REQUIRE_MESSAGE(c.code == 0, c.err);
  BOOST_TEST(c.out.find("6 cases, 2 reduced model(s) of 1 structure(s); 4 to run") != std::string::npos);
  BOOST_TEST(readText(kWork / "killed" / "cases.csv") == whole);
  for (const auto& e : fs::directory_iterator(kWork / "killed" / "cases"))
    BOOST_TEST(e.path().filename().string().find(".tmp.") == std::string::npos);

  // A study whose scene is relative to it, started by its absolute path and resumed by its
  // name from its folder, is the same study: it resumes, with nothing to run.
  {
    std::string text = smallStudy();
    const std::string abs_scene = kModels + "/example1_alpha0.25_mu0.2_gamma0.json";
    text.replace(text.find(abs_scene), abs_scene.size(), fs::relative(abs_scene, kWork).string());
    const fs::path rel = writeFile("small_rel.json", text);
    fs::remove_all(kWork / "rel");
    const std::string ro = " --out " + (kWork / "rel").string() + " --quiet --no-plots --jobs 2";
    BOOST_REQUIRE(sh("sweep " + rel.string() + ro).code == 0);
    c = sh("sweep small_rel.json" + ro + " --resume", "cd " + kWork.string() + " &&");
    BOOST_TEST(c.code == 0, c.err);
    BOOST_TEST(c.out.find("; 0 to run") != std::string::npos, c.out);
    BOOST_TEST(readText(kWork / "rel" / "cases.csv") == whole);
  }
  // A row file cut short by something outside the sweep: --resume runs that case again and
  // says so; the table is the same.
  {
    const fs::path row = kWork / "killed" / "cases" / "0003" / "row.json";
    const std::string text = readText(row);
    std::ofstream(row, std::ios::trunc) << text.substr(0, text.size() / 2);
    c = sh("sweep " + study.string() + out + " --resume");
    BOOST_REQUIRE_MESSAGE(c.code == 0, c.err);
    BOOST_TEST(c.err.find("flextrack: warning: " + row.string() + ": cannot be read (") != std::string::npos, c.err);
    BOOST_TEST(c.err.find("): case 3 runs again") != std::string::npos, c.err);
    BOOST_TEST(c.out.find("; 1 to run") != std::string::npos, c.out);
    BOOST_TEST(readText(kWork / "killed" / "cases.csv") == whole);
  }

  // Two shards into one directory, merged; a merge with a shard missing writes no table.
  fs::remove_all(kWork / "shards");
  const std::string so = " --out " + (kWork / "shards").string() + " --quiet --no-plots --jobs 1";
  BOOST_REQUIRE(sh("sweep " + study.string() + so + " --shard 1/2").code == 0);
  c = sh("sweep --merge " + (kWork / "shards").string() + " --no-plots");
  BOOST_TEST(c.code == 1);
  BOOST_TEST(c.err.find("3 of 6 cases are missing (cases 0, 2, 4)") != std::string::npos);
  BOOST_TEST(!fs::exists(kWork / "shards" / "cases.csv"));
  BOOST_REQUIRE(sh("sweep " + study.string() + so + " --shard slurm/2", "SLURM_ARRAY_TASK_ID=3 SLURM_ARRAY_TASK_MIN=3")
                    .code == 0);
  BOOST_REQUIRE(sh("sweep --merge " + (kWork / "shards").string() + " --no-plots").code == 0);
  BOOST_TEST(readText(kWork / "shards" / "cases.csv") == whole);

  // MPI, 2 ranks (when the tool was built with it: tests/cmake/sweep.cmake sets the launcher).
  if (const char* mpirun = std::getenv("FLEXTRACK_MPIRUN"); mpirun && *mpirun) {
    fs::remove_all(kWork / "mpi");
    const char* exe = std::getenv("FLEXTRACK_CLI");
    const std::string cmd = std::string(mpirun) + " --allow-run-as-root --oversubscribe -np 2 " + exe + " sweep " +
                            study.string() + " --out " + (kWork / "mpi").string() + " --quiet --no-plots > " +
                            (kWork / "mpi.txt").string() + " 2>&1";
    const int rc = std::system(cmd.c_str());
    BOOST_REQUIRE_MESSAGE(rc == 0, readText(kWork / "mpi.txt"));
    BOOST_TEST(readText(kWork / "mpi.txt").find("on 2 MPI ranks") != std::string::npos);
    BOOST_TEST(readText(kWork / "mpi" / "cases.csv") == whole);
  } else {
    BOOST_TEST_MESSAGE("MPI not built: the 2-rank comparison is skipped");
  }
}

BOOST_AUTO_TEST_CASE(a_failing_case_is_a_failed_row_and_a_non_zero_exit) {
  // The adaptive RK45 limited to 3 steps gives up (as cli_tests' fails.json): that case fails,
  // the other completes, the table holds both and the sweep exits 1.
  const fs::path study = writeFile("fails.json", R"({"scene": {
      "structure": {"type": "beam", "length": 10.0, "elements": 10, "E": 2e11, "A": 0.01,
                    "I": 1e-4, "rho": 7800, "modes": 6},
      "vehicle": {"type": "point_mass", "mass": 100},
      "motion": {"type": "constant_speed", "speed": 10},
      "loads": {"gravity": [0, -9.81]},
      "integrator": {"type": "rk45", "dt": 1e-4, "max_steps": 3},
      "time": {"end": "exit"},
      "output": {"samples": 50, "probes": [{"label": "mid", "rail": 0, "fraction": 0.5}]}},
    "axes": [{"key": "integrator.max_steps", "values": [100000, 3]}]})");
  fs::remove_all(kWork / "fails");
  const Cmd c = sh("sweep " + study.string() + " --out " + (kWork / "fails").string() + " --quiet --no-plots --jobs 2");
  BOOST_TEST(c.code == 1);
  BOOST_TEST(c.err.find("1 case(s) failed") != std::string::npos);
  const auto rows = readTable(kWork / "fails" / "cases.csv");
  BOOST_REQUIRE_EQUAL(rows.size(), 2u);
  BOOST_TEST(rows[0].at("status") == "ok");
  BOOST_TEST(rows[1].at("status") == "failed");
  BOOST_TEST(!rows[1].at("message").empty());
  BOOST_TEST_MESSAGE("failed row message: " << rows[1].at("message"));
  const json s1 = json::parse(readText(kWork / "fails" / "cases" / "0001" / "summary.json"));
  BOOST_TEST(s1.at("complete").get<bool>() == false);
}

namespace {

/// Midspan DAF of a moving force crossing an undamped pinned beam, from the modal series
/// (Fryba 1972, Sec. 1.3): w(l/2, t) / (P l^3 / 48 EI) = (96 / pi^4) sum over odd n of
/// sin(n pi / 2) / (n^4 (1 - (alpha/n)^2)) [sin(n pi tau) - (alpha/n) sin(n^2 pi tau / alpha)],
/// tau = v t / l in [0, 1]; the largest |value| over 4000 instants of the crossing (the
/// sampling misses the peak by (pi / (4000 alpha))^2 / 8 = 5e-6 at most for alpha >= 0.25).
double movingForceDaf(double alpha) {
  const double pi = 3.14159265358979323846;
  double best = 0;
  for (int k = 0; k <= 4000; ++k) {
    const double tau = k / 4000.0;
    double s = 0;
    for (int n = 1; n < 200; n += 2) {  // the tail past n = 200 is below 1e-9
      const double a = alpha / n;
      s += std::sin(n * pi / 2) / (std::pow(n, 4) * (1 - a * a)) *
           (std::sin(n * pi * tau) - a * std::sin(n * n * pi * tau / alpha));
    }
    best = std::max(best, std::abs(96 / std::pow(pi, 4) * s));
  }
  return best;
}

}  // namespace

BOOST_AUTO_TEST_CASE(daf_chart_moving_force_curve_matches_the_series) {
  // The mu = 0 curve of reference_models/studies/daf_moving_mass.json at three alphas, through
  // the library's sweep (plan, shared model, threads, table). Tolerance 1e-3 of the DAF: the
  // 400 output samples miss the peak by at most (pi dtau / alpha)^2 / 8 = 1.2e-4 at alpha =
  // 0.25 (the free-vibration term is the fastest), the 12 kept modes drop the series from
  // n = 13 on, sum 1/n^4 over odd n >= 13 ~ 1.2e-4 of the static value, and 4000
  // generalized-alpha steps give a phase error (omega_1 dt)^2 / 12 ~ 1e-6.
  const std::string text = readText(fs::path(kModels) / "studies" / "daf_moving_mass.json");
  nlohmann::ordered_json st = nlohmann::ordered_json::parse(text);
  st["axes"] = nlohmann::ordered_json::parse(R"([{"key": "nondimensional.alpha", "values": [0.25, 0.5, 0.75]},
      {"key": "nondimensional", "merge": true, "values": [{"mu": 0, "load_mu": 0.1}]}])");
  const Study study = parseStudy(st.dump(), (kWork / "closed.json").string());
  const SweepPlan plan = planSweep(study, 2);
  BOOST_TEST(plan.groups.size() == 1u);
  const fs::path dir = kWork / "closed";
  fs::remove_all(dir);
  const std::vector<std::size_t> todo = prepareSweepDir(plan, dir.string(), shardCases(3, 0, 1), false);
  SweepProgress quiet(todo.size(), false);
  BOOST_TEST(runCasesThreaded(plan, todo, 2, dir.string(), quiet) == 0u);
  const TableOutcome t = writeSweepTable(study, dir.string(), false);
  BOOST_REQUIRE(t.missing.empty());
  const auto rows = readTable(t.table);
  const std::string daf = "midspan: DAF max|w - w_self| / max_s|w_vehicle,static(s)|";
  for (const auto& r : rows) {
    const double alpha = std::stod(r.at("nondimensional.alpha"));
    const double expect = movingForceDaf(alpha), got = std::stod(r.at(daf));
    BOOST_TEST_MESSAGE("alpha " << alpha << ": DAF " << got << ", series " << expect);
    BOOST_TEST(std::abs(got - expect) < 1e-3 * expect);
  }
}

// The track irregularity is part of the model (ModelSpec::irregularity): a sweep over the
// profile's amplitude builds one model per profile (the structure's modes shared), and a
// speed sweep over a random profile with a given period (`length`) shares one model, the
// same profile at every speed.
BOOST_AUTO_TEST_CASE(cases_on_different_tracks_do_not_share_a_model) {
  const SweepPlan a = planSweep(parseStudy(R"({"scene": ")" + kModels + R"(/irregularity_beam.json",
      "axes": [{"key": "track.irregularity.components.0.amplitude", "values": [0.001, 0.002, 0.003]}]})", "s.json"), 1);
  BOOST_TEST(a.groups.size() == 3u);
  BOOST_TEST(a.structures == 1u);
  const SweepPlan b = planSweep(parseStudy(R"({"scene": ")" + kModels + R"(/irregularity_beam.json",
      "axes": [{"key": "track.irregularity", "values": [{"type": "psd", "spectrum": "german_low", "wavelength_min": 1,
                "wavelength_max": 20, "seed": 4, "length": 300}]},
               {"key": "motion.speed", "values": [10, 20]}, {"key": "time.end", "values": [1.5]}]})", "s.json"), 1);
  BOOST_TEST(b.groups.size() == 1u);
  const Scene c0 = caseScene(b.study, 0), c1 = caseScene(b.study, 1);
  BOOST_TEST(c0.model.irregularity->rails[0].vertical->eval(7.3).r == c1.model.irregularity->rails[0].vertical->eval(7.3).r);
  // Without `length` the profile's period is max(the run's range + 2 m, 10 wavelength_max)
  // (17 m and 32 m here): the two speeds run on different profiles and must not share a model.
  const SweepPlan c = planSweep(parseStudy(R"({"scene": ")" + kModels + R"(/irregularity_beam.json",
      "axes": [{"key": "track.irregularity", "values": [{"type": "psd", "spectrum": "german_low", "wavelength_min": 0.5,
                "wavelength_max": 1.5, "seed": 4}]},
               {"key": "motion.speed", "values": [10, 20]}, {"key": "time.end", "values": [1.5]}]})", "s.json"), 1);
  BOOST_TEST(c.groups.size() == 2u);
  const Scene d0 = caseScene(c.study, 0), d1 = caseScene(c.study, 1);
  BOOST_TEST(d0.model.irregularity->rails[0].vertical->eval(7.3).r != d1.model.irregularity->rails[0].vertical->eval(7.3).r);
}

// A sweep over a rail's contact offset (rails[r].offset) builds one model per offset, all on the
// structure's one eigen-solve (the offset changes G, not the structure). The offset is hashed in
// the model digest; the wheel nodes, which sit on the running line, move with it too.
BOOST_AUTO_TEST_CASE(cases_with_different_contact_offsets_do_not_share_a_model) {
  const SweepPlan a = planSweep(parseStudy(R"({"scene": ")" + kModels + R"(/transporter3d_offset.json",
      "axes": [{"key": "rails.0.offset.normal", "values": [0.15, 0.3]}, {"key": "time.end", "values": [2.0]}]})", "s.json"), 1);
  BOOST_TEST(a.groups.size() == 2u);
  BOOST_TEST(a.structures == 1u);
  const Scene c0 = caseScene(a.study, 0), c1 = caseScene(a.study, 1);
  BOOST_TEST(c0.model.rails[0].offset.z() == 0.15);
  BOOST_TEST(c1.model.rails[0].offset.z() == 0.3);
}
