// The moving-mass limit of a coach: with a very stiff suspension the bodies move with their
// wheels as one rigid mechanism, w -> (y_b = (w_1 + w_2)/2, theta_b = (w_1 - w_2)/(2b), y_c =
// (y_b1 + y_b2)/2, theta_c = (y_b1 - y_b2)/(2a)) = T w, and the coach is a set of rigid masses on
// its wheels with the mass matrix T^T M T + m_w I (not diagonal: the car body couples its
// wheels). The coach is statically determinate, so this T is also the static condensation of
// its internal DOFs for any stiffness: with no fixed-interface mode kept (modes 0) the reduced
// coach is that rigid-mass vehicle exactly, and with all modes it tends to it as the
// suspension stiffens. The rigid-mass vehicle is built here by hand.
#include <boost/test/unit_test.hpp>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "common/coach_equations.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;

namespace {

constexpr double kOffset = -11.0;

nlohmann::json coachOnBeam(const CoachSpec& c, double stiffening, int modes) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "structure": {"type": "beam", "length": 30.0, "elements": 10, "E": 2.1e11, "A": 0.1,
                  "I": 0.05, "mass_per_length": 5000.0, "modes": 6, "damping": {"modal_ratio": 0.02}},
    "motion": {"type": "constant_speed", "speed": 40.0},
    "loads": {"gravity": [0.0, -9.81]},
    "initial": {"type": "static"},
    "integrator": {"dt": 5e-4},
    "time": {"end": "exit"},
    "output": {"energy": false, "probes": [{"label": "mid", "rail": 0, "fraction": 0.5}]}
  })");
  j["vehicle"] = {{"type", "rail_vehicle"},
                  {"offset", kOffset},
                  {"modes", modes},
                  {"car_body", {{"mass", c.car_body_mass}, {"pitch_inertia", c.car_body_pitch_inertia}}},
                  {"bogie", {{"mass", c.bogie_mass}, {"pitch_inertia", c.bogie_pitch_inertia}}},
                  {"wheelset", {{"mass", c.wheelset_mass}}},
                  {"primary", {{"stiffness", stiffening * c.primary_stiffness}, {"damping", c.primary_damping}}},
                  {"secondary", {{"stiffness", stiffening * c.secondary_stiffness}, {"damping", c.secondary_damping}}},
                  {"bogie_distance", c.bogie_distance},
                  {"axle_distance", c.axle_distance}};
  return j;
}

/// The rigid-mass vehicle: four wheel nodes (Ux, Uy) with M_yy = T^T M_bodies T + m_w I and
/// M_xx = m_w I (the coach's bodies have no longitudinal DOF), K = 0.
FeModel rigidCoach(const CoachSpec& c, const FeModel& coach, const std::vector<Wheel>& wheels) {
  const double a = c.bogie_distance / 2, b = c.axle_distance / 2;
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(6, 4);  // rows y_c, theta_c, y_b1, theta_b1, y_b2, theta_b2
  T.row(2) << 0.5, 0.5, 0, 0;
  T.row(3) << 0.5 / b, -0.5 / b, 0, 0;
  T.row(4) << 0, 0, 0.5, 0.5;
  T.row(5) << 0, 0, 0.5 / b, -0.5 / b;
  T.row(0) = 0.5 * (T.row(2) + T.row(4));
  T.row(1) = (T.row(2) - T.row(4)) / (2 * a);
  const Eigen::MatrixXd Mb = testing::coachMatrices(c).M.topLeftCorner(6, 6);
  const Eigen::MatrixXd Myy = T.transpose() * Mb * T + c.wheelset_mass * Eigen::MatrixXd::Identity(4, 4);
  FeModel m;
  m.dim = 2;
  m.nodes.resize(4, 3);
  m.dof = Eigen::Matrix<int, Eigen::Dynamic, 6>::Constant(4, 6, -1);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(8, 8);
  for (int k = 0; k < 4; ++k) {
    m.nodes.row(k) = coach.nodes.row(wheels[k].node);
    m.dof(k, Ux) = 2 * k;
    m.dof(k, Uy) = 2 * k + 1;
    M(2 * k, 2 * k) = c.wheelset_mass;
    for (int l = 0; l < 4; ++l) M(2 * k + 1, 2 * l + 1) = Myy(k, l);
  }
  m.M = M.sparseView();
  m.K.resize(8, 8);
  m.name = "rigid coach";
  return m;
}

/// The midspan deflection history of a run of `spec` with the scene's run, rail probes only.
std::vector<double> midspan(const ModelSpec& spec, RunSpec run) {
  run.probes.resize(1);  // "mid" (the comfort probes name the coach's nodes)
  const ReducedModel model(spec);
  const RunResult r = simulate(model, run);
  BOOST_TEST_REQUIRE(r.ok, r.message);
  std::vector<double> w;
  for (const Eigen::VectorXd& row : r.rows) w.push_back(row(3));
  return w;
}

double maxDifference(const std::vector<double>& a, const std::vector<double>& b) {
  BOOST_TEST_REQUIRE(a.size() == b.size());
  double d = 0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k] - b[k]));
  return d;
}

}  // namespace

BOOST_AUTO_TEST_CASE(statically_condensed_coach_is_the_rigid_mass_vehicle) {
  const CoachSpec c = testing::exampleCoach();
  const Scene scene = parseScene(coachOnBeam(c, 1.0, 0).dump(), "coach.json");
  ModelSpec rigid = scene.model;
  rigid.vehicle = rigidCoach(c, scene.model.vehicle, scene.model.wheels);
  rigid.vehicle_damping = DampingSpec{};
  for (int k = 0; k < 4; ++k) rigid.wheels[k].node = k;
  const std::vector<double> coach = midspan(scene.model, scene.run), hand = midspan(rigid, scene.run);
  double peak = 0;
  for (double w : hand) peak = std::max(peak, std::abs(w));
  // The same equations up to the round-off of phi~2 = -K_nn^-1 K_nc (cond(K_nn) ~ 1e4: ~1e-12)
  // and of D_cc = phi~2^T D phi~2 (zero in exact arithmetic: the dampers do not stretch in a
  // rigid motion): 1e-9 of the peak deflection leaves three orders for their growth over the run.
  BOOST_TEST_MESSAGE("modes 0: max |w_coach - w_rigid| = " << maxDifference(coach, hand) << " m of " << peak);
  BOOST_TEST(maxDifference(coach, hand) <= 1e-9 * peak);
  // With its suspension's dynamics (all modes) the coach is a different vehicle: far from it.
  const Scene sprung = parseScene(coachOnBeam(c, 1.0, 6).dump(), "coach.json");
  BOOST_TEST(maxDifference(midspan(sprung.model, sprung.run), hand) > 1e-3 * peak);
}

BOOST_AUTO_TEST_CASE(stiffening_suspension_tends_to_the_rigid_mass_vehicle) {
  const CoachSpec c = testing::exampleCoach();
  const Scene base = parseScene(coachOnBeam(c, 1.0, 0).dump(), "coach.json");
  ModelSpec rigid = base.model;
  rigid.vehicle = rigidCoach(c, base.model.vehicle, base.model.wheels);
  rigid.vehicle_damping = DampingSpec{};
  for (int k = 0; k < 4; ++k) rigid.wheels[k].node = k;
  const std::vector<double> hand = midspan(rigid, base.run);
  // The suspension's deflection under the bridge's motion falls as 1/k (its modes' share of the
  // response as (omega / omega_suspension)^2): 10 times stiffer, the difference falls by about
  // 10 (at least 5 asked). Stiffer still, the suspension's modes pass omega dt ~ 1 at this step
  // (the bogie bounce at 30 sqrt(k / k_0) rad/s) and the integrator, not the model, sets the
  // difference.
  std::vector<double> diff;
  for (double f : {1e1, 1e2}) {
    const Scene s = parseScene(coachOnBeam(c, f, 6).dump(), "coach.json");
    diff.push_back(maxDifference(midspan(s.model, s.run), hand));
    BOOST_TEST_MESSAGE("suspension x " << f << ": max |w_coach - w_rigid| = " << diff.back() << " m");
  }
  BOOST_TEST(diff[1] < diff[0] / 5);
}
