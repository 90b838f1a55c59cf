// `flextrack run` with output.envelope (docs/scene-format.md, "The envelope along the deck"):
// envelope.csv and the summary's deck acceleration of a complete run; a failed run leaves
// envelope.incomplete.csv and no envelope.csv; a bad "every" is an input error (exit 2).
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <filesystem>

#include "common/bridge_scene.hpp"
#include "common/cli_run.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const fs::path kGroup = fs::path(FLEXTRACK_BINARY_DIR) / "envelope_cli";

}  // namespace

BOOST_AUTO_TEST_CASE(a_run_writes_the_envelope_and_the_deck_check) {
  json scene = flextrack::testing::bridgeScene();
  scene["output"]["envelope"] = {{"every", 5}, {"acceleration_cutoff", "en1990"}, {"deck", "ballasted"}};
  const cli_run::Result r = cli_run::run("envelope_cli", "bridge", scene.dump());
  BOOST_REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  const fs::path out = kGroup / "bridge" / "out";
  BOOST_TEST(fs::exists(out / "envelope.csv"));
  BOOST_TEST(!fs::exists(out / "envelope.incomplete.csv"));
  BOOST_TEST(r.summary["envelope"].get<std::string>() == "envelope.csv");
  const json& d = r.summary["deck_acceleration"];
  BOOST_TEST(d["limit [m/s^2]"].get<double>() == 3.5);
  BOOST_TEST(d["margin [m/s^2]"].get<double>() == 3.5 - d["peak [m/s^2]"].get<double>());
  BOOST_TEST(r.out.find("wrote " + (out / "envelope.csv").string()) != std::string::npos, r.out);
  BOOST_TEST(r.out.find("deck acceleration (en1990: max(30 Hz") != std::string::npos, r.out);
  // 15 elements every 5: nodes 0, 5, 10, 15 and the header.
  const std::string csv = cli_run::readText(out / "envelope.csv");
  BOOST_TEST(std::count(csv.begin(), csv.end(), '\n') == 5);
}

BOOST_AUTO_TEST_CASE(a_failed_run_leaves_no_complete_envelope) {
  // The adaptive RK45 limited to 3 steps gives up (study_test's fails.json).
  const json scene = json::parse(R"({
      "structure": {"type": "beam", "length": 10.0, "elements": 10, "E": 2e11, "A": 0.01,
                    "I": 1e-4, "rho": 7800, "modes": 6},
      "vehicle": {"type": "point_mass", "mass": 100},
      "motion": {"type": "constant_speed", "speed": 10},
      "loads": {"gravity": [0, -9.81]},
      "integrator": {"type": "rk45", "dt": 1e-4, "max_steps": 3},
      "time": {"end": "exit"},
      "output": {"samples": 50, "envelope": {"every": 1}}})");
  const cli_run::Result r = cli_run::run("envelope_cli", "fails", scene.dump());
  BOOST_TEST(r.exit_code == 1, r.err);
  const fs::path out = kGroup / "fails" / "out";
  BOOST_TEST(!fs::exists(out / "envelope.csv"));
  BOOST_TEST(fs::exists(out / "envelope.incomplete.csv"));
  BOOST_TEST(r.summary["complete"].get<bool>() == false);
  BOOST_TEST(r.summary["envelope"].get<std::string>() == "envelope.incomplete.csv");
}

BOOST_AUTO_TEST_CASE(a_bad_every_is_an_input_error) {
  json scene = flextrack::testing::bridgeScene();
  scene["output"]["envelope"] = {{"every", -3}};
  const cli_run::Result r = cli_run::run("envelope_cli", "bad_every", scene.dump());
  BOOST_TEST(r.exit_code == 2);
  BOOST_TEST(r.err.find("output.envelope.every: found -3, expected an integer >= 1") != std::string::npos, r.err);
}
