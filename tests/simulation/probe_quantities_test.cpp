// Tests of the probe quantities (flextrack/simulation/simulation.hpp Probe::quantity): velocity and
// acceleration columns against the differentiated closed-form series of a moving force on a
// pinned beam, and against finite differences of the displacement history.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <numbers>

#include "common/fixtures.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double L = 10, P = 1e4;
constexpr int kModes = 4;  // bending modes 1..4 (the axial mode is the 8th of testBeam2d)

int column(const RunResult& r, const std::string& name) {
  for (size_t c = 0; c < r.columns.size(); ++c)
    if (r.columns[c] == name) return static_cast<int>(c);
  BOOST_FAIL("no column " + name);
  return -1;
}

struct Beam {
  double EI, rhoA, w1;
};
Beam beam() {
  const BeamSection sec = testBeamSection();
  Beam b{sec.E * sec.Iz, sec.rho * sec.A, 0};
  b.w1 = std::pow(kPi / L, 2) * std::sqrt(b.EI / b.rhoA);
  return b;
}

// Derivative `order` (0..4) of the midspan deflection under a force -P entering a pinned beam
// at t = 0 with speed v, from rest (Fryba, Ch. 1; simulation_test's movingForceSeries):
//   q_n(t) = -(2P/(rho A L)) [sin(Omega_n t) - (Omega_n/omega_n) sin(omega_n t)] / (omega_n^2 - Omega_n^2),
// differentiated term by term; N modes.
double seriesDerivative(int order, double v, int N, double x, double t) {
  const Beam b = beam();
  double w = 0;
  for (int n = 1; n <= N; ++n) {
    const double wn = std::pow(n * kPi / L, 2) * std::sqrt(b.EI / b.rhoA), Wn = n * kPi * v / L;
    // d^k/dt^k sin(a t) = a^k sin(a t + k pi/2)
    const double forced = std::pow(Wn, order) * std::sin(Wn * t + order * kPi / 2);
    const double free = (Wn / wn) * std::pow(wn, order) * std::sin(wn * t + order * kPi / 2);
    w += std::sin(n * kPi * x / L) * -(2 * P / (b.rhoA * L)) * (forced - free) / (wn * wn - Wn * Wn);
  }
  return w;
}

// The largest modal term n of derivative `order` at midspan over the crossing (|forced| + |free|).
double termBound(int order, double v, int n) {
  const Beam b = beam();
  const double wn = std::pow(n * kPi / L, 2) * std::sqrt(b.EI / b.rhoA), Wn = n * kPi * v / L;
  return std::abs(std::sin(n * kPi / 2)) * (2 * P / (b.rhoA * L)) *
         (std::pow(Wn, order) + (Wn / wn) * std::pow(wn, order)) / std::abs(wn * wn - Wn * Wn);
}

ModelSpec movingForce(int elements) {
  ModelSpec spec;
  spec.structure = testBeam2d(elements);
  spec.structure_modes = kModes;
  spec.vehicle = makePointMass(2, 1e-9, Eigen::Vector3d::Zero());  // massless: mu = 4e-12
  spec.wheels = {Wheel{0, 0}};
  spec.rails = {wholeBeamRail(spec.structure, 0, 1)};
  NodalLoad f;
  f.body = NodalLoad::Body::Vehicle;
  f.node = 0;
  f.component = Uy;
  f.value = -P;
  spec.loads = {f};
  return spec;
}

Probe midspan(Probe::Quantity q, const std::string& label) {
  Probe p;
  p.kind = Probe::Kind::RailPoint;
  p.position = L / 2;
  p.component = Uy;
  p.quantity = q;
  p.label = label;
  return p;
}

RunSpec crossing(double v, double dt, int out_every) {
  RunSpec run;
  run.motion = makeConstantSpeed(0.0, v);
  run.integrator.rho_inf = 1.0;  // trapezoidal: no numerical damping, phase error (w dt)^2/12
  run.integrator.dt = dt;
  run.t_end = L / v;
  run.output_dt = out_every * dt;
  run.probes = {midspan(Probe::Quantity::Displacement, "w"), midspan(Probe::Quantity::Velocity, "w_dot"),
                midspan(Probe::Quantity::Acceleration, "w_ddot")};
  return run;
}

}  // namespace

BOOST_AUTO_TEST_CASE(columns_carry_the_units_of_their_quantity) {
  const ReducedModel model(movingForce(40));
  RunSpec run = crossing(20.0, 2e-5, 50);
  Probe rot;
  rot.kind = Probe::Kind::StructureDof;
  rot.node = 0;
  rot.component = Rz;
  rot.label = "theta";
  for (Probe::Quantity q : {Probe::Quantity::Displacement, Probe::Quantity::Velocity, Probe::Quantity::Acceleration}) {
    rot.quantity = q;
    rot.label = "theta" + std::to_string(static_cast<int>(q));
    run.probes.push_back(rot);
  }
  run.t_end = 0.01;
  const RunResult r = simulate(model, run);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  for (const char* c : {"w [m]", "w_dot [m/s]", "w_ddot [m/s^2]", "theta0 [rad]", "theta1 [rad/s]", "theta2 [rad/s^2]"})
    BOOST_TEST(column(r, c) >= 0);
}

BOOST_AUTO_TEST_CASE(velocity_and_acceleration_match_the_differentiated_series) {
  const int elements = 40;
  const double h = L / elements, dt = 2e-5;
  const ReducedModel model(movingForce(elements));
  const Beam b = beam();
  for (double alpha : {0.25, 0.5, 2.0}) {  // alpha = 1 is the n = 1 resonance (0/0 in the series)
    const double v = alpha * b.w1 * L / kPi;
    const RunResult r = simulate(model, crossing(v, dt, 50));
    BOOST_REQUIRE_MESSAGE(r.ok, r.message);
    const double T = L / v;
    for (int order = 0; order <= 2; ++order) {
      const int c = 3 + order;
      // Error budget. The model keeps the same kModes bending modes as the series, so the
      // truncation is the same on both sides and cancels. What is left, per mode n (k = n pi/L):
      // - FE dispersion of 40 Hermite elements: omega_n high by delta_n = (k h)^4 / 2880 (and the
      //   nodal shapes off by the same order): a phase error omega_n T delta_n over the crossing
      //   and an amplitude error ~ 2 delta_n (the 1/(omega^2 - Omega^2) factor);
      // - the trapezoidal rule's phase error omega_n T (omega_n dt)^2 / 12;
      // each times the size of mode n's term in this derivative (termBound). Factor 2: margin
      // for the bound's crudeness (phases add up, the terms' peaks do not coincide).
      double budget = 0, peak = 0;
      for (int n = 1; n <= kModes; ++n) {
        const double wn = n * n * b.w1, kh = n * kPi / L * h, delta = std::pow(kh, 4) / 2880;
        budget += termBound(order, v, n) * (wn * T * (delta + std::pow(wn * dt, 2) / 12) + 2 * delta);
      }
      budget *= 2;
      double err = 0;
      for (const Eigen::VectorXd& row : r.rows) {
        const double ref = seriesDerivative(order, v, kModes, L / 2, row(0));
        err = std::max(err, std::abs(row(c) - ref));
        peak = std::max(peak, std::abs(ref));
      }
      BOOST_TEST_MESSAGE("alpha " << alpha << ", derivative " << order << ": max error " << err << " of peak "
                                  << peak << ", budget " << budget);
      BOOST_TEST(err < budget, "alpha " << alpha << " order " << order << ": " << err << " >= " << budget);
      BOOST_TEST(budget < 0.02 * peak);  // the budget is a real test, not a wide band
    }
  }
}

BOOST_AUTO_TEST_CASE(velocity_and_acceleration_are_the_derivatives_of_the_history) {
  // Central differences of the sampled displacement (and velocity) at interval H against the
  // velocity (acceleration) column: the difference is H^2/6 |f'''| (truncation of the central
  // difference) plus the integrator's own inconsistency between d, v and a, which for the
  // trapezoidal rule is (dt^2/12) |f'''| per sample (v_{n+1} + v_n = 2 (d_{n+1} - d_n)/dt).
  // f''' bounded by the differentiated series of the same modes (the model follows it to the
  // accuracy of the previous test); factor 2 margin. Round-off: eps |w| / H, negligible here.
  const int elements = 40;
  const double dt = 2e-5;
  const int every = 10;  // H = 2e-4 s
  const double H = every * dt;
  const ReducedModel model(movingForce(elements));
  const Beam b = beam();
  const double v = 0.5 * b.w1 * L / kPi;
  const RunResult r = simulate(model, crossing(v, dt, every));
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  for (int order = 1; order <= 2; ++order) {
    double f3 = 0;  // max |d^3/dt^3| of the quantity differenced (order - 1)
    for (const Eigen::VectorXd& row : r.rows) f3 = std::max(f3, std::abs(seriesDerivative(order + 2, v, kModes, L / 2, row(0))));
    const double budget = 2 * (H * H / 6 + dt * dt / 12) * f3;
    double err = 0, peak = 0;
    for (std::size_t i = 1; i + 1 < r.rows.size(); ++i) {
      // The last output interval ends at t_end, not on the grid of H: central differences on
      // the uniform part only.
      if (std::abs((r.rows[i + 1](0) - r.rows[i](0)) - H) > 1e-9 * H) continue;
      const double fd = (r.rows[i + 1](3 + order - 1) - r.rows[i - 1](3 + order - 1)) / (2 * H);
      err = std::max(err, std::abs(fd - r.rows[i](3 + order)));
      peak = std::max(peak, std::abs(r.rows[i](3 + order)));
    }
    BOOST_TEST_MESSAGE("derivative " << order << ": central difference off by " << err << " of peak " << peak
                                     << ", budget " << budget);
    BOOST_TEST(err < budget);
    BOOST_TEST(budget < 0.01 * peak);
  }
}

BOOST_AUTO_TEST_CASE(vehicle_velocity_and_acceleration_are_absolute) {
  // A point mass accelerating along a pinned beam: its along-track velocity and acceleration
  // are the travel's s' and s'' plus the rail's axial motion under the wheel, which the kept
  // modes do not have (bending modes 1..4: no axial nodal displacement). So s' and s'' to
  // round-off of the recovery (relative 1e-12 or so); the tolerances leave room for the
  // interpolated axial rows of G being non-zero at round-off level.
  ModelSpec spec = movingForce(10);
  spec.vehicle = makePointMass(2, 50.0, Eigen::Vector3d::Zero());
  spec.gravity = Eigen::Vector3d(0, -9.81, 0);
  const ReducedModel model(spec);
  RunSpec run;
  const double a = 4.0;
  run.motion = makeConstantAcceleration(0.0, 1.0, a);
  run.integrator.dt = 1e-4;
  run.output_dt = 1e-3;
  run.t_end = 1.5;
  Probe p;
  p.kind = Probe::Kind::VehicleDof;
  p.node = 0;
  p.component = Ux;
  p.label = "x";
  p.quantity = Probe::Quantity::Velocity;
  Probe q = p;
  q.label = "x_acc";
  q.quantity = Probe::Quantity::Acceleration;
  run.probes = {p, q};
  const RunResult r = simulate(model, run);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  double ev = 0, ea = 0;
  for (const Eigen::VectorXd& row : r.rows) {
    ev = std::max(ev, std::abs(row(3) - (1.0 + a * row(0))));
    ea = std::max(ea, std::abs(row(4) - a));
  }
  BOOST_TEST(ev < 1e-6 * (1.0 + a * run.t_end), "velocity off by " << ev);
  BOOST_TEST(ea < 1e-4 * a, "acceleration off by " << ea);
}
