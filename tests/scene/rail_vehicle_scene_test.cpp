// The scene's vehicle type "rail_vehicle" (docs/scene-format.md): the train forms, the parts by
// name, the probes by part, the comfort and wheel-unloading outputs of the report (against the
// history they are made of), and the errors for bad input.
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>

#include "flextrack/common/errors.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/report/run_report.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;
using json = nlohmann::json;

namespace {

json coachScene() {
  return json::parse(R"({
    "structure": {"type": "beam", "length": 30.0, "elements": 10, "E": 2.1e11, "A": 0.1,
                  "I": 0.05, "mass_per_length": 5000.0, "modes": 6, "damping": {"modal_ratio": 0.02}},
    "vehicle": {"type": "rail_vehicle", "offset": -11.0,
                "car_body": {"mass": 41750, "pitch_inertia": 2.08e6},
                "bogie": {"mass": 3040, "pitch_inertia": 3930},
                "wheelset": {"mass": 1780},
                "primary": {"stiffness": 1.18e6, "damping": 3.92e4},
                "secondary": {"stiffness": 5.3e5, "damping": 9.0e4},
                "bogie_distance": 17.5, "axle_distance": 2.5},
    "motion": {"type": "constant_speed", "speed": 40.0},
    "loads": {"gravity": [0.0, -9.81]},
    "initial": {"type": "static"},
    "integrator": {"dt": 1e-3},
    "time": {"end": "exit"},
    "output": {"probes": [{"label": "mid", "rail": 0, "fraction": 0.5}]}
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

void checkMessage(const std::string& msg, std::initializer_list<std::string> parts) {
  BOOST_TEST_INFO("message: " << msg);
  BOOST_CHECK(msg.rfind("bad.json:", 0) == 0);
  for (const std::string& p : parts) {
    BOOST_TEST_INFO("expected to contain: " << p);
    BOOST_CHECK(msg.find(p) != std::string::npos);
  }
}

int column(const RunResult& r, const std::string& name) {
  const auto it = std::find(r.columns.begin(), r.columns.end(), name);
  BOOST_REQUIRE_MESSAGE(it != r.columns.end(), "no column " + name);
  return static_cast<int>(it - r.columns.begin());
}

double number(const SummaryExtra& e, const std::string& key) {
  for (const auto& [k, v] : e.numbers)
    if (k == key) return v;
  BOOST_FAIL("no number " + key);
  return 0;
}

}  // namespace

BOOST_AUTO_TEST_CASE(train_forms_give_their_wheels_and_parts) {
  json j = coachScene();
  Scene one = parseScene(j.dump(), "coach.json");
  BOOST_TEST(one.model.wheels.size() == 4u);
  BOOST_TEST(one.model.vehicle_modes == 6);  // every internal DOF: bounce and pitch of 3 bodies
  BOOST_CHECK(one.model.vehicle_damping.kind == DampingSpec::Kind::Matrix);
  BOOST_TEST(one.comfort_probes.size() == 2u);
  // Q0 of a symmetric coach: (m_c / 4 + m_b / 2 + m_w) g per wheel.
  for (double q : one.wheel_weights) BOOST_TEST(q == 9.81 * (41750.0 / 4 + 3040.0 / 2 + 1780), boost::test_tools::tolerance(1e-10));
  j["vehicle"]["count"] = 3;
  j["vehicle"]["coach_length"] = 24.0;
  const Scene conv = parseScene(j.dump(), "train.json");
  BOOST_TEST(conv.model.wheels.size() == 12u);
  BOOST_TEST(conv.comfort_probes.size() == 6u);
  j["vehicle"]["articulated"] = true;
  const Scene art = parseScene(j.dump(), "train.json");
  BOOST_TEST(art.model.wheels.size() == 8u);
  // Coaches listed: the second one heavier; its bogies carry more.
  json k = coachScene();
  k["vehicle"]["coaches"] = json::array({json::object(), {{"car_body", {{"mass", 60000}}}, {"length", 26.0}}});
  k["vehicle"]["coaches"][0]["length"] = 26.0;
  k["vehicle"]["coupling"] = {{"stiffness", 0.0}};
  const Scene listed = parseScene(k.dump(), "train.json");
  BOOST_TEST_REQUIRE(listed.wheel_weights.size() == 8u);
  BOOST_TEST(listed.wheel_weights[7] > listed.wheel_weights[0]);
}

// The report's comfort and unloading figures are those of the history's columns: the largest
// |acceleration| of the comfort probes and (Q0 - min Q) / Q0 from the F_w columns, recomputed here.
BOOST_AUTO_TEST_CASE(comfort_and_wheel_unloading_come_from_the_history) {
  json j = coachScene();
  j["output"]["probes"].push_back(
      {{"label", "above_front"}, {"body", "vehicle"}, {"part", "car_body"}, {"x", 8.75}, {"component", "Uy"},
       {"quantity", "acceleration"}});
  const Scene scene = parseScene(j.dump(), "coach.json");
  const ReducedModel model(scene.model);
  RunResult r = simulate(model, scene.run);
  BOOST_TEST_REQUIRE(r.ok, r.message);
  const RunReport rep = reportRun(scene, model, r);
  double b_v = 0;
  for (const std::string& l : scene.comfort_probes) {
    const int c = column(r, l + " [m/s^2]");
    for (const Eigen::VectorXd& row : r.rows) b_v = std::max(b_v, std::abs(row(c)));
  }
  BOOST_TEST(number(rep.extra, "comfort: max car-body vertical acceleration [m/s^2]") == b_v);
  // The probe at x = a is the comfort probe at the front pivot, the same rows.
  const int a = column(r, "above_front [m/s^2]"), f = column(r, "comfort_car_body_1_front [m/s^2]");
  for (const Eigen::VectorXd& row : r.rows) BOOST_TEST(row(a) == row(f));
  double worst = -1;
  for (int k = 0; k < 4; ++k) {
    const int c = column(r, "F_w" + std::to_string(k) + "_y [N]");
    double qmin = 1e300;  // F_w y < 0 in compression under gravity along -y
    for (const Eigen::VectorXd& row : r.rows) qmin = std::min(qmin, -row(c));
    const double q0 = scene.wheel_weights[k], dq = (q0 - qmin) / q0;
    BOOST_TEST(number(rep.extra, "wheel unloading: w" + std::to_string(k) + " dQ/Q0") == dq,
               boost::test_tools::tolerance(1e-12));
    worst = std::max(worst, dq);
  }
  BOOST_TEST(number(rep.extra, "wheel unloading: max dQ/Q0") == worst, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(worst > 0.0);  // the coach bounces on the bridge: some wheel unloads
}

BOOST_AUTO_TEST_CASE(bad_rail_vehicles_are_refused_with_the_key) {
  json j = coachScene();
  j["vehicle"].erase("bogie");
  checkMessage(errorOf(j), {"vehicle.bogie"});
  j = coachScene();
  j["vehicle"]["axle_distance"] = 18.0;
  checkMessage(errorOf(j), {"vehicle.axle_distance", "less than the bogie distance"});
  j = coachScene();
  j["vehicle"]["car_body"]["mass"] = -1.0;
  checkMessage(errorOf(j), {"vehicle.car_body.mass"});
  j = coachScene();
  j["vehicle"]["damping"] = {{"modal_ratio", 0.1}};
  checkMessage(errorOf(j), {"vehicle", "damping"});
  j = coachScene();
  j["vehicle"]["coupling"] = {{"stiffness", 1e6}};
  checkMessage(errorOf(j), {"vehicle.coupling", "joins coaches"});
  j = coachScene();
  j["vehicle"]["count"] = 2;
  j["vehicle"]["coach_length"] = 10.0;  // shorter than 2a + 2b with a coupling at its ends
  j["vehicle"]["coupling"] = {{"stiffness", 1e6}};
  checkMessage(errorOf(j), {"vehicle.coach_length", "at least bogie_distance + axle_distance = 20 m"});
  j = coachScene();
  j["output"]["probes"].push_back({{"label", "w"}, {"body", "vehicle"}, {"part", "wheelset_1"}, {"x", 1.0},
                                   {"component", "Uy"}});
  checkMessage(errorOf(j), {"output.probes[1].x", "no pitch"});
  j = coachScene();
  j["output"]["probes"].push_back({{"label", "w"}, {"body", "vehicle"}, {"part", "roof"}, {"component", "Uy"}});
  checkMessage(errorOf(j), {"output.probes[1].part", "car_body"});
  j = coachScene();
  j["output"]["probes"].push_back({{"label", "comfort_x"}, {"rail", 0}, {"fraction", 0.3}});
  checkMessage(errorOf(j), {"output.probes", "comfort_"});
  j = coachScene();
  j["loads"].erase("gravity");
  checkMessage(errorOf(j), {"vehicle.type", "gravity"});
}
