// A coach on rigid track over a harmonic rail profile (vehicle type "rail_vehicle" through
// the scene reader, the reduction and the run): the steady-state car-body bounce and pitch
// accelerations against the coach's frequency response with the four wheel inputs delayed by
// the axle positions, computed here from the hand-written 10-DOF equations
// (tests/common/coach_equations.hpp) with complex arithmetic.
#include <boost/test/unit_test.hpp>

#include <Eigen/Dense>
#include <complex>
#include <nlohmann/json.hpp>
#include <numbers>

#include "common/coach_equations.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;
using cd = std::complex<double>;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kAmplitude = 0.002, kSpeed = 30.0, kOffset = -400.0, kEnd = 8.0;

/// The coach far ahead of a bridge: every wheel stays on the rigid approach track, which
/// carries the profile (docs/scene-format.md, "track"), for the whole run.
nlohmann::json coachScene(const CoachSpec& c, double wavelength) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "structure": {"type": "beam", "length": 30.0, "elements": 10, "E": 2.1e11, "A": 0.1,
                  "I": 0.05, "mass_per_length": 5000.0, "modes": 4},
    "motion": {"type": "constant_speed", "speed": 30.0},
    "loads": {"gravity": [0.0, -9.81]},
    "initial": {"type": "static"},
    "integrator": {"dt": 1e-3},
    "output": {"dt": 1e-3, "wheel_forces": false, "energy": false, "probes": [
      {"label": "bounce", "body": "vehicle", "part": "car_body", "component": "Uy", "quantity": "acceleration"},
      {"label": "pitch", "body": "vehicle", "part": "car_body", "component": "Rz", "quantity": "acceleration"},
      {"label": "front", "body": "vehicle", "part": "car_body", "x": 5.0, "component": "Uy",
       "quantity": "acceleration"}]}
  })");
  j["time"] = {{"end", kEnd}};
  j["vehicle"] = {{"type", "rail_vehicle"},
                  {"offset", kOffset},
                  {"car_body", {{"mass", c.car_body_mass}, {"pitch_inertia", c.car_body_pitch_inertia}}},
                  {"bogie", {{"mass", c.bogie_mass}, {"pitch_inertia", c.bogie_pitch_inertia}}},
                  {"wheelset", {{"mass", c.wheelset_mass}}},
                  {"primary", {{"stiffness", c.primary_stiffness}, {"damping", c.primary_damping}}},
                  {"secondary", {{"stiffness", c.secondary_stiffness}, {"damping", c.secondary_damping}}},
                  {"bogie_distance", c.bogie_distance},
                  {"axle_distance", c.axle_distance}};
  j["track"] = {{"irregularity",
                 {{"type", "harmonics"}, {"components", {{{"amplitude", kAmplitude}, {"wavelength", wavelength}}}}}}};
  return j;
}

int column(const RunResult& r, const std::string& name) {
  for (std::size_t c = 0; c < r.columns.size(); ++c)
    if (r.columns[c] == name) return static_cast<int>(c);
  BOOST_FAIL("no column " + name);
  return -1;
}

/// Least-squares fit y = Re(Y e^{i omega t}) + c over the rows with t >= t_from: Y.
cd fitHarmonic(const RunResult& r, int col, double omega, double t_from) {
  std::vector<Eigen::Vector3d> rows;
  std::vector<double> y;
  for (const Eigen::VectorXd& row : r.rows)
    if (row(0) >= t_from) {
      rows.emplace_back(std::cos(omega * row(0)), std::sin(omega * row(0)), 1.0);
      y.push_back(row(col));
    }
  Eigen::MatrixXd A(rows.size(), 3);
  Eigen::VectorXd b(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) A.row(k) = rows[k].transpose(), b(k) = y[k];
  const Eigen::Vector3d p = A.colPivHouseholderQr().solve(b);
  return {p(0), -p(1)};  // a cos + b sin = Re((a - i b) e^{i omega t})
}

}  // namespace

BOOST_AUTO_TEST_CASE(steady_state_bounce_and_pitch_match_the_frequency_response) {
  const CoachSpec c = testing::exampleCoach();
  const testing::CoachMatrices m = testing::coachMatrices(c);
  const double a = c.bogie_distance / 2, b = c.axle_distance / 2;
  // Wavelengths that put the excitation near the car-body modes (0.8 Hz bounce, 1 Hz pitch at
  // 30 m/s: lambda ~ 30-40 m), between them and the bogie modes, and where the bogie-pitch
  // filter 2b / lambda matters.
  for (double wavelength : {37.0, 25.0, 11.0, 4.0}) {
    const Scene scene = parseScene(coachScene(c, wavelength).dump(), "coach.json");
    const ReducedModel model(scene.model);
    const RunResult r = simulate(model, scene.run);
    BOOST_TEST_REQUIRE(r.ok, r.message);
    // Wheel k at rail coordinate sigma = s + d_k, s = v t: w_k = A sin(omega t + 2 pi d_k / lambda)
    // = Re(A e^{i (2 pi d_k / lambda - pi / 2)} e^{i omega t}).
    const double omega = 2 * kPi * kSpeed / wavelength;
    const double d[4] = {kOffset + a + b, kOffset + a - b, kOffset - a + b, kOffset - a - b};
    Eigen::VectorXcd W(4);
    for (int k = 0; k < 4; ++k) W(k) = kAmplitude * std::exp(cd(0, 2 * kPi * d[k] / wavelength - kPi / 2));
    const Eigen::VectorXcd X = testing::coachResponse(m, omega, W);
    const cd bounce = -omega * omega * X(0), pitch = -omega * omega * X(1);
    const cd front = bounce + 5.0 * pitch;
    // The fit over the last 4 s (an integer number of periods is not needed with the constant
    // and both phases fitted). The transient from the static start decays as exp(-zeta w t)
    // with zeta w >= 2.1 1/s for the least damped (car-body bounce) mode: e^-8 ~ 3e-4 of its
    // start, and the least-squares fit over many periods averages it further. The
    // generalized-alpha steady state at frequency omega differs from the exact one by
    // O((omega dt)^2) <= (0.047)^2 = 2e-3 at the shortest wavelength. 3e-3 of the largest of
    // the three amplitudes.
    const double t_from = kEnd - 4.0;
    const cd fb = fitHarmonic(r, column(r, "bounce [m/s^2]"), omega, t_from);
    const cd fp = fitHarmonic(r, column(r, "pitch [rad/s^2]"), omega, t_from);
    const cd ff = fitHarmonic(r, column(r, "front [m/s^2]"), omega, t_from);
    const double scale = std::max({std::abs(bounce), std::abs(pitch) * a, std::abs(front)});
    BOOST_TEST_MESSAGE("lambda " << wavelength << " m: bounce " << std::abs(fb) << " (closed form "
                                 << std::abs(bounce) << ") m/s^2, pitch " << std::abs(fp) << " ("
                                 << std::abs(pitch) << ") rad/s^2, errors " << std::abs(fb - bounce) / scale
                                 << ", " << std::abs(fp - pitch) * a / scale << ", " << std::abs(ff - front) / scale);
    BOOST_TEST(std::abs(fb - bounce) <= 3e-3 * scale, "lambda " << wavelength << ": bounce " << fb << " vs " << bounce);
    BOOST_TEST(std::abs(fp - pitch) * a <= 3e-3 * scale, "lambda " << wavelength << ": pitch " << fp << " vs " << pitch);
    BOOST_TEST(std::abs(ff - front) <= 3e-3 * scale, "lambda " << wavelength << ": x = 5 m " << ff << " vs " << front);
  }
}

// With a contact spring k_H per wheel the wheelsets are internal DOFs riding on the profile
// through k_H: (K + k_H E - omega^2 M + i omega C) X = k_H E^T W over all ten DOFs, E the
// wheelset rows. k_H = 2e7 N/m (softer than a Hertz contact, ~1.5e9, so that it shows) puts the
// wheelset-on-contact-spring mode at sqrt(k_H / m_w) = 106 rad/s, so at the wavelengths below
// (omega = 31 .. 47 rad/s) the spring changes the response by ~ (omega / 106)^2 = 9 .. 20 %: the
// rigid-contact answer fails the same tolerance.
BOOST_AUTO_TEST_CASE(contact_spring_response_matches_the_frequency_response) {
  const CoachSpec c = testing::exampleCoach();
  const testing::CoachMatrices m = testing::coachMatrices(c);
  const double kH = 2e7, a = c.bogie_distance / 2, b = c.axle_distance / 2;
  for (double wavelength : {6.0, 4.0}) {
    nlohmann::json j = coachScene(c, wavelength);
    j["vehicle"]["contact_stiffness"] = kH;
    const Scene scene = parseScene(j.dump(), "coach.json");
    const ReducedModel model(scene.model);
    const RunResult r = simulate(model, scene.run);
    BOOST_TEST_REQUIRE(r.ok, r.message);
    const double omega = 2 * kPi * kSpeed / wavelength;
    const double d[4] = {kOffset + a + b, kOffset + a - b, kOffset - a + b, kOffset - a - b};
    Eigen::VectorXcd f = Eigen::VectorXcd::Zero(10);
    for (int k = 0; k < 4; ++k) f(6 + k) = kH * kAmplitude * std::exp(cd(0, 2 * kPi * d[k] / wavelength - kPi / 2));
    Eigen::MatrixXcd A = m.K.cast<cd>() + cd(0, omega) * m.C.cast<cd>() - omega * omega * m.M.cast<cd>();
    for (int k = 6; k < 10; ++k) A(k, k) += kH;
    const Eigen::VectorXcd X = A.partialPivLu().solve(f);
    const cd bounce = -omega * omega * X(0), pitch = -omega * omega * X(1);
    // The rigid-contact response of the same coach, which the spring must move away from.
    Eigen::VectorXcd W(4);
    for (int k = 0; k < 4; ++k) W(k) = f(6 + k) / kH;
    const cd rigid = -omega * omega * testing::coachResponse(m, omega, W)(0);
    const cd fb = fitHarmonic(r, column(r, "bounce [m/s^2]"), omega, kEnd - 4.0);
    const cd fp = fitHarmonic(r, column(r, "pitch [rad/s^2]"), omega, kEnd - 4.0);
    const double scale = std::max(std::abs(bounce), std::abs(pitch) * a);
    BOOST_TEST_MESSAGE("lambda " << wavelength << " m, contact spring: bounce " << std::abs(fb) << " (closed form "
                                 << std::abs(bounce) << ", rigid contact " << std::abs(rigid) << "), errors "
                                 << std::abs(fb - bounce) / scale << ", " << std::abs(fp - pitch) * a / scale);
    // Tolerance as above (the same step and fit); the spring's effect must exceed it.
    BOOST_TEST(std::abs(rigid - bounce) > 3 * 3e-3 * scale);
    BOOST_TEST(std::abs(fb - bounce) <= 3e-3 * scale);
    BOOST_TEST(std::abs(fp - pitch) * a <= 3e-3 * scale);
  }
}
