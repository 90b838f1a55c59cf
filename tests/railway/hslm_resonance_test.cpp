// Resonance of a simply supported span under the HSLM-A trains (EN 1991-2 6.4.6): a train of
// coaches of length D excites the span's first mode in resonance where the coaches pass at a
// multiple of its period, v_i = f1 D / i. The peak midspan acceleration over a speed sweep of
// the reference bridge (reference_models/studies/hslm_bridge_15m.json, f1 = 6.0 Hz) must lie
// there for HSLM-A1 (D = 18 m, i = 2: 54 m/s) and HSLM-A4 (D = 21 m, i = 2: 63 m/s), with f1
// taken from the model's own first mode (an independent check of the trains' geometry, the
// moving-force runs and the acceleration together: a coach length or axle spacing off by a
// metre moves the peak by f1 / i = 3 m/s per metre).
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;
using json = nlohmann::ordered_json;

namespace {

const std::string kScene = std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/studies/hslm_bridge_15m.json";

/// The reference bridge with only the midspan acceleration probe (every kept mode), no
/// envelope, a 1 ms output grid, the train and the speed [m/s] set.
json scene(const std::string& train, double v) {
  std::ifstream in(kScene);
  json j = json::parse(in);
  j["vehicle"]["name"] = train;
  j["motion"]["speed"] = v;
  j["output"] = {{"dt", 1e-3},
                 {"probes", json::array({{{"label", "a"}, {"rail", 0}, {"fraction", 0.5}, {"quantity", "acceleration"}}})},
                 {"wheel_forces", false},
                 {"energy", false}};
  return j;
}

/// The largest |midspan acceleration| of a crossing at v [m/s].
double peakAcceleration(const ReducedModel& model, const std::string& train, double v) {
  const Scene s = parseScene(scene(train, v).dump(), kScene);
  const RunResult r = simulate(model, s.run);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  int c = -1;
  for (std::size_t k = 0; k < r.columns.size(); ++k)
    if (r.columns[k] == "a [m/s^2]") c = static_cast<int>(k);
  BOOST_REQUIRE(c >= 0);
  double peak = 0;
  for (const Eigen::VectorXd& row : r.rows) peak = std::max(peak, std::abs(row[c]));
  return peak;
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_peak_acceleration_lies_at_f1_D_over_i) {
  struct Train {
    std::string name;
    double D;  // coach length [m], EN 1991-2 Table 6.3
  };
  for (const Train& tr : {Train{"HSLM-A1", 18.0}, Train{"HSLM-A4", 21.0}}) {
    const Scene s0 = parseScene(scene(tr.name, 50.0).dump(), kScene);
    const ReducedModel model(s0.model);  // the speed is a run key: one model for the sweep
    const double f1 = std::sqrt(model.structureModes().lambda[0]) / (2 * std::numbers::pi);
    const double v_res = f1 * tr.D / 2;  // i = 2
    // Speeds within 12 % of v_res every 1 m/s. Above the second resonance the response rises
    // again towards the first (v = f1 D, twice as fast), so the resonance is the local maximum
    // of the peak acceleration against the speed, not the largest value of the range.
    std::vector<double> vs, as;
    for (double v = std::floor(0.88 * v_res); v <= 1.12 * v_res; v += 1.0) {
      vs.push_back(v);
      as.push_back(peakAcceleration(model, tr.name, v));
      BOOST_TEST_MESSAGE(tr.name << " v = " << v << " m/s: peak " << as.back() << " m/s^2");
    }
    double v_best = -1, best = 0;
    for (std::size_t k = 1; k + 1 < vs.size(); ++k)
      if (as[k] > as[k - 1] && as[k] > as[k + 1] && std::abs(vs[k] - v_res) < std::abs(v_best - v_res))
        v_best = vs[k], best = as[k];
    BOOST_TEST_MESSAGE(tr.name << ": f1 = " << f1 << " Hz, f1 D / 2 = " << v_res << " m/s, local peak at " << v_best);
    // Tolerance 2 m/s: the speed grid's 0.5 m/s, and the resonance peak's own width. A train of
    // N + 2 coach lengths builds the response over about N = 15..18 periods, so its peak in
    // speed is about v_res / N = 3.5 m/s wide; its top lies within a third of that of v_res
    // (the 1.35 % damping and the end coaches shift it less than that).
    BOOST_TEST(std::abs(v_best - v_res) <= 2.0, tr.name << ": local peak at " << v_best << " m/s, f1 D / 2 = " << v_res);
    // The resonance stands out: at least 1.5 times the response at the range's lower end, 12 %
    // below it, where no resonance of these trains lies (the third, f1 D / 3, is 33 % below).
    BOOST_TEST(best > 1.5 * as.front(), tr.name << ": peak " << best << " against " << as.front() << " at " << vs.front());
  }
}
