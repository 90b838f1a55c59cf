// What `flextrack run` prints and writes for an engineer to read, end to end (FLEXTRACK_CLI,
// tests/cmake/cli_summary.cmake): the velocity updates as one line of the run with each update
// in summary.json, the steps the integrator actually took, the plot script, and the wheel
// forces in one sign convention in history, summary and sweep table.

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <limits>
#include <string>
#include <vector>

#include "common/cli_run.hpp"
#include "common/csv_table.hpp"

namespace {

using flextrack::testing::Csv;
using flextrack::testing::readCsv;

/// The lines of `text` that contain `what`.
int linesContaining(const std::string& text, const std::string& what) {
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += line.find(what) != std::string::npos;
  return n;
}

/// A 20 m pinned beam (40 elements, 12 modes, 1 % damping) crossed at 40 m/s by `wheels`
/// masses of 2000 kg, 3 m apart, under gravity: every wheel enters and leaves the structure.
std::string wheelsScene(int wheels) {
  std::string masses, offsets;
  for (int k = 0; k < wheels; ++k) {
    masses += (k ? ", " : "") + std::string("2000.0");
    offsets += (k ? ", " : "") + std::to_string(-3.0 * k);
  }
  return R"({
  "structure": {"type": "beam", "length": 20.0, "elements": 40, "E": 2.1e11, "A": 0.1, "I": 0.01,
                "mass_per_length": 1000.0, "ends": "pinned-pinned", "modes": 12, "damping": {"modal_ratio": 0.01}},
  "vehicle": {"type": "wheels", "masses": [)" + masses + R"(], "offsets": [)" + offsets + R"(]},
  "motion": {"type": "constant_speed", "speed": 40.0},
  "loads": {"gravity": [0.0, -9.81]},
  "initial": {"type": "static"},
  "integrator": {"type": "generalized_alpha", "dt": 2e-4},
  "time": {"end": "exit"},
  "output": {"dt": 1e-3, "probes": [{"label": "mid", "rail": 0, "fraction": 0.5}], "energy": true}
})";
}

}  // namespace

// Six wheels entering and leaving make up to 12 velocity updates that matter. The run says so
// in one line (not one per update, nor a second line restating the same energies), and the
// summary lists each update: their number is velocity_jumps.count, and their energy changes
// and plastic losses sum to the run's totals (accumulated separately: the energy balance's
// W_jumps and the stepper's losses), to the round-off of a sum of a dozen terms of the
// kinetic energy (1e-9 relative covers it with margin). A plastic loss is >= 0 whatever the
// sign of the energy change (a rise is the travel's impulsive work, not a loss).
BOOST_AUTO_TEST_CASE(velocity_updates_are_one_line_and_listed_in_the_summary) {
  const cli_run::Result r = cli_run::run("run_output_test", "six_wheels", wheelsScene(6));
  BOOST_TEST_MESSAGE("stdout: " << r.out);
  BOOST_REQUIRE_EQUAL(r.exit_code, 0);
  BOOST_TEST(linesContaining(r.out, "velocity update") == 1);
  BOOST_TEST(linesContaining(r.out, "dissipates") == 0);  // a total that can rise is no loss
  const auto& vj = r.summary.at("velocity_jumps");
  BOOST_REQUIRE(vj.contains("events"));
  const auto& events = vj.at("events");
  BOOST_TEST(vj.at("count").get<long>() >= 6);
  BOOST_TEST(events.size() == vj.at("count").get<std::size_t>());
  double change = 0, loss = 0;
  int enters = 0, leaves = 0;
  for (const auto& e : events) {
    BOOST_TEST(e.at("t [s]").get<double>() >= 0);
    BOOST_TEST(e.at("plastic_loss [J]").get<double>() >= 0);
    change += e.at("kinetic_energy_change [J]").get<double>();
    loss += e.at("plastic_loss [J]").get<double>();
    const std::string where = e.at("where").get<std::string>();
    enters += where == "enters";
    leaves += where == "leaves";
    if (where != "element boundary or profile kink") BOOST_TEST(e.at("wheel").is_number_integer());
  }
  BOOST_TEST(enters + leaves >= 6);
  const double work = vj.at("work [J]").get<double>(), dissipated = vj.at("dissipated [J]").get<double>();
  BOOST_TEST(std::abs(change - work) <= 1e-9 * (std::abs(work) + dissipated));
  BOOST_TEST(std::abs(loss - dissipated) <= 1e-9 * dissipated);
  // The line names the totals with their signs: "a fall of" or "a rise of", "plastic loss".
  BOOST_TEST(linesContaining(r.out, work < 0 ? "a fall of" : "a rise of") == 1);
  BOOST_TEST(linesContaining(r.out, "plastic loss") == 1);
}

// The plot: the midspan deflection (about 2 mm) and the deflection 0.5 m from a support
// (sin(pi 0.5 / 20) / sin(pi / 2) = 0.078 of it, so more than 10 times smaller) are both in
// metres but do not share an axis; the wheel forces have theirs. Every axis label names a unit.
BOOST_AUTO_TEST_CASE(plot_has_an_axis_per_magnitude_and_units_on_every_axis) {
  std::string scene = wheelsScene(2);
  const std::string probes = R"("probes": [{"label": "mid", "rail": 0, "fraction": 0.5}])";
  scene.replace(scene.find(probes), probes.size(),
                R"("probes": [{"label": "mid", "rail": 0, "fraction": 0.5}, {"label": "near support", "rail": 0, "fraction": 0.025}])");
  const cli_run::Result r = cli_run::run("run_output_test", "plot", scene);
  BOOST_REQUIRE_EQUAL(r.exit_code, 0);
  namespace fs = std::filesystem;
  const fs::path out = fs::path(FLEXTRACK_BINARY_DIR) / "run_output_test" / "plot" / "out";
  const std::string plot = std::string(std::getenv("FLEXTRACK_CLI")) + " plot '" + out.string() + "' > /dev/null";
  BOOST_REQUIRE(std::system(plot.c_str()) == 0);
  BOOST_REQUIRE(fs::exists(out / "plot.png"));
  const std::string gp = cli_run::readText(out / "plot.gp");
  BOOST_TEST_MESSAGE("plot.gp:\n" << gp);
  std::istringstream in(gp);
  std::string line;
  int plots = 0, ylabels = 0;
  std::vector<std::string> panel_of_mid, panel_of_support;
  while (std::getline(in, line)) {
    if (line.rfind("plot ", 0) == 0) ++plots;
    if (line.rfind("set ylabel ", 0) == 0 || line.rfind("set xlabel ", 0) == 0) {
      ylabels += line.rfind("set ylabel ", 0) == 0;
      BOOST_TEST((line.find('[') != std::string::npos && line.find(']') != std::string::npos), line);
    }
    if (line.find("title \"mid [m]\"") != std::string::npos) panel_of_mid.push_back(std::to_string(plots));
    if (line.find("title \"near support [m]\"") != std::string::npos) panel_of_support.push_back(std::to_string(plots));
  }
  BOOST_TEST(plots == 3);  // two displacement axes and the wheel forces
  BOOST_TEST(ylabels == plots);
  BOOST_REQUIRE(panel_of_mid.size() == 1);
  BOOST_REQUIRE(panel_of_support.size() == 1);
  BOOST_TEST(panel_of_mid[0] != panel_of_support[0]);
  // gnuplot draws it without a warning (plot.log is kept only on failure: run it again).
  const std::string cmd = "cd '" + out.string() + "' && gnuplot plot.gp 2> gnuplot.err";
  BOOST_REQUIRE(std::system(cmd.c_str()) == 0);
  BOOST_TEST(cli_run::readText(out / "gnuplot.err").empty(), cli_run::readText(out / "gnuplot.err"));
}

// A sweep plot's limit line lies inside its y range, with a margin: here the peak midspan
// deflections of two speeds (a few mm, negative) against a limit of -0.05 m, far below them.
// gnuplot's own range would end near the data and leave the limit off the plot; the script's
// y range holds both, 8 % of their span beyond them on each side.
BOOST_AUTO_TEST_CASE(sweep_plot_range_holds_the_limit_with_a_margin) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(FLEXTRACK_BINARY_DIR) / "run_output_test" / "sweep";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "scene.json") << wheelsScene(2);
  const double limit = -0.05;
  std::ofstream(dir / "study.json") << R"({"scene": "scene.json",
    "axes": [{"key": "motion.speed", "values": [30.0, 40.0]}],
    "plots": [{"column": "mid [m] min", "limit": )" << limit << R"(, "limit_label": "limit"}]})";
  const std::string cmd = std::string(std::getenv("FLEXTRACK_CLI")) + " sweep '" + (dir / "study.json").string() +
                          "' --out '" + (dir / "out").string() + "' --jobs 1 --quiet > '" + (dir / "stdout.txt").string() +
                          "' 2>&1";
  BOOST_REQUIRE_MESSAGE(std::system(cmd.c_str()) == 0, cli_run::readText(dir / "stdout.txt"));
  fs::path gp;
  for (const auto& e : fs::directory_iterator(dir / "out" / "plots"))
    if (e.path().extension() == ".gp" && e.path().filename().string().find("min") != std::string::npos) gp = e.path();
  BOOST_REQUIRE(!gp.empty());
  const std::string script = cli_run::readText(gp);
  BOOST_TEST_MESSAGE(script);
  const std::size_t at = script.find("set yrange [");
  BOOST_REQUIRE(at != std::string::npos);
  double lo = 0, hi = 0;
  BOOST_REQUIRE(std::sscanf(script.c_str() + at, "set yrange [%lf:%lf]", &lo, &hi) == 2);
  // The data lie in (limit, 0): the span is at most |limit|, its 8 % margin at most 0.004 m.
  BOOST_TEST(lo < limit);
  BOOST_TEST(lo > limit + 0.08 * limit - 1e-12);
  BOOST_TEST(hi < 0.0);
  BOOST_TEST(hi > limit);
}

// integrator.dt = 0.05 s with an output every 1 ms: the steps taken are 1 ms (every output
// interval is cut into the fewest equal steps no longer than dt), and the summary says so,
// measured from the steps the integrator accepted (step_taken), not from the scene: the
// longest equals the step the plausibility check computes (scene_info dt_step) to the
// round-off of t_next - t at t <= 1 s (1e-12 s covers it), the shortest is no longer, and
// their count is the summary's step count. 1 ms makes 19 steps per period of the third mode
// (51 Hz): no step warning; at a 10 ms output interval the 10 ms steps make 2: the warning names
// the step taken, not integrator.dt alone.
BOOST_AUTO_TEST_CASE(summary_reports_the_steps_actually_taken) {
  auto scene = [](const std::string& out_dt) {
    std::string s = wheelsScene(2);
    const std::string integ = R"("dt": 2e-4)", out = R"("output": {"dt": 1e-3)";
    s.replace(s.find(integ), integ.size(), R"("dt": 0.05)");
    s.replace(s.find(out), out.size(), R"("output": {"dt": )" + out_dt);
    return s;
  };
  const cli_run::Result fine = cli_run::run("run_output_test", "output_cuts_dt", scene("1e-3"));
  BOOST_REQUIRE_EQUAL(fine.exit_code, 0);
  BOOST_REQUIRE(fine.summary.contains("step_taken"));
  const auto& st = fine.summary.at("step_taken");
  const double h_max = st.at("largest [s]").get<double>(), h_min = st.at("smallest [s]").get<double>();
  BOOST_TEST(std::abs(h_max - 1e-3) <= 1e-12);
  BOOST_TEST(std::abs(h_max - cli_run::info(fine.summary, "dt_step")) <= 1e-12);
  BOOST_TEST(h_min <= h_max);
  BOOST_TEST(h_min > 0);
  BOOST_TEST(st.at("count").get<long>() == fine.summary.at("steps").get<long>());
  BOOST_TEST(fine.err.find("steps per period") == std::string::npos);
  BOOST_TEST(fine.out.find("taken from") != std::string::npos);

  const cli_run::Result coarse = cli_run::run("run_output_test", "output_10ms", scene("1e-2"));
  BOOST_REQUIRE_EQUAL(coarse.exit_code, 0);
  BOOST_TEST(std::abs(coarse.summary.at("step_taken").at("largest [s]").get<double>() - 1e-2) <= 1e-12);
  BOOST_TEST(coarse.err.find("steps per period") != std::string::npos, coarse.err);
  BOOST_TEST(coarse.err.find("the step of 0.01 s") != std::string::npos, coarse.err);
}

// One sign convention for the wheel forces, named in the column. The history's F_wK_x, F_wK_y
// are the global components of the force of the vehicle on the rail (F_wK_y < 0 in
// compression under gravity along -y); N_wK (compression > 0) is the normal force F_c . n that
// the summary's lift_off and a sweep's "min wheel normal force (compression > 0)" report. On
// this level track n = (0, -1) exactly (gravity divided by its own norm), so N_wK = -F_wK_y
// to the bit; the sweep's per-wheel minima of N_wK and its "min wheel normal force" are made
// by the same products from the same output rows, so they agree to the bit; the summary's
// minimum is taken at every inner step (5 a row here), so it is at most the rows' minimum.
BOOST_AUTO_TEST_CASE(wheel_forces_have_one_sign_convention_named_in_the_column) {
  namespace fs = std::filesystem;
  const cli_run::Result r = cli_run::run("run_output_test", "wheel_normal", wheelsScene(2));
  BOOST_REQUIRE_EQUAL(r.exit_code, 0);
  const fs::path dir = fs::path(FLEXTRACK_BINARY_DIR) / "run_output_test" / "wheel_normal";
  const Csv h = readCsv(dir / "out" / "history.csv");
  double rows_min = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 2; ++k) {
    const std::string w = std::to_string(k);
    const std::string n = "N_w" + w + " (compression > 0) [N]", fy = "F_w" + w + "_y [N]";
    for (std::size_t i = 0; i < h.rows.size(); ++i) {
      BOOST_TEST(h.num(i, n) == -h.num(i, fy));
      rows_min = std::min(rows_min, h.num(i, n));
    }
  }
  BOOST_TEST(rows_min > 0);  // 2000 kg wheels at 40 m/s on a 20 m beam stay in compression
  const double summary_min = r.summary.at("lift_off").at("min_normal_force (compression > 0) [N]").get<double>();
  BOOST_TEST(summary_min <= rows_min);
  BOOST_TEST(summary_min > 0);

  const fs::path sweep = dir / "sweep";
  fs::remove_all(sweep);
  fs::create_directories(sweep);
  std::ofstream(sweep / "scene.json") << wheelsScene(2);
  std::ofstream(sweep / "study.json") << R"({"scene": "scene.json", "axes": [{"key": "motion.speed", "values": [30.0, 40.0]}]})";
  const std::string cmd = std::string(std::getenv("FLEXTRACK_CLI")) + " sweep '" + (sweep / "study.json").string() +
                          "' --out '" + (sweep / "out").string() + "' --jobs 1 --quiet --no-plots > '" +
                          (sweep / "stdout.txt").string() + "' 2>&1";
  BOOST_REQUIRE_MESSAGE(std::system(cmd.c_str()) == 0, cli_run::readText(sweep / "stdout.txt"));
  const Csv cases = readCsv(sweep / "out" / "cases.csv");
  BOOST_REQUIRE_EQUAL(cases.rows.size(), 2u);
  for (std::size_t i = 0; i < cases.rows.size(); ++i) {
    const double w0 = cases.num(i, "N_w0 (compression > 0) [N] min");
    const double w1 = cases.num(i, "N_w1 (compression > 0) [N] min");
    BOOST_TEST(cases.num(i, "min wheel normal force (compression > 0) [N]") == std::min(w0, w1));
    BOOST_TEST(cases.num(i, "F_w0_y [N] max") == -w0);
  }
}
