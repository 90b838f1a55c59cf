// Output writers (flextrack/report/output.hpp): CSV header and rows, atomic rename, complete versus
// incomplete histories, refusal of non-finite values, summary maxima, gnuplot PNG.

#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "flextrack/report/output.hpp"

using namespace flextrack;
namespace fs = std::filesystem;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(FLEXTRACK_BINARY_DIR) / "output_test" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// A synthetic result: w(t) = -sin(pi t), F(t) = -1000 (1 + t^2) on t = 0, 0.1, ..., 1.
RunResult sample() {
  RunResult r;
  r.columns = {"t [s]", "tau [-]", "s [m]", "mid [m]", "F_w0_y [N]"};
  for (int i = 0; i <= 10; ++i) {
    const double t = 0.1 * i;
    Eigen::VectorXd row(5);
    row << t, t / 2, 5 * t, -std::sin(3.14159265358979323846 * t), -1000 * (1 + t * t);
    r.rows.push_back(row);
  }
  r.stats.steps = 100;
  r.integrator = "test";
  r.wall_seconds = 0.5;
  r.build_seconds = 0.25;
  return r;
}

std::vector<std::string> lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

}  // namespace

BOOST_AUTO_TEST_CASE(csv_header_and_rows_round_trip) {
  const fs::path dir = freshDir("csv");
  const RunResult r = sample();
  const std::string path = writeHistoryCsv(dir.string(), r);
  BOOST_TEST(path == (dir / "history.csv").string());
  const std::vector<std::string> l = lines(path);
  BOOST_REQUIRE(l.size() == 12u);
  BOOST_TEST(l[0] == "t [s],tau [-],s [m],mid [m],F_w0_y [N]");
  // Values are written as the shortest text that reads back to the same double (std::to_chars),
  // so a reader of the CSV (the Python module's tests) gets the run's numbers bit for bit:
  // exact equality, no tolerance. sin(pi t) and 0.1 i have no short exact decimal form, so a
  // fixed precision below 17 digits fails here.
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    std::stringstream ss(l[i + 1]);
    std::string item;
    for (int c = 0; c < 5; ++c) {
      BOOST_REQUIRE(std::getline(ss, item, ','));
      const double x = std::stod(item), ref = r.rows[i](c);
      BOOST_TEST(x == ref, "row " << i << " column " << c << ": read " << item);
    }
    BOOST_TEST(!std::getline(ss, item, ','));  // no extra column
  }
  BOOST_TEST(!fs::exists(dir / "history.csv.tmp"));  // renamed, not left behind
}

BOOST_AUTO_TEST_CASE(failed_run_writes_incomplete_history_and_removes_stale_complete_one) {
  const fs::path dir = freshDir("incomplete");
  RunResult r = sample();
  writeHistoryCsv(dir.string(), r);
  BOOST_REQUIRE(fs::exists(dir / "history.csv"));
  r.ok = false;
  r.message = "step failed at t = 0.5 s";
  const std::string path = writeHistoryCsv(dir.string(), r);
  BOOST_TEST(path == (dir / "history.incomplete.csv").string());
  BOOST_TEST(fs::exists(dir / "history.incomplete.csv"));
  BOOST_TEST(!fs::exists(dir / "history.csv"));
  writeSummaryJson(dir.string(), r, {});
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  BOOST_TEST(j["complete"].get<bool>() == false);
  BOOST_TEST(j["message"].get<std::string>() == r.message);
  BOOST_TEST(j["history"].get<std::string>() == "history.incomplete.csv");
  // A later successful run replaces it with a complete history.
  r.ok = true;
  writeHistoryCsv(dir.string(), r);
  BOOST_TEST(fs::exists(dir / "history.csv"));
  BOOST_TEST(!fs::exists(dir / "history.incomplete.csv"));
}

BOOST_AUTO_TEST_CASE(non_finite_values_are_refused) {
  const fs::path dir = freshDir("nan");
  RunResult r = sample();
  writeHistoryCsv(dir.string(), r);  // an older complete history
  r.rows[4](3) = std::numeric_limits<double>::quiet_NaN();
  try {
    writeHistoryCsv(dir.string(), r);
    BOOST_FAIL("NaN written");
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    BOOST_TEST_INFO(msg);
    BOOST_CHECK(msg.find("row 4") != std::string::npos);
    BOOST_CHECK(msg.find("mid [m]") != std::string::npos);
    BOOST_CHECK(msg.find("t = 0.4") != std::string::npos);
  }
  BOOST_TEST(!fs::exists(dir / "history.csv"));  // no stale file left looking like this run
  BOOST_TEST(!fs::exists(dir / "history.csv.tmp"));
  r = sample();
  r.rows[2](4) = std::numeric_limits<double>::infinity();
  BOOST_CHECK_THROW(writeHistoryCsv(dir.string(), r), std::invalid_argument);
  r = sample();
  r.wall_seconds = std::numeric_limits<double>::quiet_NaN();
  BOOST_CHECK_THROW(writeSummaryJson(dir.string(), r, {}), std::invalid_argument);
  BOOST_TEST(!fs::exists(dir / "summary.json"));
  r = sample();
  r.rows[3].resize(4);
  BOOST_CHECK_THROW(writeHistoryCsv(dir.string(), r), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(summary_maxima_and_fields) {
  const fs::path dir = freshDir("summary");
  RunResult r = sample();
  r.terms.motion_damping = true;
  SummaryExtra extra;
  extra.scene = "scene.json";
  extra.numbers = {{"alpha", 0.25}};
  extra.texts = {{"vehicle", "wheels"}};
  extra.probe_columns = {"mid [m]"};
  extra.force_columns = {"F_w0_y [N]"};
  writeSummaryJson(dir.string(), r, extra);
  BOOST_TEST(!fs::exists(dir / "summary.json.tmp"));
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  BOOST_TEST(j["complete"].get<bool>());
  BOOST_TEST(j["steps"].get<long>() == 100);
  BOOST_TEST(j["rows"].get<int>() == 11);
  BOOST_TEST(j["wall_seconds"].get<double>() == 0.5);
  BOOST_TEST(j["build_seconds"].get<double>() == 0.25);
  BOOST_TEST(j["scene"].get<std::string>() == "scene.json");
  BOOST_TEST(j["scene_info"]["alpha"].get<double>() == 0.25);
  BOOST_TEST(j["scene_info"]["vehicle"].get<std::string>() == "wheels");
  BOOST_TEST(j["terms"].size() == r.terms.names().size());
  // |sin(pi t)| peaks at t = 0.5 (exactly 1 there); |F| = 1000 (1 + t^2) at t = 1.
  BOOST_TEST(j["maxima"]["mid [m]"]["abs_max"].get<double>() == 1.0, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(j["maxima"]["mid [m]"]["t [s]"].get<double>() == 0.5);
  BOOST_TEST(j["maxima"]["F_w0_y [N]"]["abs_max"].get<double>() == 2000.0);
  BOOST_TEST(j["maxima"]["F_w0_y [N]"]["t [s]"].get<double>() == 1.0);
  BOOST_TEST(!j["maxima"].contains("t [s]"));
  BOOST_TEST(j["plot"]["probes"][0].get<std::string>() == "mid [m]");
}

// The signed maximum and minimum of every column, with their times (a
// deflection is negative, a wheel force may change sign: |max| alone hides which).
// mid = -sin(pi t) on t = 0, 0.1, ..., 1: max 0 at t = 0 (-sin(pi) = -1.2e-16 < 0 at t = 1),
// min -1 at t = 0.5; F = -1000 (1 + t^2): max -1000 at t = 0, min -2000 at t = 1.
BOOST_AUTO_TEST_CASE(summary_signed_max_and_min) {
  const fs::path dir = freshDir("summary_signed");
  writeSummaryJson(dir.string(), sample(), {});
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  const nlohmann::json& mid = j["maxima"]["mid [m]"];
  BOOST_TEST_INFO(j["maxima"].dump());
  BOOST_REQUIRE(mid.contains("max"));
  BOOST_TEST(mid["max"].get<double>() == 0.0);
  BOOST_TEST(mid["t_max [s]"].get<double>() == 0.0);
  BOOST_TEST(mid["min"].get<double>() == -1.0, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(mid["t_min [s]"].get<double>() == 0.5);
  const nlohmann::json& f = j["maxima"]["F_w0_y [N]"];
  BOOST_TEST(f["max"].get<double>() == -1000.0);
  BOOST_TEST(f["t_max [s]"].get<double>() == 0.0);
  BOOST_TEST(f["min"].get<double>() == -2000.0);
  BOOST_TEST(f["t_min [s]"].get<double>() == 1.0);
}

BOOST_AUTO_TEST_CASE(atomic_write_replaces_whole_file) {
  const fs::path dir = freshDir("atomic");
  const std::string p = (dir / "a.txt").string();
  writeFileAtomic(p, "first version, longer than the second\n");
  writeFileAtomic(p, "second\n");
  BOOST_TEST(lines(p) == std::vector<std::string>{"second"});
  BOOST_TEST(!fs::exists(p + ".tmp"));
  BOOST_CHECK_THROW(writeFileAtomic((dir / "no_such_dir" / "x.txt").string(), "x"), std::runtime_error);
}

BOOST_AUTO_TEST_CASE(gnuplot_png) {
  if (!gnuplotAvailable()) {
    BOOST_TEST_MESSAGE("gnuplot not on PATH: PNG test skipped");
    return;
  }
  const fs::path dir = freshDir("plot");
  writeHistoryCsv(dir.string(), sample());
  const std::string png = writePlot(dir.string(), "history.csv", {"mid [m]"}, {"F_w0_y [N]"}, "test");
  std::ifstream in(png, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  BOOST_TEST(std::string(sig + 1, 3) == "PNG");  // \x89 P N G signature
  BOOST_TEST(fs::exists(dir / "plot.gp"));
  BOOST_TEST(!fs::exists(dir / "plot.png.tmp"));
  BOOST_CHECK_THROW(writePlot(dir.string(), "history.csv", {"nope [m]"}, {}, "x"), std::runtime_error);
  BOOST_CHECK_THROW(writePlot(dir.string(), "history.csv", {}, {}, "x"), std::invalid_argument);
}

// Rotation probes ([rad]) get their own panel and axis, not "displacement [m]".
BOOST_AUTO_TEST_CASE(rotation_probes_on_their_own_axis) {
  if (!gnuplotAvailable()) {
    BOOST_TEST_MESSAGE("gnuplot not on PATH: plot test skipped");
    return;
  }
  const fs::path dir = freshDir("plot_rotation");
  RunResult r = sample();
  r.columns = {"t [s]", "tau [-]", "s [m]", "mid [m]", "end_rz [rad]"};
  writeHistoryCsv(dir.string(), r);
  writePlot(dir.string(), "history.csv", {"mid [m]", "end_rz [rad]"}, {}, "test");
  std::vector<std::string> gp = lines(dir / "plot.gp");
  // Each "plot" command follows its "set ylabel": pair them.
  std::string label, displacement_plot, rotation_plot;
  for (const std::string& l : gp) {
    if (l.rfind("set ylabel", 0) == 0) label = l;
    if (l.rfind("plot ", 0) == 0) (label.find("[rad]") != std::string::npos ? rotation_plot : displacement_plot) = l;
  }
  BOOST_TEST_INFO(dir / "plot.gp");
  BOOST_TEST(displacement_plot.find("mid [m]") != std::string::npos);
  BOOST_TEST(displacement_plot.find("end_rz") == std::string::npos);
  BOOST_TEST(rotation_plot.find("end_rz [rad]") != std::string::npos);
  BOOST_TEST(fs::exists(dir / "plot.png"));
}

