// Tests of lib/include/flextrack/simulation/window_recorder.hpp: the window metrics kept as the
// rows pass against the same metrics from the rows of the run's history (windowMetrics), and
// against the closed-form RMS of a sinusoid.
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "common/bridge_scene.hpp"
#include "flextrack/report/output.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/observers.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "flextrack/simulation/window_recorder.hpp"

using namespace flextrack;

namespace {

// Hands a WindowRecorder the row [t, A sin(omega (t - t0))] at each output row of a real run,
// in place of the run's own row: the recorder's hooks as the stepper calls them.
class SinusoidRows final : public RunObserver {
 public:
  SinusoidRows(double A, double omega, double t0) : A_(A), omega_(omega), t0_(t0), inner(t0) {}
  void begin(const ReducedModel& model, const RunSpec& run, const std::vector<std::string>&) override {
    inner.begin(model, run, {"t [s]", "x [m]"});
  }
  bool record(const RunState& x, const Eigen::VectorXd& row) override {
    row_ << row(0), A_ * std::sin(omega_ * (row(0) - t0_));
    return inner.record(x, row_);
  }
  double A_, omega_, t0_;
  Eigen::VectorXd row_ = Eigen::VectorXd::Zero(2);
  WindowRecorder inner;
};

Scene bridge(double t_end) {
  nlohmann::json j = testing::bridgeScene();
  j["time"]["end"] = t_end;
  return parseScene(j.dump(), "bridge.json");
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_streamed_window_equals_the_window_of_the_rows) {
  // The bridge crossing with a window from t = 0.61 s (between output rows: the first row in
  // the window is the next one) to the end, 1.5 s. Both reductions add the same terms in the
  // same order (the trapezoid between consecutive rows), so they agree to the bit.
  const Scene scene = bridge(1.5);
  const ReducedModel model(scene.model);
  const double t_from = 0.61;
  HistoryRecorder history;
  WindowRecorder window(t_from);
  const RunResult r = simulate(model, scene.run, {&history, &window});
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  const std::vector<WindowMetric> rows = windowMetrics(r, t_from), streamed = window.metrics();
  BOOST_REQUIRE(rows.size() == r.columns.size() - 1);
  BOOST_REQUIRE_EQUAL(streamed.size(), rows.size());
  for (std::size_t c = 0; c < rows.size(); ++c) {
    BOOST_TEST(streamed[c].column == rows[c].column);
    BOOST_TEST(streamed[c].peak == rows[c].peak);
    BOOST_TEST(streamed[c].rms == rows[c].rms);
  }
  // A window that is not trivially the whole run: the midspan deflection peaks inside it.
  const auto mid = std::find_if(rows.begin(), rows.end(), [](const WindowMetric& m) { return m.column == "mid [m]"; });
  BOOST_REQUIRE(mid != rows.end());
  BOOST_TEST(mid->peak > 0);
  BOOST_TEST(mid->rms < mid->peak);
  BOOST_TEST(window.tLast() == r.rows.back()(0));
  // The first row in the window, counted as the rows are.
  long in_window = 0;
  for (const Eigen::VectorXd& row : r.rows) in_window += row(0) >= t_from;
  BOOST_TEST(window.rows() == in_window);
}

BOOST_AUTO_TEST_CASE(the_streamed_rms_of_a_sinusoid_is_its_closed_form) {
  // x = A sin(omega (t - t0)) from t0 = 0.4 s over the 1.2 s to the end: 3 whole periods of
  // 0.4 s, sampled 40 times a period (output.dt = 0.01 s). The trapezoidal rule integrates
  // sin^2 over whole periods exactly on a uniform grid (its error terms are the Fourier
  // coefficients of sin^2 at multiples of the sampling rate, and sin^2 has only the one at
  // 2 omega < 40 omega), so RMS = A / sqrt(2) to the round-off of the grid times (t = k dt:
  // ~1e-16 relative); the grid holds the crests (40 is a multiple of 4), so peak = A. Rows
  // before t0 (x = A sin of a negative phase) are left out.
  Scene scene = bridge(1.6);
  scene.run.output_dt = 0.01;
  const ReducedModel model(scene.model);
  const double A = 0.3, period = 0.4, t0 = 0.4;
  SinusoidRows sine(A, 2 * M_PI / period, t0);
  const RunResult r = simulate(model, scene.run, {&sine});
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  const std::vector<WindowMetric> w = sine.inner.metrics();
  BOOST_REQUIRE_EQUAL(w.size(), 1u);
  BOOST_TEST(w[0].column == "x [m]");
  BOOST_TEST(sine.inner.rows() == 121);
  BOOST_TEST(w[0].rms == A / std::sqrt(2.0), boost::test_tools::tolerance(1e-13));
  BOOST_TEST(w[0].peak == A, boost::test_tools::tolerance(1e-13));
}

BOOST_AUTO_TEST_CASE(fewer_than_two_rows_in_the_window_give_no_metrics) {
  Scene scene = bridge(0.2);
  const ReducedModel model(scene.model);
  WindowRecorder last(0.2), none(0.3);
  const RunResult r = simulate(model, scene.run, {&last, &none});
  BOOST_REQUIRE(r.ok);
  BOOST_TEST(last.rows() == 1);
  BOOST_TEST(last.metrics().empty());
  BOOST_TEST(none.rows() == 0);
  BOOST_TEST(none.metrics().empty());
}
