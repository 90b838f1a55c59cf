// Tests of lib/include/flextrack/simulation/observers.hpp: the observer form of simulate() against the
// history form of the same run.
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "common/fixtures.hpp"
#include "flextrack/simulation/observers.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;

namespace {

// Two wheels (100 kg, 120 kg) entering a damped pinned-pinned beam of 30 elements under
// gravity: switch points at every station and at the rail start (velocity updates), probes
// of both kinds, momentum and energy columns.
ModelSpec twoWheelsOnBeam() {
  ModelSpec spec;
  spec.structure = testBeam2d(30);
  spec.structure_modes = 10;
  spec.structure_damping.kind = DampingSpec::Kind::Modal;
  spec.structure_damping.ratio = 0.01;
  Eigen::MatrixX3d w(2, 3);
  w << -1.0, 0, 0, -3.0, 0, 0;
  spec.vehicle = makeWheelSet(2, Eigen::Vector2d(100, 120), w);
  spec.wheels = {Wheel{0, 0}, Wheel{1, 0}};
  spec.rails = {wholeBeamRail(spec.structure, 4.0, 14.0)};
  spec.gravity = Eigen::Vector3d(0, -9.81, 0);
  return spec;
}

RunSpec crossing(double v, double t_end) {
  RunSpec run;
  run.motion = makeConstantSpeed(0.0, v);
  run.integrator.dt = 1e-3;
  run.output_dt = 4e-3;
  run.t_end = t_end;
  run.momentum = true;
  Probe mid;
  mid.kind = Probe::Kind::RailPoint;
  mid.position = 5.0;
  mid.component = Uy;
  mid.label = "mid";
  Probe wheel;
  wheel.kind = Probe::Kind::VehicleDof;
  wheel.node = 1;
  wheel.component = Uy;
  wheel.label = "wheel1";
  run.probes = {mid, wheel};
  return run;
}

// Counts the hooks: the stepper's contract as observers.hpp states it.
class Counter final : public RunObserver {
 public:
  void start(const RunState&) override { ++starts; }
  bool advance(const RunState& x) override {
    ++advances;
    t_last = x.t;
    return true;
  }
  void beforeSwitch(const RunState&) override { ++befores; }
  void afterSwitch(const RunState&, const SwitchEvent& e) override {
    ++afters;
    updates += e.velocity_update ? 1 : 0;
  }
  bool record(const RunState&, const Eigen::VectorXd&) override { return ++records, true; }
  long starts = 0, advances = 0, befores = 0, afters = 0, updates = 0, records = 0;
  double t_last = 0;
};

// Stops the run at the first advance past t_stop.
class StopAt final : public RunObserver {
 public:
  explicit StopAt(double t) : t_stop(t) {}
  bool advance(const RunState& x) override { return x.t <= t_stop; }
  std::string stopMessage() const override { return "stopped by the test observer"; }
  double t_stop;
};

}  // namespace

BOOST_AUTO_TEST_CASE(the_observer_form_keeps_the_history_of_the_plain_form) {
  const ReducedModel model(twoWheelsOnBeam());
  const RunSpec run = crossing(20.0, 0.8);
  const RunResult plain = simulate(model, run);
  BOOST_REQUIRE_MESSAGE(plain.ok, plain.message);
  HistoryRecorder history;
  Counter count;
  const RunResult obs = simulate(model, run, {&history, &count});
  BOOST_REQUIRE(obs.ok);
  // The same walk, the same arithmetic: bit for bit.
  BOOST_REQUIRE_EQUAL(obs.rows.size(), plain.rows.size());
  for (std::size_t i = 0; i < plain.rows.size(); ++i) BOOST_TEST((obs.rows[i].array() == plain.rows[i].array()).all());
  BOOST_TEST(obs.columns == plain.columns);
  BOOST_TEST(obs.velocity_updates == plain.velocity_updates);
  BOOST_TEST(obs.energy_balance_max == plain.energy_balance_max);
  BOOST_TEST(history.rows().empty());  // moved into the result by finish()
  // Hooks: one start, one record per row, a before/after pair per switch point, an update at
  // each (velocity_jumps is on), and at least one advance per inner step of 1 ms.
  BOOST_TEST(count.starts == 1);
  BOOST_TEST(count.records == static_cast<long>(plain.rows.size()));
  BOOST_TEST(count.befores == count.afters);
  BOOST_TEST(count.updates == plain.velocity_updates);
  BOOST_TEST(count.afters > 30);  // 31 stations and the rail start crossed by the front wheel
  BOOST_TEST(count.advances >= 800);
  BOOST_TEST(count.t_last == run.t_end);
}

BOOST_AUTO_TEST_CASE(the_envelope_equals_the_extremes_of_the_full_history) {
  const ReducedModel model(twoWheelsOnBeam());
  const RunSpec run = crossing(20.0, 0.8);
  HistoryRecorder history;
  EnvelopeRecorder env;
  const RunResult r = simulate(model, run, {&history, &env});
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  BOOST_REQUIRE(r.rows.size() > 100);
  BOOST_REQUIRE_EQUAL(env.columns().size(), r.columns.size() - 1);
  BOOST_TEST(env.rows() == static_cast<long>(r.rows.size()));
  // Independent reduction over the stored rows (first occurrence on ties). Both pick the same
  // stored values, so the comparison is exact.
  for (std::size_t c = 1; c < r.columns.size(); ++c) {
    const ColumnEnvelope& e = env.columns()[c - 1];
    BOOST_TEST(e.column == r.columns[c]);
    std::size_t imax = 0, imin = 0, iabs = 0;
    for (std::size_t i = 1; i < r.rows.size(); ++i) {
      const double x = r.rows[i](c);
      if (x > r.rows[imax](c)) imax = i;
      if (x < r.rows[imin](c)) imin = i;
      if (std::abs(x) > std::abs(r.rows[iabs](c))) iabs = i;
    }
    BOOST_TEST(e.max == r.rows[imax](c));
    BOOST_TEST(e.t_max == r.rows[imax](0));
    BOOST_TEST(e.s_max == r.rows[imax](2));
    BOOST_TEST(e.min == r.rows[imin](c));
    BOOST_TEST(e.t_min == r.rows[imin](0));
    BOOST_TEST(e.s_min == r.rows[imin](2));
    BOOST_TEST(e.abs_max == std::abs(r.rows[iabs](c)));
    BOOST_TEST(e.t_abs == r.rows[iabs](0));
  }
  // Wheels: the normal force is -F_wK_y (gravity along -y); its smallest value over the rows.
  BOOST_REQUIRE_EQUAL(env.wheels().size(), 2u);
  for (int k = 0; k < 2; ++k) {
    int cy = -1;
    for (std::size_t c = 0; c < r.columns.size(); ++c)
      if (r.columns[c] == "F_w" + std::to_string(k) + "_y [N]") cy = static_cast<int>(c);
    BOOST_REQUIRE(cy >= 0);
    std::size_t imin = 0;
    for (std::size_t i = 1; i < r.rows.size(); ++i)
      if (-r.rows[i](cy) < -r.rows[imin](cy)) imin = i;
    BOOST_TEST(env.wheels()[k].min_normal == -r.rows[imin](cy));
    BOOST_TEST(env.wheels()[k].t == r.rows[imin](0));
    BOOST_TEST(env.wheels()[k].s == r.rows[imin](2));
  }
}

BOOST_AUTO_TEST_CASE(an_envelope_only_run_keeps_no_rows_and_gives_the_same_summary) {
  const ReducedModel model(twoWheelsOnBeam());
  const RunSpec run = crossing(20.0, 0.8);
  const RunResult plain = simulate(model, run);
  EnvelopeRecorder env;
  const RunResult r = simulate(model, run, {&env});
  BOOST_TEST(r.ok);
  BOOST_TEST(r.rows.empty());
  BOOST_TEST(r.columns == plain.columns);
  BOOST_TEST(r.stats.steps == plain.stats.steps);
  BOOST_TEST(r.energy_balance_max == plain.energy_balance_max);
  BOOST_TEST(r.notes == plain.notes);
  BOOST_TEST(env.rows() == static_cast<long>(plain.rows.size()));
}

BOOST_AUTO_TEST_CASE(an_observer_can_stop_the_run_with_its_message) {
  const ReducedModel model(twoWheelsOnBeam());
  const RunSpec run = crossing(20.0, 0.8);
  StopAt stop(0.3);
  HistoryRecorder history;
  const RunResult r = simulate(model, run, {&stop, &history});
  BOOST_TEST(!r.ok);
  BOOST_TEST(r.message == "stopped by the test observer");
  BOOST_REQUIRE(!r.rows.empty());
  BOOST_TEST(r.rows.back()(0) <= 0.3 + 1e-12);
  BOOST_TEST(r.rows.back()(0) > 0.3 - 4e-3 - 1e-12);  // the last output time before the stop
  BOOST_CHECK_THROW(simulate(model, run, {nullptr}), std::invalid_argument);
}
