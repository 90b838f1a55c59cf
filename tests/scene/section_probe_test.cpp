// The scene keys of the section-force probes (docs/scene-format.md, "output"): bending_moment
// and shear_force at rail points and structure nodes, reactions, output.determinant_length,
// the errors that name a bad one; and a run's summary numbers (flextrack/report/run_report.hpp):
// the static envelope of a moment is P l / 4 and phi'_dyn = DAF - 1.
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>
#include <string>

#include "flextrack/report/run_report.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;
using json = nlohmann::json;

namespace {

/// A pinned beam of 10 m under one moving wheel of 1000 kg (a moving force).
json beamScene() {
  return json::parse(R"({
    "structure": {"type": "beam", "length": 10.0, "elements": 20, "E": 2.0e11, "A": 0.01,
                  "I": 1.0e-4, "rho": 7800.0, "ends": "pinned-pinned", "modes": 12},
    "vehicle": {"type": "point_mass", "mass": 1000.0, "inertia": false},
    "motion": {"type": "constant_speed", "speed": 10.0},
    "loads": {"gravity": [0.0, -9.81], "gravity_on_structure": false},
    "integrator": {"dt": 1e-4},
    "time": {"end": "exit"},
    "output": {"dt": 1e-3, "determinant_length": 10.0,
               "probes": [{"label": "M_mid", "rail": 0, "fraction": 0.5, "quantity": "bending_moment"},
                          {"label": "V_node5", "body": "structure", "node": 5, "quantity": "shear_force"},
                          {"label": "R0", "quantity": "reaction", "node": 0, "component": "Uy"}]}
  })");
}

std::string errorOf(const json& j) {
  try {
    parseScene(j.dump(2), "bad.json");
  } catch (const InputError& e) {
    return e.what();
  }
  BOOST_FAIL("expected an InputError for " + j.dump());
  return "";
}

double number(const SummaryExtra& extra, const std::string& key) {
  for (const auto& [k, v] : extra.numbers)
    if (k == key) return v;
  BOOST_FAIL("no summary number " + key);
  return 0;
}

}  // namespace

BOOST_AUTO_TEST_CASE(section_probes_parse) {
  const Scene s = parseScene(beamScene().dump(), "ok.json");
  BOOST_REQUIRE_EQUAL(s.run.probes.size(), 3u);
  BOOST_TEST(static_cast<int>(s.run.probes[0].quantity) == static_cast<int>(Probe::Quantity::BendingMoment));
  BOOST_TEST(s.run.probes[0].position == 5.0);
  BOOST_TEST(static_cast<int>(s.run.probes[1].quantity) == static_cast<int>(Probe::Quantity::ShearForce));
  BOOST_TEST(s.run.probes[1].node == 5);
  BOOST_TEST(s.run.probes[1].component == Uy);  // the axis of gravity by default
  BOOST_TEST(static_cast<int>(s.run.probes[2].quantity) == static_cast<int>(Probe::Quantity::Reaction));
  BOOST_TEST(s.determinant_length == 10.0);
}

BOOST_AUTO_TEST_CASE(bad_section_probes_are_named) {
  json j = beamScene();
  j["output"]["probes"][2]["node"] = 5;  // not a supported node
  std::string msg = errorOf(j);
  BOOST_TEST(msg.find("output.probes[2].component") != std::string::npos, msg);
  BOOST_TEST(msg.find("no support") != std::string::npos, msg);
  j = beamScene();
  j["output"]["probes"][1]["component"] = "Rz";
  msg = errorOf(j);
  BOOST_TEST(msg.find("output.probes[1].component") != std::string::npos, msg);
  j = beamScene();
  j["output"]["probes"][1]["body"] = "vehicle";
  j["output"]["probes"][1]["node"] = 0;
  msg = errorOf(j);
  BOOST_TEST(msg.find("output.probes[1].body") != std::string::npos, msg);
  j = beamScene();
  j["output"]["determinant_length"] = 0.0;
  msg = errorOf(j);
  BOOST_TEST(msg.find("output.determinant_length") != std::string::npos, msg);
}

BOOST_AUTO_TEST_CASE(the_summary_gives_static_envelopes_and_dynamic_factors) {
  const Scene s = parseScene(beamScene().dump(), "ok.json");
  const ReducedModel model(s.model);
  RunResult r = simulate(model, s.run);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  const RunReport rep = reportRun(s, model, r);
  const double P = 1000.0 * 9.81;
  // Influence-line envelopes: P l / 4 at midspan, the reaction P (wheel on the support), the
  // shear at node 5 (x = 2.5 m) 3 P / 4 (the wheel just ahead of the node); 1e-6: the solve.
  BOOST_TEST(std::abs(number(rep.extra, "M_mid: static vehicle envelope [N m]") - P * 10 / 4) < 1e-6 * P * 10);
  BOOST_TEST(std::abs(number(rep.extra, "R0: static vehicle envelope [N]") - P) < 1e-6 * P);
  BOOST_TEST(std::abs(std::abs(number(rep.extra, "V_node5: static vehicle envelope [N]")) - 0.75 * P) < 1e-6 * P);
  const double daf = number(rep.extra, "M_mid: DAF max|Q - Q_self| / max_s|Q_vehicle,static(s)|");
  BOOST_TEST(daf > 1.0);  // alpha = 10 / (2 f1 l) ~ 0.05: a small amplification
  BOOST_TEST(daf < 1.2);
  BOOST_TEST(number(rep.extra, "M_mid: phi'_dyn = DAF - 1") == daf - 1);
  // L_Phi = 10 m: Phi_2 = 1.44 / (sqrt(10) - 0.2) + 0.82.
  BOOST_TEST(std::abs(number(rep.extra, "Phi_2 [-]") - (1.44 / (std::sqrt(10.0) - 0.2) + 0.82)) < 1e-14);
}
