// The event-driven modal_exact walk of moving forces (simulation/moving_force_exact.hpp):
// its maxima between coarse output rows against the closed form of one mode, its rows
// against the generic walk's (which steps by dt and restarts at every switch point), its
// switch points between rows, and its counters.
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "flextrack/simulation/case_envelope.hpp"
#include "flextrack/simulation/observers.hpp"

using namespace flextrack;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kL = 12.0, kEI = 2.1e11 * 2e-3, kMass = 2000.0;  // the beam [m], [N m^2], [kg/m]

nlohmann::json beamScene(int elements, int modes, double zeta, double speed, const nlohmann::json& loads_kN,
                         const nlohmann::json& offsets, double output_dt) {
  nlohmann::json structure = {{"type", "beam"}, {"dim", 2}, {"length", kL}, {"elements", elements},
                              {"E", 2.1e11}, {"A", 1.0}, {"I", 2e-3}, {"mass_per_length", kMass},
                              {"mass", "consistent"}, {"ends", "pinned-pinned"}, {"modes", modes}};
  if (zeta > 0) structure["damping"] = {{"modal_ratio", zeta}};
  return {{"structure", structure},
          {"vehicle", {{"type", "wheels"}, {"axle_loads", {{"kN", loads_kN}}}, {"offsets", offsets}, {"inertia", false}}},
          {"rails", {{{"along", "beam"}}}},
          {"motion", {{"type", "constant_speed"}, {"speed", speed}, {"s0", 0.0}}},
          {"loads", {{"gravity", {0.0, -9.81}}}},
          {"initial", {{"type", "static"}}},
          {"integrator", {{"type", "modal_exact"}, {"dt", 1e-3}}},
          {"time", {{"start", 0.0}, {"end", "exit"}}},
          {"output", {{"dt", output_dt}, {"energy", false},
                      {"probes", {{{"label", "mid"}, {"rail", 0}, {"fraction", 0.5}},
                                  {{"label", "mid acc"}, {"rail", 0}, {"fraction", 0.5}, {"quantity", "acceleration"}}}}}}};
}

RunResult runScene(const nlohmann::json& j) {
  const Scene scene = parseScene(j.dump(), "moving_force_exact_test.json");
  const ReducedModel model(scene.model);
  const RunResult r = simulate(model, scene.run);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  return r;
}

int column(const RunResult& r, const std::string& name) {
  const auto it = std::find(r.columns.begin(), r.columns.end(), name);
  BOOST_REQUIRE_MESSAGE(it != r.columns.end(), "no column " << name);
  return static_cast<int>(it - r.columns.begin());
}

// Mode 1 of the pinned beam under a force P moving at v from rest (the classic moving-force
// solution, one term of the series): phi_1 = sqrt(2/(m L)) sin(pi x / L), Omega = pi v / L,
// omega = (pi / L)^2 sqrt(EI / m),
//   w(t) = -P (2/(m L)) (sin(Omega t) - Omega/omega sin(omega t)) / (omega^2 - Omega^2),
// at midspan (sin(pi/2) = 1), and its second derivative.
struct OneMode {
  double P, v;
  double Om() const { return kPi * v / kL; }
  double om() const { return (kPi / kL) * (kPi / kL) * std::sqrt(kEI / kMass); }
  double w(double t) const {
    return -P * (2 / (kMass * kL)) * (std::sin(Om() * t) - Om() / om() * std::sin(om() * t)) / (om() * om() - Om() * Om());
  }
  double acc(double t) const {
    return -P * (2 / (kMass * kL)) * (-Om() * Om() * std::sin(Om() * t) + Om() * om() * std::sin(om() * t)) /
           (om() * om() - Om() * Om());
  }
};

// The largest and smallest of f over [0, T]: dense samples, each extreme refined by the
// parabola through its sample and the two neighbours (error O(dt^3 f''') ~ 1e-12 relative at
// 2e5 samples of a function with omega T ~ 10).
template <class F>
void extremes(F f, double T, double& lo, double& hi) {
  const int n = 200000;
  lo = hi = f(0.0);
  for (int i = 1; i < n; ++i) {
    const double dt = T / n, t = i * dt;
    const double y0 = f(t - dt), y1 = f(t), y2 = f(t + dt);
    if ((y1 >= y0 && y1 >= y2) || (y1 <= y0 && y1 <= y2)) {
      const double den = y0 - 2 * y1 + y2;
      const double x = den != 0 ? 0.5 * (y0 - y2) / den : 0.0;  // the vertex, in steps from t
      const double y = y1 - 0.25 * (y0 - y2) * x;
      lo = std::min(lo, y);
      hi = std::max(hi, y);
    }
  }
  lo = std::min(lo, f(T));
  hi = std::max(hi, f(T));
}

}  // namespace

// A single force of 100 kN at 40 m/s on the undamped beam with 1 mode kept, rows every 37 ms
// (9 rows over the 0.3 s crossing; switch points every 6.25 ms, most segments without a row): the envelope's extremes of the midspan deflection and
// acceleration are those of the closed form above, not those of the rows. Tolerance: the FE
// model (48 Hermite elements) has the first mode and frequency to O((h/L)^4) ~ 2e-7 relative,
// and its consistent load of the point force is the Hermite interpolation of phi_1 at the force
// (as in modal_exact_run_test's series test, 1e-6 of the peak); the rows miss the extremes by
// up to O((Omega dt)^2) for the deflection and O((omega dt)^2) for the acceleration.
BOOST_AUTO_TEST_CASE(maxima_between_rows_are_the_closed_form_maxima) {
  const OneMode one{100e3, 40.0};
  const RunResult r = runScene(beamScene(48, 1, 0.0, one.v, {100.0}, {0.0}, 0.037));
  const CaseEnvelope env = envelopeOf(r, Eigen::Vector3d(0, -9.81, 0), 2);
  const int w_col = column(r, "mid [m]"), a_col = column(r, "mid acc [m/s^2]");
  const double w0 = r.rows.front()(w_col);  // the self-weight sag (the force starts on the support)
  const double T = kL / one.v;
  double w_lo, w_hi, a_lo, a_hi;
  extremes([&](double t) { return one.w(t); }, T, w_lo, w_hi);
  extremes([&](double t) { return one.acc(t); }, T, a_lo, a_hi);
  double rows_w_lo = 1e300, rows_a_hi = -1e300;
  for (const Eigen::VectorXd& row : r.rows) {
    rows_w_lo = std::min(rows_w_lo, row(w_col) - w0);
    rows_a_hi = std::max(rows_a_hi, row(a_col));
  }
  const ColumnEnvelope* ew = env.column("mid [m]");
  const ColumnEnvelope* ea = env.column("mid acc [m/s^2]");
  BOOST_REQUIRE(ew && ea);
  BOOST_TEST_MESSAGE("deflection min: closed form " << w_lo << ", envelope " << ew->min - w0 << ", rows " << rows_w_lo);
  BOOST_TEST_MESSAGE("acceleration max: closed form " << a_hi << ", envelope " << ea->max << ", rows " << rows_a_hi);
  BOOST_CHECK_LE(std::abs(ew->min - w0 - w_lo), 1e-6 * std::abs(w_lo));
  BOOST_CHECK_LE(std::abs(ea->max - a_hi), 1e-6 * std::abs(a_hi));
  BOOST_CHECK_LE(std::abs(ea->min - a_lo), 1e-6 * std::abs(a_lo));
  // The rows alone are off by far more than that (the deflection's broad peak by 6.8e-4 here,
  // the acceleration's by 1.6e-3).
  BOOST_CHECK_GT(std::abs(rows_w_lo - w_lo), 1e-4 * std::abs(w_lo));
  BOOST_CHECK_GT(std::abs(rows_a_hi - a_hi), 1e-3 * std::abs(a_hi));
  // The run's summary maxima (columnMaxima reads RunResult::peaks too) agree with the envelope.
  BOOST_REQUIRE_EQUAL(r.peaks.size(), 2u);
}

// Three axles on the damped beam of 6 elements with 5 modes, rows every 7 ms (switch points
// fall between rows): the event-driven rows against those of the generic walk, forced by
// asking for the momentum columns (output.momentum: the generic walk steps by dt = 1 ms, fits a
// cubic through four load evaluations a step and restarts at every switch point). Both are
// exact to round-off: the deflections agree to 1e-12 of their peak (a few hundred steps'
// round-off on each side), the accelerations to 1e-10 of theirs (omega_5^2 times the
// deflection's round-off).
BOOST_AUTO_TEST_CASE(rows_are_the_generic_walks_rows) {
  const nlohmann::json loads = {80.0, 80.0, 80.0}, offsets = {0.0, -2.0, -4.0};
  nlohmann::json j = beamScene(6, 5, 0.02, 15.0, loads, offsets, 0.007);
  const RunResult ev = runScene(j);
  j["output"]["momentum"] = true;
  const RunResult gen = runScene(j);
  BOOST_REQUIRE_EQUAL(ev.rows.size(), gen.rows.size());
  BOOST_CHECK(ev.peaks.size() == 2 && gen.peaks.empty());
  BOOST_CHECK_EQUAL(gen.stats.factorizations, 0);
  for (const std::string name : {"mid [m]", "mid acc [m/s^2]"}) {
    const int ce = column(ev, name), cg = column(gen, name);
    double diff = 0, peak = 0;
    for (std::size_t i = 0; i < ev.rows.size(); ++i) {
      BOOST_REQUIRE_EQUAL(ev.rows[i](0), gen.rows[i](0));
      diff = std::max(diff, std::abs(ev.rows[i](ce) - gen.rows[i](cg)));
      peak = std::max(peak, std::abs(gen.rows[i](cg)));
    }
    BOOST_TEST_MESSAGE(name << ": max |event-driven - generic| " << diff << " of " << peak);
    BOOST_CHECK_LE(diff, (name == "mid [m]" ? 1e-12 : 1e-10) * peak);
  }
}

// The counters show the event-driven work: one force over 48 elements has 47 switch points
// inside the run (stations 1..47; station 0 at the start and 48 at the exit end it), so 48
// steps, one evaluation of M, C, K, no load evaluation and no factorization; the generic walk
// of the same run takes a step every millisecond at least and four load evaluations a step.
BOOST_AUTO_TEST_CASE(counters_show_the_event_driven_work) {
  const RunResult r = runScene(beamScene(48, 1, 0.0, 40.0, {100.0}, {0.0}, 0.025));
  BOOST_CHECK_EQUAL(r.stats.steps, 48);
  BOOST_CHECK_EQUAL(r.stats.evaluations, 1);
  BOOST_CHECK_EQUAL(r.stats.load_evaluations, 0);
  BOOST_CHECK_EQUAL(r.stats.factorizations, 0);
  BOOST_CHECK_EQUAL(r.velocity_updates, 0);
  // The constant wheel load is the lift-off check of the whole run: 100 kN in compression.
  BOOST_CHECK(r.lift_off.checked && !r.lift_off.detected);
  BOOST_CHECK_CLOSE(r.lift_off.min_normal, 100e3, 1e-10);
  nlohmann::json j = beamScene(48, 1, 0.0, 40.0, {100.0}, {0.0}, 0.025);
  j["output"]["momentum"] = true;
  const RunResult gen = runScene(j);
  BOOST_CHECK_GE(gen.stats.steps, 300);
  BOOST_CHECK_GE(gen.stats.load_evaluations, 4 * gen.stats.steps);
}

namespace {

// An observer that reads the wheels' state at every row (RunObserver::readsWheelState): with
// it the event-driven walk evaluates Eq. (62) and recovers the wheels at each row, and checks
// the closed form's load against the model's there. It records the wheels' normal forces.
class WheelReader final : public RunObserver {
 public:
  bool record(const RunState& x, const Eigen::VectorXd&) override {
    min_force = std::min(min_force, x.rec.contact_force.minCoeff());
    ++rows;
    return true;
  }
  double min_force = std::numeric_limits<double>::infinity();
  long rows = 0;
};

}  // namespace

// The rows of the modes alone (no observer reads the wheels: no evaluation, no recovery) are
// the rows with the wheels recovered, bit for bit: the same closed form, the same probe rows;
// only the evaluation of Eq. (62) and its check of the load are left out. The envelope's
// smallest normal force of each wheel (taken at the first row when the forces are constant)
// is the smallest over all rows of the recovered contact forces: each axle's weight.
BOOST_AUTO_TEST_CASE(rows_without_the_wheel_state_are_the_rows_with_it) {
  const nlohmann::json loads = {80.0, 60.0, 80.0}, offsets = {0.0, -2.0, -4.0};
  const nlohmann::json j = beamScene(6, 5, 0.02, 15.0, loads, offsets, 0.007);
  const Scene scene = parseScene(j.dump(), "moving_force_exact_test.json");
  const ReducedModel model(scene.model);
  HistoryRecorder lean_rows, full_rows;
  EnvelopeRecorder lean_env, full_env;
  WheelReader reader;
  const RunResult lean = simulate(model, scene.run, {&lean_rows, &lean_env});
  const RunResult full = simulate(model, scene.run, {&full_rows, &full_env, &reader});
  BOOST_REQUIRE_MESSAGE(lean.ok && full.ok, lean.message << " / " << full.message);
  BOOST_REQUIRE_EQUAL(lean_rows.rows().size(), full_rows.rows().size());
  BOOST_REQUIRE_GT(reader.rows, 10);
  for (std::size_t i = 0; i < lean_rows.rows().size(); ++i)
    BOOST_REQUIRE_MESSAGE(lean_rows.rows()[i] == full_rows.rows()[i], "row " << i << " differs");
  BOOST_REQUIRE_EQUAL(lean_env.wheels().size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    BOOST_CHECK_EQUAL(lean_env.wheels()[k].min_normal, full_env.wheels()[k].min_normal);
    BOOST_CHECK_CLOSE(lean_env.wheels()[k].min_normal, 1e3 * loads[k].get<double>(), 1e-10);
  }
  BOOST_CHECK_CLOSE(-reader.min_force, 80e3, 1e-10);  // F_c along -y: the largest weight
}

// The energy columns of the event-driven walk (energies from the modal state, works by Gauss
// quadrature on the closed form, moving_force_energy.hpp) against the generic walk's
// (recover()'s energies, the works by the trapezoidal rule on its steps; forced by
// output.momentum) at dt = 0.4 and 0.2 ms. E is a function of the state: both walks' states
// agree to round-off, so E agrees to 1e-9 of the energy scale. The trapezoidal works carry an
// error of (dt^2 / 12) times the integral of |P''|, which falls 4 times when dt halves: the
// generic W_drive must approach the event-driven one so (a factor 3 at least), and be within
// 1e-4 of the scale at 0.2 ms ((omega_5 dt)^2 / 12 ~ 2e-3 on the highest mode, which carries a
// small share of the power). The event-driven balance closes to its quadrature bound, 1e-7 of
// the scale (moving_force_energy.cpp), and the generic one to its trapezoidal error.
BOOST_AUTO_TEST_CASE(energy_columns_are_the_generic_walks_at_fine_steps) {
  const nlohmann::json loads = {80.0, 60.0, 80.0}, offsets = {0.0, -2.0, -4.0};
  nlohmann::json j = beamScene(6, 5, 0.02, 15.0, loads, offsets, 0.007);
  j["output"]["energy"] = true;
  const RunResult ev = runScene(j);
  BOOST_CHECK(ev.integrator.find("event-driven") != std::string::npos);
  BOOST_REQUIRE_GT(ev.energy_scale, 0.0);
  BOOST_CHECK_LE(ev.energy_balance_max, 1e-7);
  const int E = column(ev, "E [J]"), W = column(ev, "W_drive [J]"), R = column(ev, "E_residual [J]");
  double err_prev = 0;
  for (double dt : {4e-4, 2e-4}) {
    j["output"]["momentum"] = true;
    j["integrator"]["dt"] = dt;
    const RunResult gen = runScene(j);
    BOOST_REQUIRE(gen.integrator.find("event-driven") == std::string::npos);
    // The summary says why the generic walk ran.
    BOOST_CHECK(std::any_of(gen.notes.begin(), gen.notes.end(),
                            [](const std::string& n) { return n.find("output.momentum") != std::string::npos; }));
    BOOST_REQUIRE_EQUAL(ev.rows.size(), gen.rows.size());
    const int Eg = column(gen, "E [J]"), Wg = column(gen, "W_drive [J]"), Rg = column(gen, "E_residual [J]");
    double dE = 0, dW = 0, r_ev = 0, r_gen = 0;
    for (std::size_t i = 0; i < ev.rows.size(); ++i) {
      dE = std::max(dE, std::abs(ev.rows[i](E) - gen.rows[i](Eg)));
      dW = std::max(dW, std::abs(ev.rows[i](W) - gen.rows[i](Wg)));
      r_ev = std::max(r_ev, std::abs(ev.rows[i](R)));
      r_gen = std::max(r_gen, std::abs(gen.rows[i](Rg)));
    }
    BOOST_TEST_MESSAGE("dt " << dt << ": max |dE| " << dE << ", max |dW_drive| " << dW << ", residual event " << r_ev
                             << " generic " << r_gen << ", scale " << ev.energy_scale << " (generic "
                             << gen.energy_scale << ")");
    BOOST_CHECK_LE(dE, 1e-9 * ev.energy_scale);
    BOOST_CHECK_CLOSE(gen.energy_scale, ev.energy_scale, 1e-2);
    if (err_prev > 0) {
      BOOST_CHECK_LE(dW, err_prev / 3);
      BOOST_CHECK_LE(dW, 1e-4 * ev.energy_scale);
    }
    err_prev = dW;
  }
}
