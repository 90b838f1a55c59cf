// output.window (docs/scene-format.md): the peak and RMS of every column over the rows from a
// time on, against a known sinusoid, and the window's start "stop" + after of a scene.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "flextrack/report/output.hpp"
#include "flextrack/scene/scene.hpp"

using namespace flextrack;

BOOST_AUTO_TEST_CASE(rms_and_peak_of_a_sinusoid_over_the_window) {
  // x = 10 before t = 2 s, then A sin(omega t) over 3 whole periods sampled 40 times a
  // period: the trapezoidal rule integrates sin^2 over whole periods exactly on a uniform grid
  // (its error terms are the Fourier coefficients at multiples of the sampling rate, none of
  // them in sin^2 with 40 > 2 samples a period), so RMS = A / sqrt(2) to round-off; the grid
  // holds the crest (40 is a multiple of 4), so peak = A.
  const double A = 0.3, period = 0.5, omega = 2 * M_PI / period, t0 = 2.0;
  RunResult r;
  r.columns = {"t [s]", "x [m]"};
  for (int i = 0; i < 20; ++i) r.rows.push_back(Eigen::Vector2d(0.1 * i, 10.0));
  for (int i = 0; i <= 120; ++i) {
    const double t = t0 + i * period / 40;
    r.rows.push_back(Eigen::Vector2d(t, A * std::sin(omega * (t - t0))));
  }
  const std::vector<WindowMetric> w = windowMetrics(r, t0);
  BOOST_REQUIRE(w.size() == 1u);
  BOOST_TEST(w[0].column == "x [m]");
  BOOST_TEST(w[0].rms == A / std::sqrt(2.0), boost::test_tools::tolerance(1e-13));
  BOOST_TEST(w[0].peak == A, boost::test_tools::tolerance(1e-13));
  // The whole run: the rows before the window (x = 10) dominate.
  BOOST_TEST(windowMetrics(r, 0.0)[0].peak == 10.0);
  // One row in the window: no interval, no metrics.
  BOOST_TEST(windowMetrics(r, r.rows.back()(0)).empty());
}

BOOST_AUTO_TEST_CASE(the_window_starts_after_the_stop) {
  const std::string path = std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/orbit_truss_transporter.json";
  std::ifstream in(path);
  nlohmann::json j = nlohmann::json::parse(in);
  // The trapezoidal move: 15 m at 0.05 m/s with 0.01 m/s^2 ramps from t = 0 stops at
  // 15 / 0.05 + 0.05 / 0.01 = 305 s.
  j["output"]["window"] = {{"from", "stop"}, {"after", 10.0}};
  Scene s = parseScene(j.dump(), path);
  BOOST_REQUIRE(s.window_from.has_value());
  BOOST_TEST(*s.window_from == 315.0, boost::test_tools::tolerance(1e-12));
  j["output"]["window"] = {{"from", 100.0}, {"after", 5.0}};
  s = parseScene(j.dump(), path);
  BOOST_TEST(*s.window_from == 105.0);
  // A window that starts after the end, and a vehicle that has not stopped, are errors.
  j["output"]["window"] = {{"from", "stop"}, {"after", 100.0}};
  BOOST_CHECK_THROW(parseScene(j.dump(), path), std::exception);
  j["output"]["window"] = {{"from", "stop"}};
  j["time"]["end"] = 200.0;
  try {
    parseScene(j.dump(), path);
    BOOST_FAIL("a window from the stop of a vehicle still moving at time.end was accepted");
  } catch (const std::exception& e) {
    BOOST_TEST_MESSAGE(e.what());
    BOOST_TEST(std::string(e.what()).find("output.window.from") != std::string::npos);
    BOOST_TEST(std::string(e.what()).find("does not stop") != std::string::npos);
  }
}
