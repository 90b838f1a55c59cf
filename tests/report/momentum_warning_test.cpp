// The warning of an angular-momentum balance that does not close (docs/scene-format.md,
// "Warnings"; momentum_notes.hpp): its logic on given figures; a free box truss in orbit with a
// frame vehicle that travels 5 m and stops, whose consistent run stays quiet; the orbit reference
// scene with a vehicle 1e4 times as stiff, which keeps its momentum (docs/theory.md, "A stiff
// vehicle on a free structure: the round-off of its rigid motion"); and the same scene at steps
// too coarse for its torques, whose balance fails and is warned.
#include <boost/test/unit_test.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "common/frame_vehicle_scene.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/report/momentum_notes.hpp"
#include "flextrack/report/run_report.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;
using nlohmann::json;

namespace {

using testing::section;

// A free 10-bay box truss (20 m, 2 m square) in orbit; the frame vehicle on its top longerons,
// its mast along +z; chassis modulus E_chassis.
json orbitScene(double E_chassis, double dt) {
  json j;
  j["structure"] = {{"type", "box_truss"},
                    {"bays", 10},
                    {"bay_length", 2.0},
                    {"width", 2.0},
                    {"longeron", section(7e10, 2e-3, 2e-6, 2700)},
                    {"web", {{"E", 7e10}, {"A", 1e-3}, {"rho", 2700}}},
                    {"modes", 20}};
  j["rails"] = {{{"longeron", 3}}, {{"longeron", 2}}};
  testing::addFrameTransporter(j, E_chassis);
  j["integrator"] = {{"type", "generalized_alpha"}, {"dt", dt}, {"rho_inf", 1.0}};
  j["time"] = {{"end", 16.0}};
  j["output"] = {{"dt", 0.02}, {"momentum", true}};
  return j;
}

struct Outcome {
  double share = 0;  // momentum_residual_max / momentum_scale
  bool warned = false;
};

Outcome runScene(double E_chassis, double dt) {
  const Scene scene = parseScene(orbitScene(E_chassis, dt).dump(), "orbit.json");
  const ReducedModel model(scene.model);
  RunResult result = simulate(model, scene.run);
  BOOST_REQUIRE_MESSAGE(result.ok, result.message);
  const RunReport report = reportRun(scene, model, result);
  Outcome o;
  o.share = result.momentum_residual_max / result.momentum_scale;
  std::string all;
  for (const std::string& n : result.notes) {
    all += n + "\n";
    if (n.find("angular momentum balance closes only") != std::string::npos) o.warned = true;
  }
  BOOST_TEST_MESSAGE("E_chassis " << E_chassis << " Pa, dt " << dt << " s: |L_residual| max "
                                  << result.momentum_residual_max << " N m s, scale " << result.momentum_scale
                                  << " N m s, share " << o.share << "; energy_balance_max "
                                  << result.energy_balance_max << "\n" << all);
  return o;
}

}  // namespace

// The note's logic on given figures: above 1e-2 of the scale and above round-off it fires,
// naming the share; at the threshold, below round-off or without a scale (no RunSpec::momentum)
// it does not.
BOOST_AUTO_TEST_CASE(the_note_fires_above_its_threshold_only) {
  RunResult r;
  r.momentum_scale = 100.0;
  r.momentum_roundoff = 1e-10;
  r.momentum_residual_max = 1.5;
  const std::vector<std::string> n = momentumBalanceNotes(r);
  BOOST_REQUIRE_EQUAL(n.size(), 1u);
  BOOST_TEST(n[0].find("closes only to 0.015 of its scale") != std::string::npos, n[0]);
  r.momentum_residual_max = kMomentumBalanceWarning * r.momentum_scale;
  BOOST_TEST(momentumBalanceNotes(r).empty());
  r.momentum_residual_max = 1.5;
  r.momentum_roundoff = 2.0;
  BOOST_TEST(momentumBalanceNotes(r).empty());
  r = RunResult{};
  BOOST_TEST(momentumBalanceNotes(r).empty());
}

// A consistent run: 1.8e-5 of the scale measured (0.0022 N m s against 124 N m s), far below
// 1e-2; the run must not warn.
BOOST_AUTO_TEST_CASE(the_normal_vehicle_closes_the_balance_quietly) {
  const Outcome normal = runScene(2.1e11, 0.01);
  BOOST_TEST(!normal.warned);
  BOOST_TEST(normal.share < kMomentumBalanceWarning);
  BOOST_TEST(normal.share > 0.0);
}

namespace {

// The orbit reference scene (reference_models/orbit_truss_transporter.json: a free 100 m truss,
// a 36 t frame transporter that travels 15 m and stops, 360 s) with the vehicle's members
// `stiffer` times as stiff, at step dt.
Scene stiffOrbitScene(double stiffer, double dt) {
  std::ifstream in(std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/orbit_truss_transporter.json");
  json j = json::parse(in);
  for (const char* member : {"chassis", "mast"}) {
    j["vehicle"][member]["E"] = j["vehicle"][member]["E"].get<double>() * stiffer;
    j["vehicle"][member]["G"] = j["vehicle"][member]["G"].get<double>() * stiffer;
  }
  j["integrator"]["dt"] = dt;
  return parseScene(j.dump(), std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/orbit_stiff.json");
}

double columnAbsMax(const RunResult& r, const std::string& name) {
  const auto it = std::find(r.columns.begin(), r.columns.end(), name);
  BOOST_REQUIRE_MESSAGE(it != r.columns.end(), name);
  const Eigen::Index c = it - r.columns.begin();
  double m = 0;
  for (const Eigen::VectorXd& row : r.rows) m = std::max(m, std::abs(row(c)));
  return m;
}

}  // namespace

// A vehicle 1e4 times as stiff as the transporter's steel on the free 100 m truss: nothing
// external acts, so the linear momentum stays zero and the angular momentum balance closes.
// The elastic force Kcc q_2b of the structure's rigid motion at the wheels (metres of recoil,
// radians of pitch times the arm) is zero in exact arithmetic and eps |Kcc| |q_rigid| computed:
// with |Kcc| ~ EA / l = 2.1e15 x 0.02 / 2.5 = 1.7e13 N/m and 3 m of recoil, 1e-2 N on the
// vehicle, which integrated over the 360 s run is N s of momentum no force explains.
BOOST_AUTO_TEST_CASE(a_stiff_vehicle_on_a_free_truss_keeps_its_momentum) {
  for (double dt : {0.01, 0.002}) {
    const Scene scene = stiffOrbitScene(1e4, dt);
    const ReducedModel model(scene.model);
    RunResult result = simulate(model, scene.run);
    BOOST_REQUIRE_MESSAGE(result.ok, result.message);
    const RunReport report = reportRun(scene, model, result);
    double p = 0;
    for (const char* c : {"P_x [N s]", "P_y [N s]", "P_z [N s]"}) p = std::max(p, columnAbsMax(result, c));
    const double share = result.momentum_residual_max / result.momentum_scale;
    bool warned = false;
    for (const std::string& n : result.notes)
      warned = warned || n.find("angular momentum balance closes only") != std::string::npos;
    BOOST_TEST_MESSAGE("stiff orbit vehicle, dt " << dt << " s: max |P| " << p << " N s, |L_residual| max "
                                                  << result.momentum_residual_max << " N m s of "
                                                  << result.momentum_scale << " N m s (" << share
                                                  << "), energy_balance_max " << result.energy_balance_max);
    // The steel vehicle's run holds |P| to 9e-5 N s at both steps (the integrator's error on
    // the truss's 1e3 N s of recoil momentum); 1e-3 N s leaves a factor 10 for the stiff one.
    BOOST_TEST(p < 1e-3);
    BOOST_TEST(share < kMomentumBalanceWarning);
    BOOST_TEST(!warned);
    BOOST_TEST(result.energy_balance_max < 1e-2);
  }
}

// A run whose balance really fails: the orbit reference scene at steps of 1 s, about the period
// of the truss's first torsion mode (7.4 rad/s: 0.85 s) and a fifth of the drive's 5 s ramps.
// The torques the balance integrates by the trapezoidal rule are not resolved, and the residual
// is past 1e-2 of the scale: the warning fires. At a quarter of that step it closes and is quiet.
BOOST_AUTO_TEST_CASE(a_coarse_step_on_the_free_truss_fails_the_balance_and_warns) {
  for (double dt : {1.0, 0.25}) {
    const Scene scene = stiffOrbitScene(1.0, dt);
    const ReducedModel model(scene.model);
    RunResult result = simulate(model, scene.run);
    BOOST_REQUIRE_MESSAGE(result.ok, result.message);
    const RunReport report = reportRun(scene, model, result);
    const double share = result.momentum_residual_max / result.momentum_scale;
    bool warned = false;
    for (const std::string& n : result.notes)
      warned = warned || n.find("angular momentum balance closes only") != std::string::npos;
    BOOST_TEST_MESSAGE("orbit scene, dt " << dt << " s: |L_residual| max " << result.momentum_residual_max
                                          << " N m s of " << result.momentum_scale << " N m s (" << share << ")");
    BOOST_TEST(warned == (dt == 1.0));
    BOOST_TEST((share > kMomentumBalanceWarning) == (dt == 1.0));
  }
}
