// Warnings on values given in the wrong unit or too coarse to mean anything, end to end
// through `flextrack run` (FLEXTRACK_CLI, tests/cmake/cli_summary.cmake): the run completes
// (exit 0) with a "warning:" line on stderr and a note in summary.json that names the field
// and the value. Each case also runs a sound variant of the same scene and checks that it
// gets no such warning (docs/scene-format.md, "Warnings"). Mistakes the reader can tell for
// certain are errors (exit 2) naming the field and the values: a rail that skips a node.

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/cli_run.hpp"

namespace {

const std::string kPointMass = R"({"type": "point_mass", "mass": 1000.0})";

/// A 10 m simply supported steel beam (E 2e11, A 0.01, I 1e-4, rho 7800: EI 2e7 N m^2,
/// rho A 78 kg/m) under `vehicle` (default a 1000 kg moving mass) at `speed` m/s, `modes`
/// kept, step `dt`. Its lowest 6 modes are the transverse n = 1..5 (omega_n = (n pi / l)^2
/// sqrt(EI / (rho A)) = 50.0 n^2 rad/s, the 5th 1250 rad/s: a period of 5.03 ms, 25 steps of
/// 0.2 ms) and the first axial one (pi / l sqrt(EA / (rho A)) = 1591 rad/s).
std::string beamScene(const std::string& speed, const std::string& dt = "2e-4", const std::string& modes = "6",
                      const std::string& vehicle = kPointMass) {
  return R"({
  "structure": {"type": "beam", "length": 10.0, "elements": 20, "E": 2.0e11, "A": 0.01,
                "I": 1.0e-4, "rho": 7800.0, "modes": )" + modes + R"(},
  "vehicle": )" + vehicle + R"(,
  "motion": {"type": "constant_speed", "speed": )" + speed + R"(},
  "loads": {"gravity": [0.0, -9.81]},
  "initial": {"type": "static"},
  "integrator": {"type": "generalized_alpha", "dt": )" + dt + R"(},
  "time": {"end": "exit"},
  "output": {"samples": 50, "probes": [{"label": "mid", "rail": 0, "fraction": 0.5}]}
})";
}

}  // namespace

// 300 typed into motion.speed [m/s] for 300 km/h: 1080 km/h, beyond any rail vehicle
// (kMaxVehicleSpeed = 150 m/s = 540 km/h). The warning names the field, both units and the
// speed the number means in km/h (83.3333 m/s); the same scene at 83.3333 m/s gets none.
BOOST_AUTO_TEST_CASE(speed_in_km_per_h_typed_as_m_per_s) {
  const cli_run::Result bad = cli_run::run("input_warning_test", "speed_300", beamScene("300.0"));
  BOOST_TEST_MESSAGE("speed 300: exit " << bad.exit_code << ", stderr: " << bad.err);
  BOOST_REQUIRE_EQUAL(bad.exit_code, 0);
  BOOST_TEST(bad.err.find("warning") != std::string::npos, bad.err);
  BOOST_TEST(bad.err.find("300 m/s = 1080 km/h (motion.speed)") != std::string::npos, bad.err);
  BOOST_TEST(bad.err.find("it is 83.3333 m/s") != std::string::npos, bad.err);
  BOOST_TEST(cli_run::notesContain(bad.summary, "km/h"));

  const cli_run::Result good = cli_run::run("input_warning_test", "speed_83", beamScene("83.3333"));
  BOOST_REQUIRE_EQUAL(good.exit_code, 0);
  BOOST_TEST(good.err.find("km/h") == std::string::npos, good.err);
}

// Axle loads of 17000 under "kN" (meant in N): two wheels 2.5 m apart on the 10 m beam. One
// wheel at midspan alone deflects it P l^3 / (48 EI) = 1.7e7 x 1000 / 9.6e8 = 17.7 m, beyond
// l / 100 = 0.1 m (kStaticDeflectionLimit): the warning names the probe, the loads in kN and
// their field. The same numbers as N (17 kN) deflect the beam 1000 times less, 17.7 mm for one
// wheel at midspan (32.4 mm for both at their worst position, the envelope): no warning.
BOOST_AUTO_TEST_CASE(axle_loads_in_the_wrong_unit) {
  auto wheels = [](const std::string& load) {
    return R"({"type": "wheels", "offsets": [0.0, -2.5], "axle_loads": {"kN": [)" + load + ", " + load + "]}}";
  };
  const cli_run::Result bad =
      cli_run::run("input_warning_test", "axle_loads_17000kN", beamScene("20.0", "2e-4", "6", wheels("17000")));
  BOOST_TEST_MESSAGE("axle loads 17000 kN: exit " << bad.exit_code << ", stderr: " << bad.err);
  BOOST_REQUIRE_EQUAL(bad.exit_code, 0);
  BOOST_TEST(bad.err.find("warning: probe mid: the vehicle's static deflection is") != std::string::npos, bad.err);
  BOOST_TEST(bad.err.find("beyond l / 100 = 0.1 m") != std::string::npos, bad.err);
  BOOST_TEST(bad.err.find("the wheel loads are 17000, 17000 kN (from vehicle.axle_loads in \"kN\")") !=
                 std::string::npos,
             bad.err);
  BOOST_TEST(cli_run::notesContain(bad.summary, "which no structure survives"));

  const cli_run::Result good =
      cli_run::run("input_warning_test", "axle_loads_17kN", beamScene("20.0", "2e-4", "6", wheels("17")));
  BOOST_REQUIRE_EQUAL(good.exit_code, 0);
  BOOST_TEST(good.err.find("no structure survives") == std::string::npos, good.err);
}

// dt = 0.05 s on the beam above with its first mode only, output every 0.1 s: 2.5 steps per
// period of its 7.95 Hz (the highest transverse mode kept), which the trapezoidal rule
// stretches by 39 %. The warning
// names the mode, the steps per period and the dt that makes 10 (0.0126 s). With
// output.samples 500 over the 0.5 s crossing the output interval cuts the step to 1 ms: no
// warning, and the summary reports that step (dt_step) and says so in its integrator text.
BOOST_AUTO_TEST_CASE(step_too_coarse_for_the_kept_modes) {
  std::string coarse = beamScene("20.0", "0.05", "1");
  coarse.replace(coarse.find(R"("samples": 50)"), 13, R"("samples": 5)");  // 0.1 s: the step stays 0.05 s
  const cli_run::Result bad = cli_run::run("input_warning_test", "dt_coarse", coarse);
  BOOST_TEST_MESSAGE("dt 0.05: exit " << bad.exit_code << ", stderr: " << bad.err);
  BOOST_REQUIRE_EQUAL(bad.exit_code, 0);
  BOOST_TEST(bad.err.find("warning: ") != std::string::npos, bad.err);
  BOOST_TEST(bad.err.find("steps per period of structure mode 1 (7.95") != std::string::npos, bad.err);
  BOOST_TEST(bad.err.find("give integrator.dt <= 0.0126 s") != std::string::npos, bad.err);
  BOOST_TEST(cli_run::info(bad.summary, "dt_step") == 0.05);

  std::string fine = beamScene("20.0", "0.05", "1");
  fine.replace(fine.find(R"("samples": 50)"), 13, R"("samples": 500)");
  const cli_run::Result good = cli_run::run("input_warning_test", "dt_cut_by_output", fine);
  BOOST_REQUIRE_EQUAL(good.exit_code, 0);
  BOOST_TEST(good.err.find("steps per period") == std::string::npos, good.err);
  // The crossing ends at "exit", 0.5 s to within the exit search's tolerance: 1 ms to 1e-6.
  BOOST_TEST(cli_run::info(good.summary, "dt_step") == 1e-3, boost::test_tools::tolerance(1e-6));
  BOOST_TEST(good.summary.at("integrator").get<std::string>().find("steps of 0.001 s") != std::string::npos);
}

namespace {

// The 10-element beam of tests/fixtures/fe_codes (NASTRAN DMIG punch, GRID labels 1001..1011
// at x = 0, 2, ..., 20 m) with `path` as its rail.
std::string dmigScene(const std::string& path) {
  const std::string dir = std::string(FLEXTRACK_SOURCE_DIR) + "/tests/fixtures/fe_codes/";
  return R"({
  "structure": {"type": "nastran_dmig", "dim": 2, "punch": ")" + dir + R"(beam_g.pch", "bulk": ")" + dir +
         R"(beam.bdf", "supports": [{"node": 1001, "fix": ["Ux", "Uy"]}, {"node": 1011, "fix": ["Uy"]}],
                "rho_l": 20000, "modes": 4},
  "vehicle": {"type": "point_mass", "mass": 1000.0},
  "rails": [{"path": )" + path + R"(}],
  "motion": {"type": "constant_speed", "speed": 20.0},
  "loads": {"gravity": [0.0, -9.81]},
  "integrator": {"type": "generalized_alpha", "dt": 1e-3},
  "time": {"end": 0.5},
  "output": {"samples": 10}
})";
}

}  // namespace

// A rail path 1005 -> 1007 over 1006, which lies on the rail line between them: an error (exit
// 2) naming the three labels and the path entries; the full path runs.
BOOST_AUTO_TEST_CASE(rail_path_that_skips_a_node) {
  const cli_run::Result bad =
      cli_run::run("input_warning_test", "path_skips_1006", dmigScene("[1001, 1002, 1003, 1004, 1005, 1007, 1008, 1009, 1010, 1011]"));
  BOOST_TEST_MESSAGE("path 1005 -> 1007: exit " << bad.exit_code << ", stderr: " << bad.err);
  BOOST_TEST(bad.exit_code == 2);
  BOOST_TEST(bad.err.find("rails[0].path") != std::string::npos, bad.err);
  BOOST_TEST(bad.err.find("node label 1006 lies on the rail between label 1005 and label 1007") != std::string::npos,
             bad.err);
  BOOST_TEST(bad.summary.is_null());

  const cli_run::Result good = cli_run::run("input_warning_test", "path_whole",
                                            dmigScene("[1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011]"));
  BOOST_TEST(good.exit_code == 0, good.err);
}

namespace {

const std::string kFeCodes = std::string(FLEXTRACK_SOURCE_DIR) + "/tests/fixtures/fe_codes/";

/// The Abaqus matrix output of the 10-element beam of tests/fixtures/fe_codes (20 m, EI 2.1e9
/// N m^2, 1000 kg/m, SI) rewritten in mm, t, s: coordinates x 1000; with r = 1 on a rotation
/// (Abaqus DOFs 4..6) and 0 on a translation, K / (1e3 x 1e-3^(r_i + r_j)) and M / (1e3 x
/// 1e-3^(r_i + r_j)) (a force unit of 1 N, a mass unit of 1 t = 1e3 kg, a length of 1 mm).
/// Returns the directory of beam_STIF1.mtx, beam_MASS1.mtx and beam.inp.
std::string abaqusBeamInMillimetres() {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(FLEXTRACK_BINARY_DIR) / "input_warning_test" / "mm_t_s";
  fs::create_directories(dir);
  for (const char* name : {"beam_STIF1.mtx", "beam_MASS1.mtx"}) {
    std::ifstream in(kFeCodes + name);
    std::ofstream out(dir / name);
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("**", 0) == 0) {
        out << line << "\n";
        continue;
      }
      int rn, rd, cn, cd;
      double v;
      char comma;
      std::istringstream ls(line);
      ls >> rn >> comma >> rd >> comma >> cn >> comma >> cd >> comma >> v;
      const int r = (rd >= 4) + (cd >= 4);
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.17e", v / (1e3 * std::pow(1e-3, r)));
      out << rn << "," << rd << "," << cn << "," << cd << ", " << buf << "\n";
    }
  }
  std::ifstream in(kFeCodes + "beam.inp");
  std::ofstream out(dir / "beam.inp");
  std::string line;
  bool nodes = false;
  while (std::getline(in, line)) {
    if (line.rfind("*", 0) == 0) nodes = line.rfind("*NODE", 0) == 0;
    else if (nodes) {
      int n;
      double x, y;
      char comma;
      std::istringstream ls(line);
      ls >> n >> comma >> x >> comma >> y;
      out << n << ", " << 1e3 * x << ", " << 1e3 * y << "\n";
      continue;
    }
    out << line << "\n";
  }
  return dir.string() + "/";
}

/// A 1000 kg moving mass at 20 m/s over the Abaqus beam in `dir` (`units` "" for none).
std::string abaqusScene(const std::string& dir, const std::string& units) {
  return R"({
  "structure": {"type": "abaqus_matrix", "dim": 2, "stiffness": ")" + dir + R"(beam_STIF1.mtx", "mass": ")" + dir +
         R"(beam_MASS1.mtx", "input": ")" + dir + R"(beam.inp", )" + (units.empty() ? "" : "\"units\": \"" + units + "\", ") +
         R"("supports": [{"node": 1001, "fix": ["Ux", "Uy"]}, {"node": 1011, "fix": ["Uy"]}], "modes": 4},
  "vehicle": {"type": "point_mass", "mass": 1000.0},
  "rails": [{"path": [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011]}],
  "motion": {"type": "constant_speed", "speed": 20.0},
  "loads": {"gravity": [0.0, -9.81]},
  "initial": {"type": "static"},
  "integrator": {"type": "generalized_alpha", "dt": 1e-3},
  "time": {"end": 1.0},
  "output": {"samples": 50, "probes": [{"label": "mid", "rail": 0, "fraction": 0.5}]}
})";
}

}  // namespace

// The beam exported in mm, t, s read as SI: a rail 20000 m long with rho l = 20 kg (1e-3
// kg/m, below kMinMassPerLength = 1 kg/m, on a rail longer than 10 km). The warning says it
// looks like mm-t-s, with l = 20 m and rho l = 20000 kg in it. "units": "mm-t-s" converts the
// matrices on reading: no warning, and the run is the SI one (rho l, omega_1 and the midspan
// history to 1e-9: each entry is scaled by powers of 10 there and back, a few ulps, and the
// eigen-solve and the run of matrices that equal to a few ulps agree to about 1e-12).
BOOST_AUTO_TEST_CASE(a_model_in_millimetres_and_tonnes) {
  const std::string mm = abaqusBeamInMillimetres();
  const cli_run::Result bad = cli_run::run("input_warning_test", "mm_as_si", abaqusScene(mm, ""), "modes");
  BOOST_TEST_MESSAGE("mm-t-s read as SI: exit " << bad.exit_code << ", stderr: " << bad.err);
  BOOST_REQUIRE_EQUAL(bad.exit_code, 0);
  BOOST_TEST(bad.err.find("warning: ") != std::string::npos, bad.err);
  BOOST_TEST(bad.err.find("does not look like SI units: rail 0 is l = 20000 m long with rho l = 20 kg") !=
                 std::string::npos,
             bad.err);
  BOOST_TEST(bad.err.find("it looks like mm-t-s") != std::string::npos, bad.err);
  BOOST_TEST(bad.err.find("in which l = 20 m and rho l = 20000 kg") != std::string::npos, bad.err);
  BOOST_TEST(bad.err.find("\"units\": \"mm-t-s\"") != std::string::npos, bad.err);

  const cli_run::Result si = cli_run::run("input_warning_test", "si", abaqusScene(kFeCodes, ""));
  const cli_run::Result conv = cli_run::run("input_warning_test", "mm_converted", abaqusScene(mm, "mm-t-s"));
  BOOST_REQUIRE_EQUAL(si.exit_code, 0);
  BOOST_REQUIRE_EQUAL(conv.exit_code, 0);
  BOOST_TEST(conv.err.find("SI units") == std::string::npos, conv.err);
  BOOST_TEST(si.err.find("SI units") == std::string::npos, si.err);
  const auto tol = boost::test_tools::tolerance(1e-9);
  BOOST_TEST(cli_run::info(conv.summary, "rho_l") == 20000.0, tol);
  for (const char* key : {"rho_l", "omega_1", "mid: static vehicle envelope [m]", "mid: DAF"})
    BOOST_TEST(cli_run::info(conv.summary, key) == cli_run::info(si.summary, key), tol);
}

// Lengths 1000 times too large with the frequencies kept, as a model in mm read as metres
// has them: the 10 m steel beam above drawn 1000 times longer (l = 10000 m) with the bar wave
// speed sqrt(E / rho) 1000 times larger (E 2e17) and I 1e6 times larger (1e2 m^4, the same
// slenderness r / l), so that omega_n = (n pi / l)^2 sqrt(EI / (rho A)) stays 50.0 n^2 rad/s
// (f1 = 7.96 Hz, and the axial modes stay above it) and the mass per length stays 78 kg/m
// (the mass and gravity checks of the units note see nothing wrong). f1 l = 7.96e4 m/s, above
// kMaxFrequencyTimesLength = 2e4 m/s (no real structure exceeds half the bar wave speed of
// beryllium, 6450 m/s): the run warns, naming f1, l and the value in mm. The 10 m beam
// (f1 l = 79.6 m/s) gets no such warning.
BOOST_AUTO_TEST_CASE(a_span_no_structure_of_that_frequency_has) {
  auto scene = [](const std::string& length, const std::string& E, const std::string& I) {
    return R"({
  "structure": {"type": "beam", "length": )" + length + R"(, "elements": 20, "E": )" + E + R"(, "A": 0.01,
                "I": )" + I + R"(, "rho": 7800.0, "modes": 4},
  "vehicle": {"type": "point_mass", "mass": 1000.0},
  "motion": {"type": "constant_speed", "speed": 20.0},
  "loads": {"gravity": [0.0, -9.81]},
  "integrator": {"type": "generalized_alpha", "dt": 2e-4},
  "time": {"end": 0.02},
  "output": {"samples": 10}
})";
  };
  const cli_run::Result bad = cli_run::run("input_warning_test", "span_mm", scene("10000.0", "2.0e17", "1.0e2"));
  BOOST_TEST_MESSAGE("l = 10000 m, f1 = 7.96 Hz: exit " << bad.exit_code << ", stderr: " << bad.err);
  BOOST_REQUIRE_EQUAL(bad.exit_code, 0);
  BOOST_TEST(bad.err.find("warning: ") != std::string::npos, bad.err);
  // f1 of the 20 elements is 7.954 Hz, 5e-4 below the closed form's 7.958 (Hermite elements).
  BOOST_TEST(bad.err.find("first flexible frequency f1 = 7.95") != std::string::npos, bad.err);
  BOOST_TEST(bad.err.find("Hz times the length of rail 0, l = 10000 m, is 7.95") != std::string::npos, bad.err);
  BOOST_TEST(bad.err.find("in mm, l = 10 m") != std::string::npos, bad.err);
  BOOST_TEST(cli_run::notesContain(bad.summary, "does not look like SI units"));
  const cli_run::Result good = cli_run::run("input_warning_test", "span_m", scene("10.0", "2.0e11", "1.0e-4"));
  BOOST_REQUIRE_EQUAL(good.exit_code, 0);
  BOOST_TEST(good.err.find("SI units") == std::string::npos, good.err);
}

// The collocation methods' step check on the beam above with its first mode (7.95 Hz, period
// 0.126 s): Gauss with 2 stages needs 2.64 steps a period (collocationStepsPerPeriod), so
// dt = 0.05 s (2.5 steps, an output every 0.1 s) warns and names the mode, the method and the
// dt that is enough (0.1257 s / 2.636 = 0.0477 s), dt = 0.04 s (cut to 0.0333 s by the output
// interval: 3.8 steps) does not; with 3 stages (about 2 steps a period are enough) dt = 0.05 s
// is quiet. Radau IIA with 1 stage (implicit Euler, which damps) needs 90.9: dt = 2 ms (63
// steps) warns, 1 ms (126) does not.
BOOST_AUTO_TEST_CASE(collocation_step_too_coarse_for_the_kept_modes) {
  struct Case {
    const char* type;
    int stages;
    const char* dt;
    const char* samples;
    bool warns;
  };
  const Case cases[] = {{"gauss", 2, "0.05", "5", true},  {"gauss", 2, "0.04", "5", false},
                        {"gauss", 3, "0.05", "5", false}, {"radau", 1, "0.002", "50", true},
                        {"radau", 1, "0.001", "50", false}};
  for (const Case& c : cases) {
    std::string scene = beamScene("20.0", c.dt, "1");
    scene.replace(scene.find(R"("samples": 50)"), 13, std::string(R"("samples": )") + c.samples);
    scene.replace(scene.find(R"("type": "generalized_alpha")"), 27,
                  std::string(R"("type": ")") + c.type + R"(", "stages": )" + std::to_string(c.stages));
    const std::string name = std::string(c.type) + std::to_string(c.stages) + "_dt_" + c.dt;
    const cli_run::Result r = cli_run::run("input_warning_test", name, scene);
    BOOST_TEST_MESSAGE(name << ": exit " << r.exit_code << ", stderr: " << r.err);
    BOOST_REQUIRE_EQUAL(r.exit_code, 0);
    const bool warned = r.err.find("steps per period") != std::string::npos;
    BOOST_TEST(warned == c.warns, name << ": " << r.err);
    if (!c.warns) continue;
    BOOST_TEST(r.err.find("steps per period of structure mode 1 (7.95") != std::string::npos, r.err);
    const std::string method = std::string(c.type) == "gauss" ? "Gauss solution with 2 stages" : "Radau IIA solution with 1 stage";
    BOOST_TEST(r.err.find(method) != std::string::npos, r.err);
  }
  // The dt the Gauss warning asks for: the period over 2.636.
  std::string scene = beamScene("20.0", "0.05", "1");
  scene.replace(scene.find(R"("samples": 50)"), 13, R"("samples": 5)");
  scene.replace(scene.find(R"("type": "generalized_alpha")"), 27, R"("type": "gauss", "stages": 2)");
  const cli_run::Result r = cli_run::run("input_warning_test", "gauss2_dt_hint", scene);
  BOOST_TEST(r.err.find("give integrator.dt <= 0.0477 s") != std::string::npos, r.err);
}
