// Lift-off detection (lib/src/simulation/lift_off.cpp) against the moving-mass series of
// validation/series (sine-mode Galerkin with full inertial coupling, GSL rk8pd): a single mass
// crossing an undamped pinned beam (no self weight, as the series) whose contact force the
// series finds turning tensile; the first lift-off time of flextrack against the series' first
// sign change of the contact force.
#define BOOST_TEST_MODULE lift_off
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <numbers>
#include <string>

#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "series/series.hpp"

namespace fs = flextrack::validation::series;
using namespace flextrack;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double L = 20, EI = 2.1e11 * 0.01, rhoA = 1000, g = 9.81;
constexpr int kModes = 12;  // transverse modes, in both models (the same truncation)

// The paper's example-1 beam (40 elements) with one mass m = mu rho L at speed parameter alpha.
std::string sceneText(double alpha, double mu, const std::string& on_lift_off) {
  return R"({"structure": {"type": "beam", "dim": 2, "length": 20.0, "elements": 40, "E": 2.1e11, "A": 0.1,
             "I": 0.01, "mass_per_length": 1000.0, "mass": "consistent", "ends": "pinned-pinned",
             "modes": {"count": 12, "kind": "transverse"}},
  "nondimensional": {"alpha": )" + std::to_string(alpha) + R"(},
  "vehicle": {"type": "wheels", "masses": [)" + std::to_string(mu * rhoA * L) + R"(], "offsets": [0.0]},
  "rails": [{"along": "beam"}], "motion": {"type": "constant_speed", "s0": 0.0},
  "loads": {"gravity": [0.0, -9.81], "gravity_on_structure": false}, "initial": {"type": "rest"},
  "integrator": {"type": "generalized_alpha", "steps": 16000, "rho_inf": 1.0},
  "time": {"start": 0.0, "end": "exit"}, "contact": {"on_lift_off": ")" + on_lift_off + R"("},
  "output": {"samples": 400}})";
}

struct SeriesCrossing {
  double t = -1;       // first sign change of R [s] (-1: none)
  double slope = 0;    // dR/dt there [N/s]
  fs::MovingMassResult r;
};

SeriesCrossing seriesLiftOff(double v, double m, const Eigen::VectorXd& times) {
  fs::PinnedBeam beam;
  beam.length = L;
  beam.EI = EI;
  beam.rho = rhoA;
  fs::MovingMassOptions opt;
  opt.n_modes = kModes;
  opt.speed = v;
  SeriesCrossing out;
  out.r = fs::simulatePinnedMovingMasses(beam, {fs::Wheel::withGravity(m, g, 0.0)}, opt, times,
                                         Eigen::VectorXd::Constant(1, L / 2));
  for (Eigen::Index i = 1; i < times.size(); ++i) {
    const double R0 = out.r.contact_force(i - 1, 0), R1 = out.r.contact_force(i, 0);
    if (R0 >= 0 && R1 < 0) {
      out.t = times(i - 1) + (times(i) - times(i - 1)) * R0 / (R0 - R1);
      out.slope = (R1 - R0) / (times(i) - times(i - 1));
      break;
    }
  }
  return out;
}

}  // namespace

// (alpha, mu) = (1.5, 0.5): lift-off in the span; (0.5, 0.5): near the exit support, where the
// series' force converges slowly in the number of modes - but both models keep the same 12.
BOOST_DATA_TEST_CASE(first_lift_off_time_matches_the_series_sign_change,
                     boost::unit_test::data::make({1.5, 0.5}) ^ boost::unit_test::data::make({0.5, 0.5}), alpha, mu) {
  const double m = mu * rhoA * L;
  const Scene scene = parseScene(sceneText(alpha, mu, "warn"), "lift_off.json");
  const ReducedModel model(scene.model);
  const double w1 = std::sqrt(model.structureModes().lambda(0));
  const double v = alpha * w1 * L / kPi;
  const RunResult r = simulate(model, scene.run);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  BOOST_REQUIRE(r.lift_off.checked);
  BOOST_REQUIRE(r.lift_off.detected);
  BOOST_TEST(r.lift_off.wheel == 0);
  BOOST_TEST(r.lift_off.on_structure);

  // The series on a grid of 20000 intervals over the crossing (the sign change interpolated
  // linearly: error ~ h^2 |R''| / (8 |R'|), below 1e-7 s here).
  const int n = 20000;
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(n + 1, 0.0, L / v);
  const SeriesCrossing ref = seriesLiftOff(v, m, times);
  BOOST_REQUIRE_MESSAGE(ref.t > 0, "the series shows no tensile contact force");
  const double x_ref = v * ref.t;
  BOOST_TEST_MESSAGE("series: R turns tensile at t = " << ref.t << " s (x = " << x_ref << " m), dR/dt = " << ref.slope
                                                      << " N/s; flextrack: t = " << r.lift_off.t << " s (s = "
                                                      << r.lift_off.s << " m)");
  // The series' force is reliable away from the supports (moving_mass.hpp): the case is chosen
  // so that the sign change falls there.
  BOOST_REQUIRE(x_ref > 0.05 * L && x_ref < 0.95 * L);

  // Tolerance: the time error of a root is the error of the function divided by its slope.
  // The two models differ by the FE dispersion of the kept modes (40 Hermite elements, mode 12:
  // (k h)^4 / 2880 = 8e-4 in frequency) and the trapezoidal rule's phase error
  // (omega_12 dt)^2 / 12 = 1.4e-4 over a crossing of omega_12 T = 300 rad; both act on the
  // higher modes, which carry the contact force's fast part. Measured directly: the largest
  // difference of the two contact forces over the crossing up to the lift-off, against the
  // weight m g; the test requires it below 5 % of m g (an independent check of the force) and
  // the lift-off time within twice that difference over the slope, plus one step (the
  // observer interpolates between steps, the error of which is below a step).
  const int col = [&] {
    for (std::size_t c = 0; c < r.columns.size(); ++c)
      if (r.columns[c] == "F_w0_y [N]") return static_cast<int>(c);
    return -1;
  }();
  BOOST_REQUIRE(col >= 0);
  Eigen::VectorXd t_out(static_cast<Eigen::Index>(r.rows.size()));
  for (std::size_t i = 0; i < r.rows.size(); ++i) t_out(static_cast<Eigen::Index>(i)) = r.rows[i](0);
  const SeriesCrossing at_rows = seriesLiftOff(v, m, t_out);
  double dR = 0;
  for (std::size_t i = 0; i < r.rows.size() && r.rows[i](0) <= ref.t; ++i)
    dR = std::max(dR, std::abs(-r.rows[i](col) - at_rows.r.contact_force(static_cast<Eigen::Index>(i), 0)));
  BOOST_TEST_MESSAGE("largest force difference before the lift-off: " << dR << " N of m g = " << m * g << " N");
  BOOST_TEST(dR < 0.05 * m * g);
  const double dt = scene.run.integrator.dt;
  const double tol = 2 * dR / std::abs(ref.slope) + dt;
  BOOST_TEST(std::abs(r.lift_off.t - ref.t) < tol, "lift-off at " << r.lift_off.t << " s, series " << ref.t
                                                                    << " s, tolerance " << tol << " s");
  BOOST_TEST(std::abs(r.lift_off.s - v * r.lift_off.t) < 1e-9 * L);
  bool noted = false;
  for (const std::string& note : r.notes) noted = noted || note.find("lift-off: ") == 0;
  BOOST_TEST(noted);
}

BOOST_AUTO_TEST_CASE(on_lift_off_stop_ends_the_run_incomplete_at_the_lift_off) {
  const Scene warn = parseScene(sceneText(1.5, 0.5, "warn"), "lift_off.json");
  const Scene stop = parseScene(sceneText(1.5, 0.5, "stop"), "lift_off.json");
  BOOST_TEST(static_cast<int>(stop.run.on_lift_off) == static_cast<int>(LiftOffPolicy::Stop));
  const ReducedModel model(stop.model);
  const RunResult a = simulate(model, warn.run), b = simulate(model, stop.run);
  BOOST_REQUIRE(a.ok);
  BOOST_TEST(!b.ok);
  BOOST_TEST(b.message.find("lift-off") != std::string::npos);
  BOOST_TEST(b.lift_off.detected);
  BOOST_TEST(b.lift_off.t == a.lift_off.t);  // the same walk up to there
  BOOST_REQUIRE(!b.rows.empty());
  BOOST_TEST(b.rows.back()(0) <= b.lift_off.t + stop.run.integrator.dt);
  BOOST_TEST(b.rows.size() < a.rows.size());
}

BOOST_AUTO_TEST_CASE(a_bad_on_lift_off_is_named) {
  try {
    parseScene(sceneText(1.5, 0.5, "ignore"), "lift_off.json");
    BOOST_FAIL("expected an error");
  } catch (const std::exception& e) {
    const std::string msg = e.what();
    BOOST_TEST(msg.find("contact.on_lift_off") != std::string::npos, msg);
    BOOST_TEST(msg.find("\"ignore\"") != std::string::npos, msg);
  }
}
