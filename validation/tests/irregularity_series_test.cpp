// Track irregularity against the moving-mass series of validation/series:
// reference_models/irregularity_beam.json, a mass (mu = 0.2) crossing the example-1 pinned
// beam at 25 m/s over a sinusoidal rail profile r = 2 mm sin(2 pi x / 5 m), against the
// sine-mode Galerkin series with full inertial coupling in which the mass follows
// w(x, t) + r(x) (moving_mass.hpp: the profile's load -m v^2 r''(x_k) phi_k). The same 12
// transverse modes and 1 % modal damping on both sides; no self weight (as the series).
#define BOOST_TEST_MODULE irregularity_series
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <numbers>
#include <string>

#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "series/series.hpp"
#include "common/run_columns.hpp"

namespace fs = flextrack::validation::series;
using namespace flextrack;

namespace {

constexpr double L = 20, EI = 2.1e11 * 0.01, rhoA = 1000, g = 9.81, m = 4000, v = 25, a = 0.002, lambda = 5;
constexpr int kModes = 12;

struct Compared {
  double w_peak = 0, w_diff = 0;      // midspan deflection: series peak, largest difference [m]
  double r_diff = 0;                  // profile column against r(v t) [m]
  double F_diff = 0;                  // wheel force in the span (5 % .. 95 % of L) [N]
  double share_peak = 0, share_diff = 0;  // the profile's share w(profile) - w(straight)
};

fs::MovingMassResult series(const Eigen::VectorXd& times, bool profile) {
  fs::PinnedBeam beam;
  beam.length = L;
  beam.EI = EI;
  beam.rho = rhoA;
  beam.zeta = 0.01;
  fs::MovingMassOptions opt;
  opt.n_modes = kModes;
  opt.speed = v;
  if (profile) opt.profile = {{a, lambda, 0.0}};
  return fs::simulatePinnedMovingMasses(beam, {fs::Wheel::withGravity(m, g, 0.0)}, opt, times,
                                        Eigen::VectorXd::Constant(1, L / 2));
}

RunResult flextrackRun(bool profile) {
  Scene s = loadScene(std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/irregularity_beam.json");
  if (!profile) s.model.irregularity.reset();
  const ReducedModel model(s.model);
  RunResult r = simulate(model, s.run);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  return r;
}

}  // namespace

// Tolerances. Both sides keep the same 12 transverse modes; they differ by the FE dispersion of
// those modes (40 Hermite elements: (k h)^4 / 2880 in frequency, 1e-11 for mode 1, 1e-6 for
// mode 3, 8e-4 for mode 12) and by generalized alpha's phase error (omega dt)^2 / 12 per radian
// (rho_inf = 1, dt = 5e-5 s). The midspan deflection is mode 1 (phase error 2.7e-7 x omega_1 T
// = 28.6 rad: 8e-6) plus the odd higher modes, mode 3 with a static share 3^-4 = 1.2 % and a
// phase error 2.2e-5 x 257 rad = 5.6e-3 (7e-5 of the peak), the higher ones less: about 1e-4
// of the peak; allowed 3e-4 (measured 2.6e-6). The profile's share of it (with minus without
// the profile, in each model) has the same error sources: 3e-4 of its own peak. The contact
// force is made by the high modes too (z'' sums w_tt + 2 v w_xt + v^2 w_xx; moving_mass.hpp:
// slow convergence near the supports), whose phase errors do not bound it usefully (mode 12 is
// many radians out of phase by the exit); it is compared in the span only, within 1e-3 m g,
// about 8 times the measured 1.3e-4 m g.
BOOST_AUTO_TEST_CASE(moving_mass_over_a_sinusoidal_profile_matches_the_series) {
  const RunResult with = flextrackRun(true), without = flextrackRun(false);
  const int cw = column(with, "midspan [m]"), cr = column(with, "r_w0 [m]"), cf = column(with, "F_w0_y [N]");
  const int cw0 = column(without, "midspan [m]");
  BOOST_REQUIRE(with.rows.size() == without.rows.size());
  Eigen::VectorXd t(static_cast<Eigen::Index>(with.rows.size()));
  for (std::size_t i = 0; i < with.rows.size(); ++i) t(static_cast<Eigen::Index>(i)) = with.rows[i](0);
  const fs::MovingMassResult s1 = series(t, true), s0 = series(t, false);
  Compared c;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    const Eigen::VectorXd& row = with.rows[static_cast<std::size_t>(i)];
    const double w_s = s1.deflection(i, 0), w_f = row(cw);
    c.w_peak = std::max(c.w_peak, std::abs(w_s));
    c.w_diff = std::max(c.w_diff, std::abs(w_f - w_s));
    c.r_diff = std::max(c.r_diff, std::abs(row(cr) - s1.wheel_profile(i, 0)));
    const double share_s = s1.deflection(i, 0) - s0.deflection(i, 0);
    const double share_f = w_f - without.rows[static_cast<std::size_t>(i)](cw0);
    c.share_peak = std::max(c.share_peak, std::abs(share_s));
    c.share_diff = std::max(c.share_diff, std::abs(share_f - share_s));
    const double x = v * t(i);
    // F_w0_y is the force of the wheel on the beam (-R of the series' beam-on-wheel force).
    if (x > 0.05 * L && x < 0.95 * L) c.F_diff = std::max(c.F_diff, std::abs(-row(cf) - s1.contact_force(i, 0)));
  }
  BOOST_TEST_MESSAGE("midspan: series peak " << c.w_peak << " m, largest difference " << c.w_diff << " m ("
                                             << c.w_diff / c.w_peak << " of the peak)");
  BOOST_TEST_MESSAGE("the profile's share of the midspan deflection: peak " << c.share_peak << " m, difference "
                                                                           << c.share_diff << " m ("
                                                                           << c.share_diff / c.share_peak << ")");
  BOOST_TEST_MESSAGE("wheel force in the span: largest difference " << c.F_diff << " N (" << c.F_diff / (m * g)
                                                                    << " of m g)");
  BOOST_TEST_MESSAGE("profile column against r(v t): " << c.r_diff << " m");
  // The profile matters here: its share is a large part of the response (near resonance,
  // 2 pi v / lambda = 31.4 rad/s against omega_1 = 35.8 rad/s).
  BOOST_TEST(c.share_peak > 0.3 * c.w_peak);
  BOOST_TEST(c.w_diff < 3e-4 * c.w_peak);
  BOOST_TEST(c.share_diff < 3e-4 * c.share_peak);
  BOOST_TEST(c.F_diff < 1e-3 * m * g);
  // r_w0 is the profile evaluated at the wheel: the same harmonic, to round-off.
  BOOST_TEST(c.r_diff < 1e-15);
}
