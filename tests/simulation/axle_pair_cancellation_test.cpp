// Resonance and cancellation of a pair of moving forces on a simply supported span (EN 1991-2
// 6.4.6; Yang, Yau and Hsu, "Vibration of simple beams due to trains moving at high speeds",
// Eng. Struct. 1997): the free vibration a force leaves behind when it has crossed the span.
//
// A force P crossing a pinned span L at speed v loads its first mode with q'' + w^2 q =
// F sin(W t) for 0 <= t <= T = L / v, W = pi v / L. From rest, at t = T (W T = pi):
//   q(T) = -F W / (w (w^2 - W^2)) sin(w T),  q'(T) = -F W / (w^2 - W^2) (1 + cos(w T)),
// so the amplitude left, sqrt(q^2 + (q'/w)^2), is F W / (w |w^2 - W^2|) 2 |cos(w T / 2)|. A
// second force a distance d behind does the same d / v later: the pair leaves
//   A(v) = C W / |w^2 - W^2| |cos(w L / (2 v))| |cos(w d / (2 v))|,
// which vanishes at the cancellation speeds of the span, v = 2 f1 L / (2 i + 1), and of the
// pair, v = 2 f1 d / (2 k + 1). The test runs the pair with the structure's first mode alone
// (undamped, the exact moving-force integrator) and reads the amplitude after the exit from the
// midspan displacement and velocity, A = sqrt(w^2 + (w'/omega)^2) (one mode: exact at any
// row): its ratio to A(v) is one constant C over the speeds, and it vanishes at both kinds of
// cancellation speed.
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;
using json = nlohmann::json;

namespace {

constexpr double kL = 15.0, kD = 10.0;  // span, axle spacing [m]

json scene(double v) {
  return json::parse(R"({
    "structure": {"type": "beam", "dim": 2, "length": 15.0, "elements": 30, "E": 35000000000.0,
                  "A": 7.0, "I": 0.3166, "mass_per_length": 15000.0, "mass": "consistent",
                  "ends": "pinned-pinned", "modes": 1},
    "vehicle": {"type": "wheels", "axle_loads": {"kN": [170.0, 170.0]}, "offsets": [0.0, -10.0],
                "inertia": false},
    "loads": {"gravity": [0.0, -9.81], "gravity_on_structure": false},
    "motion": {"type": "constant_speed", "speed": )" + std::to_string(v) + R"(},
    "integrator": {"type": "modal_exact", "dt": 1e-3},
    "time": {"end": "exit", "after": 0.2},
    "output": {"dt": 1e-3, "wheel_forces": false, "energy": false,
               "probes": [{"label": "w", "rail": 0, "fraction": 0.5},
                          {"label": "wd", "rail": 0, "fraction": 0.5, "quantity": "velocity"}]}
  })");
}

/// The first mode's amplitude left at midspan after the pair has crossed at v [m/s].
double residual(double v, double omega) {
  const Scene s = parseScene(scene(v).dump(), "pair.json");
  const ReducedModel model(s.model);
  const RunResult r = simulate(model, s.run);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  int cw = -1, cv = -1;
  for (std::size_t k = 0; k < r.columns.size(); ++k) {
    if (r.columns[k] == "w [m]") cw = static_cast<int>(k);
    if (r.columns[k] == "wd [m/s]") cv = static_cast<int>(k);
  }
  BOOST_REQUIRE(cw >= 0 && cv >= 0);
  const Eigen::VectorXd& last = r.rows.back();  // 0.2 s after the exit: free vibration
  return std::hypot(last[cw], last[cv] / omega);
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_pair_leaves_the_closed_form_amplitude_and_none_at_the_cancellation_speeds) {
  const Scene s0 = parseScene(scene(50.0).dump(), "pair.json");
  const ReducedModel model(s0.model);
  const double omega = std::sqrt(model.structureModes().lambda[0]), f1 = omega / (2 * std::numbers::pi);
  auto closed = [&](double v) {
    const double W = std::numbers::pi * v / kL;
    return W / std::abs(omega * omega - W * W) * std::abs(std::cos(omega * kL / (2 * v))) *
           std::abs(std::cos(omega * kD / (2 * v)));
  };
  // The constant C from speeds where A(v) is far from its zeros; the same C at every one.
  // Tolerance 1e-3 of C: the exact integrator leaves round-off; the FE mode (30 Hermite
  // elements) differs from the sine the closed form loads by about (h / L)^4 = 1.2e-6; the
  // consistent nodal shares of the load reproduce the modal force exactly for the FE mode.
  std::vector<double> ratios;
  for (double v : {35.0, 45.0, 52.0, 70.0, 85.0}) {
    const double a = residual(v, omega), c = closed(v);
    BOOST_TEST_MESSAGE("v = " << v << " m/s: residual " << a << " m, closed form x C: " << c);
    ratios.push_back(a / c);
  }
  for (double r : ratios) BOOST_TEST(std::abs(r / ratios.front() - 1) < 1e-3, "ratio " << r << " against " << ratios.front());
  // Cancellation of the span, v = 2 f1 L / 3 (= 60 m/s at f1 = 6 Hz), and of the pair,
  // v = 2 f1 d / 3 (40 m/s): nothing is left, against the amplitude 5 % off either speed.
  for (const double vc : {2 * f1 * kL / 3, 2 * f1 * kD / 3}) {
    const double at = residual(vc, omega), off = residual(1.05 * vc, omega);
    BOOST_TEST_MESSAGE("cancellation at " << vc << " m/s: " << at << " m, at 1.05 x: " << off << " m");
    BOOST_TEST(at < 1e-3 * off);
  }
}
