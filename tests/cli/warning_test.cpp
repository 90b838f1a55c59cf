// Warnings, end to end through `flextrack run` (FLEXTRACK_CLI, tests/cmake/cli_summary.cmake):
// a run that completes but whose result is doubtful exits 0, writes a note in summary.json
// and prints a "warning:" line on stderr that names the cause. Each case below also runs a
// sound variant of the same scene and checks that it gets no such warning.

#include <boost/test/unit_test.hpp>

#include <string>

#include "common/cli_run.hpp"

namespace {

/// The midspan probe of a 10 m simply supported beam under a 1000 kg moving mass; `E` and `I`
/// as given (EI = E I), A = 0.01 m^2, rho = 7800 kg/m^3.
std::string beamScene(const std::string& E, const std::string& I, const std::string& modes) {
  return R"({
  "structure": {"type": "beam", "length": 10.0, "elements": 20, "E": )" + E + R"(, "A": 0.01,
                "I": )" + I + R"(, "rho": 7800.0, "modes": )" + modes + R"(},
  "vehicle": {"type": "point_mass", "mass": 1000.0},
  "motion": {"type": "constant_speed", "speed": 20.0},
  "loads": {"gravity": [0.0, -9.81]},
  "integrator": {"type": "generalized_alpha", "dt": 1e-3},
  "time": {"end": "exit"},
  "output": {"samples": 100, "probes": [{"label": "mid", "rail": 0, "fraction": 0.5}]}
})";
}

}  // namespace

// E = 1 and I = EI (a units slip) makes the beam axially soft: every one of the
// 10 kept modes is axial, the vehicle's vertical weight excites none of them, and the midspan
// maximum is ~1e-37 m while the full FE static deflection is P L^3 / (48 EI) = 9810 x 1000 /
// (48 x 2e7) = 10 mm. The kept modes' static deflection at the probe is compared with the full
// one: a difference above 1 % is a note and a stderr warning naming the probe and the modes.
BOOST_AUTO_TEST_CASE(kept_modes_that_miss_the_static_response) {
  const cli_run::Result bad = cli_run::run("warning_test", "axial_modes", beamScene("1.0", "2.0e7", "10"));
  BOOST_TEST_MESSAGE("E = 1, I = 2e7: exit " << bad.exit_code << ", stderr: " << bad.err);
  BOOST_REQUIRE_EQUAL(bad.exit_code, 0);
  BOOST_TEST(bad.err.find("warning") != std::string::npos);
  BOOST_TEST(bad.err.find("probe mid") != std::string::npos);
  BOOST_TEST(bad.err.find("kept modes") != std::string::npos);
  BOOST_TEST(cli_run::notesContain(bad.summary, "kept modes give a static deflection"));

  // The same beam with E = 2e11, I = 1e-4 (the same EI): 10 kept modes hold the bending ones
  // that carry the static midspan deflection to within (2 / pi^4) sum_{odd n >= 9} n^-4 x 48
  // ~ 3e-4 even with a few axial modes among them: no warning.
  const cli_run::Result good = cli_run::run("warning_test", "steel", beamScene("2.0e11", "1.0e-4", "10"));
  BOOST_REQUIRE_EQUAL(good.exit_code, 0);
  BOOST_TEST(good.err.find("kept modes") == std::string::npos);
  BOOST_TEST(!cli_run::notesContain(good.summary, "kept modes give"));
}

// The remedy the warning points to: the same units-slip beam keeping the 10 lowest transverse
// modes ("modes": {"count": 10, "kind": "transverse"}) carries the static response (EI is
// right), so no warning; the summary says which modes were kept.
BOOST_AUTO_TEST_CASE(modes_by_kind_carry_the_static_response) {
  const cli_run::Result r = cli_run::run("warning_test", "axial_modes_by_kind",
                                         beamScene("1.0", "2.0e7", R"({"count": 10, "kind": "transverse"})"));
  BOOST_REQUIRE_EQUAL(r.exit_code, 0);
  BOOST_TEST(r.err.find("kept modes") == std::string::npos, r.err);
  BOOST_TEST(r.summary.at("scene_info").at("structure_mode_kinds").get<std::string>() ==
             "transverse transverse transverse transverse transverse transverse transverse transverse transverse "
             "transverse");
  BOOST_TEST(r.out.find("10 modes: 10 transverse") != std::string::npos, r.out);
}

// Velocity updates are reported only when they matter. A moving force (wheel mass 1e-9 of its
// weight's) on the steel beam: its updates at the 19 inner element boundaries change the kinetic
// energy by round-off only (|delta eta'| ~ 4e-24, which a count of every update would report as 19
// velocity jumps); a moving MASS leaving the vibrating beam loses kinetic energy to the plastic
// update (its velocity is not in eta, so |delta eta'| is 0 there): that one is reported.
BOOST_AUTO_TEST_CASE(velocity_updates_reported_only_when_they_matter) {
  std::string force = beamScene("2.0e11", "1.0e-4", "10");
  const std::string mass = R"("mass": 1000.0})";
  force.replace(force.find(mass), mass.size(), R"("mass": 1000.0, "inertia": false})");
  const cli_run::Result f = cli_run::run("warning_test", "moving_force_jumps", force);
  BOOST_REQUIRE_EQUAL(f.exit_code, 0);
  BOOST_TEST_MESSAGE("moving force: velocity_jumps " << f.summary.at("velocity_jumps").dump());
  BOOST_TEST(f.summary.at("velocity_jumps").at("count").get<int>() == 0);
  BOOST_TEST(f.out.find("velocity jumps:") == std::string::npos, f.out);

  const cli_run::Result m = cli_run::run("warning_test", "moving_mass_jumps", beamScene("2.0e11", "1.0e-4", "10"));
  BOOST_REQUIRE_EQUAL(m.exit_code, 0);
  BOOST_TEST_MESSAGE("moving mass: velocity_jumps " << m.summary.at("velocity_jumps").dump());
  BOOST_TEST(m.summary.at("velocity_jumps").at("count").get<int>() >= 1);
  BOOST_TEST(m.out.find("where wheels enter or leave the structure") != std::string::npos, m.out);

  // Four moving masses 2.5 m apart: their updates where they enter and leave are one line of
  // the run (the count, the total change, the largest one and the plastic loss), not one each.
  std::string train = beamScene("2.0e11", "1.0e-4", "10");
  const std::string point = R"({"type": "point_mass", "mass": 1000.0})";
  train.replace(train.find(point), point.size(),
                R"({"type": "wheels", "offsets": [0.0, -2.5, -5.0, -7.5], "masses": [1000, 1000, 1000, 1000]})");
  const cli_run::Result t = cli_run::run("warning_test", "train_jumps", train);
  BOOST_REQUIRE_EQUAL(t.exit_code, 0);
  BOOST_TEST_MESSAGE("train: " << t.out);
  std::size_t lines = 0;
  const std::string line = "where wheels enter or leave the structure";
  for (std::size_t p = t.out.find(line); p != std::string::npos; p = t.out.find(line, p + 1)) ++lines;
  BOOST_TEST(lines == 1u, t.out);
  BOOST_TEST(t.out.find("4 leaving") != std::string::npos, t.out);
  BOOST_TEST(t.out.find("leaves the structure at t =") == std::string::npos, t.out);
  BOOST_TEST(t.out.find("enters the structure at t =") == std::string::npos, t.out);
}

// The other way a DAF is meaningless: self weight on a structure that starts
// at rest, undeformed (initial rest) drops it into a free vibration about its sag, which the
// dynamic response then contains. The beam scene above has that (no "initial"): a note names
// the initial state; the same scene with "initial": {"type": "static"} gets none.
BOOST_AUTO_TEST_CASE(self_weight_released_from_rest) {
  const cli_run::Result rest = cli_run::run("warning_test", "released_from_rest", beamScene("2.0e11", "1.0e-4", "10"));
  BOOST_REQUIRE_EQUAL(rest.exit_code, 0);
  BOOST_TEST(rest.err.find("warning: probe mid: the structure starts at rest") != std::string::npos, rest.err);
  BOOST_TEST(rest.err.find("\"initial\": {\"type\": \"static\"}") != std::string::npos, rest.err);
  std::string scene = beamScene("2.0e11", "1.0e-4", "10");
  scene.replace(scene.find(R"("integrator")"), 0, R"("initial": {"type": "static"}, )");
  const cli_run::Result st = cli_run::run("warning_test", "static_start", scene);
  BOOST_REQUIRE_EQUAL(st.exit_code, 0);
  BOOST_TEST(st.err.find("starts at rest") == std::string::npos, st.err);
}


// Modes the model cannot know (modeRoundoffNotes, tests/reduction/mode_roundoff_test.cpp): a 100 m
// pinned beam, r = sqrt(I / A) = 1 m deep, in 16,000 elements of 6.25 mm. K in double precision
// then cancels to a share of lambda_1 (its round-off floor is 57 % of it, and lambda_1 is 27 %
// below the closed form). The run completes and says so, naming mode 1; the same beam in 1000
// elements (floor 2.5e-5 of lambda_1) gets no such note.
BOOST_AUTO_TEST_CASE(modes_at_the_round_off_of_k_are_reported) {
  auto scene = [](int elements) {
    return R"({
  "structure": {"type": "beam", "length": 100.0, "elements": )" + std::to_string(elements) + R"(, "E": 2.0e11,
                "A": 0.01, "I": 0.01, "rho": 7800.0, "modes": 4},
  "vehicle": {"type": "point_mass", "mass": 1000.0},
  "motion": {"type": "constant_speed", "speed": 50.0},
  "loads": {"gravity": [0.0, -9.81]},
  "initial": {"type": "static"},
  "integrator": {"type": "generalized_alpha", "dt": 1e-2},
  "time": {"end": "exit"},
  "output": {"samples": 20, "probes": [{"label": "mid", "rail": 0, "fraction": 0.5}]}
})";
  };
  const cli_run::Result bad = cli_run::run("warning_test", "roundoff_modes", scene(16000));
  BOOST_REQUIRE_EQUAL(bad.exit_code, 0);
  BOOST_TEST(bad.err.find("warning") != std::string::npos, bad.err);
  BOOST_TEST(bad.err.find("structure modes 1, 2 of the 4 kept") != std::string::npos, bad.err);
  BOOST_TEST(cli_run::notesContain(bad.summary, "the round-off floor of K phi in double precision"));
  // `flextrack modes` lists the same modes and gives the same warning.
  const cli_run::Result listed = cli_run::run("warning_test", "roundoff_modes_listed", scene(16000), "modes");
  BOOST_REQUIRE_EQUAL(listed.exit_code, 0);
  BOOST_TEST(listed.err.find("structure modes 1, 2 of the 4 kept") != std::string::npos, listed.err);
  const cli_run::Result good = cli_run::run("warning_test", "coarse_beam", scene(1000));
  BOOST_REQUIRE_EQUAL(good.exit_code, 0);
  BOOST_TEST(good.err.find("round-off") == std::string::npos, good.err);
  BOOST_TEST(!cli_run::notesContain(good.summary, "round-off floor of K phi"));
}
