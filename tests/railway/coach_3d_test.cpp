// The spatial coach (makeRailVehicle3d, flextrack/railway/coach.hpp): its M, K, D against the
// equations of motion written by hand, its roll frequencies against the closed form, and a
// symmetric spatial coach on a symmetric 3D beam against the planar coach on the planar beam
// (docs/theory.md, "Rail vehicles", "In 3D").
#include <boost/test/unit_test.hpp>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "common/coach_equations.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/railway/coach.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;

namespace {

constexpr double kG = 9.81;
constexpr double kHalfGauge = 0.7175;  // [m], standard gauge 1.435 m
const Eigen::Vector3d kE = Eigen::Vector3d::UnitX(), kUp = Eigen::Vector3d::UnitY();
// Facing +x with y up, l = e x n = +z is the right.
const Eigen::Vector3d kLeft(0, 0, -kHalfGauge), kRight(0, 0, kHalfGauge);

CoachSpec spatialCoach() {
  CoachSpec c = testing::exampleCoach();
  c.car_body_roll_inertia = 1.0e5;
  c.bogie_roll_inertia = 2.0e3;
  c.secondary_half_spacing = 1.0;
  return c;
}

TrainSpec oneCoach() {
  TrainSpec t;
  t.coaches = {spatialCoach()};
  t.offset = 3.0;
  return t;
}

using testing::part;

/// The library's DOF of each hand-written coordinate: q = [y_c, theta_c, phi_c, y_b1, theta_b1,
/// phi_b1, y_b2, theta_b2, phi_b2, w_1L, w_1R, ..., w_4L, w_4R].
std::vector<int> handOrder(const RailVehicle& v) {
  const FeModel& m = v.model;
  std::vector<int> d;
  for (const char* p : {"car_body", "bogie_1", "bogie_2"})
    for (int c : {Uy, Rz, Rx}) d.push_back(m.dof(part(v, p), c));
  for (int k = 1; k <= 4; ++k)
    for (const char* side : {"_left", "_right"}) d.push_back(m.dof(part(v, "wheelset_" + std::to_string(k) + side), Uy));
  return d;
}

/// The spatial coach's spring matrix (k1, k2 per wheelset and per bogie, both sides) in the
/// hand-written coordinates. A point at x ahead of a body's centre and y to its right moves up
/// by y_body + x theta - y phi (pitch theta nose up about l = e x n, roll phi about e: e x l =
/// -n lowers the right side). Each side carries half of k: secondary springs at x = +-a, y = -+d2
/// between the car body and its bogie's centre line, primary springs at x = +-b, y = -+h between
/// the bogie and the wheel on that side. K = sum k delta^2 / 2 differentiated twice: for each
/// spring the outer product of its extension row.
Eigen::MatrixXd spatialSpringMatrix(double k1, double k2, double a, double b, double d2, double h) {
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(17, 17);
  const auto add = [&](const Eigen::VectorXd& row, double k) { K += k * row * row.transpose(); };
  for (int j = 0; j < 2; ++j) {  // bogie j at x = +a (front) or -a
    const double x = j == 0 ? a : -a;
    const int yb = 3 + 3 * j, tb = 4 + 3 * j, pb = 5 + 3 * j;
    for (double y : {-d2, d2}) {
      Eigen::VectorXd r = Eigen::VectorXd::Zero(17);
      r(0) = 1, r(1) = x, r(2) = -y;     // car body at (x, y)
      r(yb) = -1, r(pb) = y;             // bogie centre line at y
      add(r, k2 / 2);
    }
    for (int w = 0; w < 2; ++w) {  // its front (+b) and rear (-b) wheelset
      const double xb = w == 0 ? b : -b;
      for (int side = 0; side < 2; ++side) {
        const double y = side == 0 ? -h : h;
        Eigen::VectorXd r = Eigen::VectorXd::Zero(17);
        r(yb) = 1, r(tb) = xb, r(pb) = -y;   // bogie at (xb, y)
        r(9 + 4 * j + 2 * w + side) = -1;    // the wheel below it
        add(r, k1 / 2);
      }
    }
  }
  return K;
}

}  // namespace

using testing::fixedInterfaceEigenvalues;
using testing::nearest;

BOOST_AUTO_TEST_CASE(spatial_coach_matrices_match_the_hand_written_equations) {
  const CoachSpec c = spatialCoach();
  const RailVehicle v = makeRailVehicle3d(oneCoach(), kLeft, kRight, kE, kUp);
  const double a = c.bogie_distance / 2, b = c.axle_distance / 2;
  // 9 body DOFs and 8 wheels of 3 translations.
  BOOST_TEST(v.model.numDofs() == 9 + 24);
  const std::vector<int> d = handOrder(v);
  const Eigen::MatrixXd M(v.model.M), K(v.model.K), D(*v.model.D);
  const Eigen::MatrixXd Kh = spatialSpringMatrix(c.primary_stiffness, c.secondary_stiffness, a, b, 1.0, kHalfGauge);
  const Eigen::MatrixXd Dh = spatialSpringMatrix(c.primary_damping, c.secondary_damping, a, b, 1.0, kHalfGauge);
  Eigen::VectorXd mh(17);
  mh << c.car_body_mass, c.car_body_pitch_inertia, c.car_body_roll_inertia, c.bogie_mass, c.bogie_pitch_inertia,
      c.bogie_roll_inertia, c.bogie_mass, c.bogie_pitch_inertia, c.bogie_roll_inertia, Eigen::VectorXd::Constant(8, c.wheelset_mass / 2);
  // Entries: sums of at most four products of the inputs, a few ulps of the largest entry.
  for (int p = 0; p < 17; ++p)
    for (int q = 0; q < 17; ++q) {
      BOOST_TEST(std::abs(M(d[p], d[q]) - (p == q ? mh(p) : 0.0)) <= 1e-14 * mh.maxCoeff());
      BOOST_TEST(std::abs(K(d[p], d[q]) - Kh(p, q)) <= 1e-14 * Kh.cwiseAbs().maxCoeff(),
                 "K(" << p << "," << q << ") = " << K(d[p], d[q]) << ", by hand " << Kh(p, q));
      BOOST_TEST(std::abs(D(d[p], d[q]) - Dh(p, q)) <= 1e-14 * Dh.cwiseAbs().maxCoeff());
    }
  // The wheels' other translations: their mass, no spring; the wheels on their rails.
  for (int w = 0; w < 8; ++w) {
    const int node = v.contact_nodes[w];
    BOOST_TEST(v.contact_sides[w] == w % 2);
    BOOST_TEST(v.model.nodes(node, 2) == (w % 2 == 0 ? -kHalfGauge : kHalfGauge));
    for (int comp : {Ux, Uz}) {
      const int i = v.model.dof(node, comp);
      BOOST_TEST(M(i, i) == c.wheelset_mass / 2);
      BOOST_TEST(K.row(i).norm() == 0.0);
    }
  }
  // Statics: each wheel carries half of the planar wheelset's m_c/4 + m_b/2 + m_w.
  const double q0 = kG * (c.car_body_mass / 4 + c.bogie_mass / 2 + c.wheelset_mass) / 2;
  for (double q : staticWheelLoads(v, Eigen::Vector3d(0, -kG, 0))) BOOST_TEST(std::abs(q - q0) <= 1e-10 * q0);
}

BOOST_AUTO_TEST_CASE(roll_frequencies_match_the_closed_form) {
  for (double primary_scale : {1.0, 1e6}) {  // and with nearly rigid bogies
    TrainSpec t = oneCoach();
    t.coaches[0].primary_stiffness *= primary_scale;
    const CoachSpec& c = t.coaches[0];
    const Eigen::VectorXd lambda = fixedInterfaceEigenvalues(makeRailVehicle3d(t, kLeft, kRight, kE, kUp));
    BOOST_TEST_REQUIRE(lambda.size() == 9);
    // Roll stiffness of the car body on one bogie: two springs k2 / 2 at -+d2, k_s = k2 d2^2;
    // of a bogie on its wheels: four springs k1 / 2 at -+h, k_p = 2 k1 h^2. Bogies rolling alike:
    //   J_c phi_c'' + 2 k_s (phi_c - phi_b) = 0,  J_b phi_b'' + k_s (phi_b - phi_c) + k_p phi_b = 0;
    // bogies rolling against each other (the car body still): J_b phi'' + (k_s + k_p) phi = 0.
    const double ks = c.secondary_stiffness * 1.0 * 1.0, kp = 2 * c.primary_stiffness * kHalfGauge * kHalfGauge;
    const double Jc = c.car_body_roll_inertia, Jb = c.bogie_roll_inertia;
    const double tr = 2 * ks / Jc + (ks + kp) / Jb, det = 2 * ks * kp / (Jc * Jb);
    const double disc = std::sqrt(tr * tr - 4 * det);
    const double low = 2 * det / (tr + disc), high = (tr + disc) / 2, anti = (ks + kp) / Jb;
    // Tolerance: eps lambda_max / lambda of the eigensolver (lambda_max / low ~ 1e3, and 1e9
    // with the stiff primary): 1e-11 and 1e-5.
    const double tol = primary_scale == 1.0 ? 1e-11 : 1e-5;
    for (double root : {low, high, anti}) BOOST_TEST(nearest(lambda, root) <= tol, "omega^2 = " << root);
    BOOST_TEST_MESSAGE("car-body roll: " << std::sqrt(low) << " rad/s (primary x " << primary_scale << ")");
    // On rigid bogies the car body rolls on the secondary springs alone, k_roll = 2 k_s:
    // low = 2 k_s / J_c (1 - O(k_s / k_p)), k_s / k_p = 2e-7 with the stiff primary.
    if (primary_scale > 1) BOOST_TEST(std::abs(low - 2 * ks / Jc) <= 1e-6 * low);
  }
}

namespace {

/// A coach over a beam of 15 m, planar or spatial (the beam in 3D with two rails at -+h on its
/// axis, the coach symmetric), with the contact rigid or a spring (the planar coach's spring is a
/// wheelset's, the two of the spatial one in parallel).
nlohmann::json coachOnBeam(bool spatial, double contact_stiffness) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "structure": {"type": "beam", "length": 15.0, "elements": 12, "E": 2.1e11, "A": 0.6,
                  "I": 0.08, "mass_per_length": 15000.0, "modes": {"count": 4, "kind": "transverse"},
                  "damping": {"modal_ratio": 0.01}},
    "vehicle": {"type": "rail_vehicle", "offset": -12.0,
                "car_body": {"mass": 41750, "pitch_inertia": 2.08e6},
                "bogie": {"mass": 3040, "pitch_inertia": 3930},
                "wheelset": {"mass": 1780},
                "primary": {"stiffness": 1.18e6, "damping": 3.92e4},
                "secondary": {"stiffness": 5.3e5, "damping": 9.0e4},
                "bogie_distance": 17.5, "axle_distance": 2.5},
    "motion": {"type": "constant_speed", "speed": 60.0},
    "loads": {"gravity": [0.0, -9.81]},
    "initial": {"type": "static"},
    "integrator": {"dt": 5e-4},
    "time": {"end": "exit", "after": 0.2},
    "output": {"energy": false, "probes": [{"label": "mid", "rail": 0, "fraction": 0.5},
      {"label": "deck_acc", "rail": 0, "fraction": 0.5, "quantity": "acceleration"},
      {"label": "cb", "body": "vehicle", "part": "car_body", "x": 8.75, "component": "Uy", "quantity": "acceleration"},
      {"label": "pitch", "body": "vehicle", "part": "car_body", "component": "Rz", "quantity": "acceleration"}]}
  })");
  if (contact_stiffness > 0) j["vehicle"]["contact_stiffness"] = spatial ? contact_stiffness / 2 : contact_stiffness;
  if (!spatial) return j;
  j["structure"].update({{"dim", 3}, {"Iy", 8.0}, {"J", 1.0}, {"G", 8e10}});
  j["rails"] = {{{"along", "beam"}, {"offset", {{"lateral", -kHalfGauge}}}},
                {{"along", "beam"}, {"offset", {{"lateral", kHalfGauge}}}}};
  j["loads"]["gravity"] = {0.0, -9.81, 0.0};
  j["vehicle"]["car_body"]["roll_inertia"] = 1.0e5;
  j["vehicle"]["bogie"]["roll_inertia"] = 2.0e3;
  j["vehicle"]["secondary"]["half_spacing"] = 1.0;
  return j;
}

RunResult run(const nlohmann::json& j) {
  const Scene scene = parseScene(j.dump(), "coach.json");
  const RunResult r = simulate(ReducedModel(scene.model), scene.run);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  return r;
}

int column(const RunResult& r, const std::string& name) {
  for (std::size_t c = 0; c < r.columns.size(); ++c)
    if (r.columns[c] == name) return static_cast<int>(c);
  BOOST_FAIL("no column " + name);
  return -1;
}

}  // namespace

// The symmetric spatial coach loads both rails alike, so the beam neither twists nor bends
// sideways: with the same in-plane bending modes kept, its vertical response and the coach's
// bounce and pitch are the planar ones. The two runs differ by round-off only: their modes come
// from different eigen solves (of 36 and 66 DOFs), each to ~1e-13 of the mode for modes whose
// frequencies are 4x apart, and the damped run does not amplify it; 1e-11 of each column's
// largest value (the runs agree to 9e-13 and better, rigid contact and springs).
BOOST_AUTO_TEST_CASE(symmetric_spatial_coach_reproduces_the_planar_one) {
  for (double kc : {0.0, 3.0e9}) {
    const RunResult r2 = run(coachOnBeam(false, kc)), r3 = run(coachOnBeam(true, kc));
    BOOST_TEST_REQUIRE(r2.rows.size() == r3.rows.size());
    for (const char* name : {"mid [m]", "deck_acc [m/s^2]", "cb [m/s^2]", "pitch [rad/s^2]",
                             "comfort_car_body_1_front [m/s^2]", "comfort_car_body_1_rear [m/s^2]"}) {
      const int c2 = column(r2, name), c3 = column(r3, name);
      double peak = 0, diff = 0;
      for (std::size_t k = 0; k < r2.rows.size(); ++k) {
        peak = std::max(peak, std::abs(r2.rows[k](c2)));
        diff = std::max(diff, std::abs(r2.rows[k](c2) - r3.rows[k](c3)));
      }
      BOOST_TEST_MESSAGE(name << " (contact " << kc << "): peak " << peak << ", difference " << diff / peak);
      BOOST_TEST(peak > 0.0);
      BOOST_TEST(diff <= 1e-11 * peak, name << " (contact " << kc << "): " << diff / peak);
    }
    // The planar wheelset's contact force is the sum of its two wheels'.
    for (int w = 0; w < 4; ++w) {
      const int c2 = column(r2, "F_w" + std::to_string(w) + "_y [N]");
      const int cl = column(r3, "F_w" + std::to_string(2 * w) + "_y [N]");
      const int cr = column(r3, "F_w" + std::to_string(2 * w + 1) + "_y [N]");
      double peak = 0, diff = 0;
      for (std::size_t k = 0; k < r2.rows.size(); ++k) {
        peak = std::max(peak, std::abs(r2.rows[k](c2)));
        diff = std::max(diff, std::abs(r2.rows[k](c2) - r3.rows[k](cl) - r3.rows[k](cr)));
      }
      BOOST_TEST(diff <= 1e-11 * peak, "wheelset " << w << ": " << diff / peak);
    }
  }
}

BOOST_AUTO_TEST_CASE(bad_spatial_inputs_are_refused) {
  TrainSpec t = oneCoach();
  t.coaches[0].car_body_roll_inertia = 0;
  BOOST_CHECK_THROW(makeRailVehicle3d(t, kLeft, kRight, kE, kUp), std::invalid_argument);
  t = oneCoach();
  BOOST_CHECK_THROW(makeRailVehicle3d(t, kRight, kLeft, kE, kUp), std::invalid_argument);  // sides swapped
  BOOST_CHECK_THROW(makeRailVehicle3d(t, kLeft, kRight + kE, kE, kUp), std::invalid_argument);  // staggered
  // Scenes: roll inertia on a planar structure, a spatial coach without one.
  nlohmann::json j = coachOnBeam(false, 0);
  j["vehicle"]["car_body"]["roll_inertia"] = 1e5;
  BOOST_CHECK_THROW(parseScene(j.dump(), "coach.json"), std::exception);
  j = coachOnBeam(true, 0);
  j["vehicle"]["bogie"].erase("roll_inertia");
  BOOST_CHECK_THROW(parseScene(j.dump(), "coach.json"), std::exception);
}
