// Contact switching and large rigid-body motion (reference_models/extreme/): all wheels on
// nodes and switching at once, 5 mm elements next to 4 m ones, entering and leaving over
// sloped supports, start and stop on the structure with a 2 g trapezoid, and a heavy mass on a
// free-free beam in free fall. Figures: docs/stability.md.

#include <boost/test/unit_test.hpp>

#include <cstdio>

#include <algorithm>
#include <cmath>
#include <string>

#include "extreme_common.hpp"

using namespace flextrack;

namespace {

/// Runs at the scene's step and at a quarter of it: converged to 1% of the peak (the 4/3
/// Richardson factor of extreme_speed_test), energy balance below `energy_bound` and falling at
/// second order (extreme::energyBalanceConverges). Bounds, relative to the vibration energy and
/// the work exchanged, measured at the scenes' steps: 5.5e-9 (all wheels on nodes), 1.3e-7
/// (sloped supports), 3.9e-8 (short next to long elements), 1.7e-5 (start-stop, 2 g): 1e-6 and
/// 1e-4 leave a factor 8 or more; the convergence part catches a missing term.
/// Returns both runs.
extreme::Refinement checkConverged(const std::string& name, const std::string& col, double energy_bound) {
  const extreme::Refinement ref = extreme::refine(name);
  const Scene& scene = ref.scene;
  const RunResult &coarse = ref.coarse, &fine = ref.fine;
  const double err = extreme::relativeDifference(coarse, fine, extreme::column(coarse, col));
  BOOST_TEST_MESSAGE(name << ": steps " << coarse.stats.steps << ", wall " << coarse.wall_seconds << " s, "
                          << coarse.velocity_jumps << " velocity updates (largest " << coarse.max_velocity_jump
                          << "), error vs 4x steps " << err << ", energy balance " << coarse.energy_balance_max
                          << " (4x: " << fine.energy_balance_max << ")");
  BOOST_CHECK_LT(err, 1e-2);
  std::string why;
  BOOST_CHECK_MESSAGE(extreme::energyBalanceConverges(coarse, fine, energy_bound, &why), name << ": " << why);
  return ref;
}

bool hasNote(const RunResult& r, const std::string& what) {
  return std::any_of(r.notes.begin(), r.notes.end(), [&](const std::string& n) { return n.find(what) != std::string::npos; });
}

}  // namespace

// Five wheels one element apart, the front one on node 20 at t = 0: every switch point is
// shared by all wheels. (The initial vertical wheel forces are the weight plus the centripetal
// m v^2 w'' of the sagged beam, 4.5% more at this speed, so they are not checked against m g.)
BOOST_AUTO_TEST_CASE(all_wheels_on_nodes) {
  const RunResult r = checkConverged("switch_all_wheels_on_nodes", "midspan [m]", 1e-6).coarse;
  // 4000 steps over 0.29 s: the wheels (0.5 m apart, 0.5 m elements) cross element
  // boundaries together, 40 times each on the beam (the front wheel from node 20 on: 20,
  // the others more), and the run applies one velocity update per shared switch point
  // (velocity_updates: all applied; velocity_jumps counts only those whose energy effect is
  // above round-off).
  BOOST_CHECK_GE(r.velocity_updates, 20);
}

// Entering and leaving over supports where the self-weight sag has a slope (1.56e-3 rad): the
// run counts the entries and exits after t = 0 (wheel 0 starts on the support). A rigid wheel
// at a pinned support node has G = 0 there, so the plastic impulse that gives the wheel its
// vertical velocity v theta goes into the support and the modal velocities do not jump: the
// update is zero to round-off (1e-12 of the modal velocity scale is far above the 1e-17 seen
// and far below a wrong jump, which would be of order m v theta / sqrt(rho l) ~ 1e-3).
BOOST_AUTO_TEST_CASE(enter_leave_sloped_supports) {
  const RunResult r = checkConverged("switch_enter_leave_sloped", "midspan [m]", 1e-6).coarse;
  // The run's one note on the updates where wheels enter or leave counts both.
  long entering = 0, leaving = 0;
  const std::string key = "where wheels enter or leave the structure (";
  for (const std::string& n : r.notes)
    if (const std::size_t at = n.find(key); at != std::string::npos)
      std::sscanf(n.c_str() + at + key.size(), "%ld entering, %ld leaving", &entering, &leaving);
  BOOST_CHECK_GE(entering, 1);
  BOOST_CHECK_GE(leaving, 1);
  BOOST_CHECK(hasNote(r, "momentum-consistent"));
  BOOST_CHECK_LT(r.max_velocity_jump, 1e-12);
}

// Elements of 5 mm to 4 m (ratio 800): the modal solve keeps the first mode (omega_1 =
// (pi/l)^2 sqrt(EI/rho) = 35.756 rad/s for this section; 8 Hermite elements give it within
// 1e-3) and every element boundary is a switch point handled like the others.
BOOST_AUTO_TEST_CASE(short_next_to_long_elements) {
  const Scene scene = extreme::load("switch_short_long_elements");
  BOOST_CHECK_CLOSE(scene.scales.omega1, 35.756, 0.1);
  const RunResult r = checkConverged("switch_short_long_elements", "midspan [m]", 1e-6).coarse;
  BOOST_CHECK_GE(r.velocity_jumps, 1);
}

// Start at rest on the beam, 2 g acceleration and braking (jerk unbounded at the corners),
// stop on the beam: stable, converged, energy balance closed.
BOOST_AUTO_TEST_CASE(start_stop_large_acceleration) {
  const extreme::Refinement ref = checkConverged("start_stop_on_structure", "midspan [m]", 1e-4);
  const RunResult& r = ref.coarse;
  // The energy balance converges at second order: 16x smaller at a quarter of the step (first
  // order: 4x). Measured 8.8e-8 / 8.2e-9 = 10.8 (pre-asymptotic; 2.7, 4.1, 4.0 per halving).
  // The phase corners fall on the step grid (t = 0.5, 1.0, 1.5 s at dt = 2e-4 s) and the stop
  // is on a node (a switch point at the breakpoint): these steps once took the value of s''
  // after the corner, a first-order error (4.0e-4, 2.0e-4 at a quarter of the step).
  BOOST_TEST(r.energy_balance_max / ref.fine.energy_balance_max > 8.0);
  // After the stop (t = 1.5 s) the vehicle is parked (wheels at 12 and 14 m, 2 t each): the
  // midspan vibrates freely about the static deflection, the beam's self-weight sag plus the
  // two wheel loads (closed forms, simply supported Euler-Bernoulli beam).
  const double L = 20, EI = 2.1e11 * 0.01, m = 1000, w = m * 9.81, P = 2000 * 9.81, x = L / 2;
  auto point = [&](double a) {  // deflection at x <= a under P at a
    const double b = L - a;
    return P * b * x * (L * L - b * b - x * x) / (6 * L * EI);
  };
  const double w_static = -(5 * w * std::pow(L, 4) / (384 * EI) + point(12) + point(14));
  // Mode 1 carries the free vibration at midspan and decays slowest. Its damping force is
  // 2 zeta omega_1 (m L / 2) eta (1% modal damping of the structure alone, omega_1 =
  // (pi/L)^2 sqrt(EI/m)); the parked wheels add 2000 (sin^2(0.6 pi) + sin^2(0.7 pi)) kg to
  // its modal mass m L / 2, so the amplitude decays as exp(-zeta omega_1 t / (1 + added /
  // (m L / 2))): 0.762 per second. Higher modes decay faster, generalized-alpha's numerical
  // damping at omega dt = 0.006 is negligible. The peak-to-peak swing of [2.5, 3] s over that of
  // [1.5, 2] s must be this factor to 2% (sampled extremes: 27 samples per period of 0.2 s,
  // each within 1 - cos(pi/27) = 0.7%); a growing or undamped vibration fails.
  const double pi = 3.14159265358979323846, omega1 = std::pow(pi / L, 2) * std::sqrt(EI / m);
  const double added = 2000 * (std::pow(std::sin(0.6 * pi), 2) + std::pow(std::sin(0.7 * pi), 2));
  const double decay = std::exp(-0.01 * omega1 / (1 + added / (m * L / 2)));
  const int mid = extreme::column(r, "midspan [m]");
  auto window = [&](double t0, double t1, double& lo, double& hi) {
    lo = 1e300;
    hi = -1e300;
    for (const Eigen::VectorXd& row : r.rows)
      if (row(0) >= t0 && row(0) <= t1) {
        lo = std::min(lo, row(mid));
        hi = std::max(hi, row(mid));
      }
  };
  double lo1, hi1, lo2, hi2;
  window(1.5, 2.0, lo1, hi1);
  window(2.5, 3.0, lo2, hi2);
  const double ratio = (hi2 - lo2) / (hi1 - lo1), center = (hi2 + lo2) / 2;
  BOOST_TEST_MESSAGE("parked: static " << w_static << " m; midspan in [1.5, 2] s " << lo1 << " .. " << hi1
                                       << ", in [2.5, 3] s " << lo2 << " .. " << hi2 << ", swing ratio " << ratio
                                       << " (mode-1 decay " << decay << "), center - static " << center - w_static);
  BOOST_TEST(ratio == decay, boost::test_tools::tolerance(0.02));
  // Observed: ratio 0.7595 for 0.7614. It vibrates about the static deflection: the max and
  // the min of the last window are half a period (0.1 s) apart, in which the amplitude decays
  // by 1 - decay^0.1 = 2.7%, so their mean is off the center by about 1.4% of the half swing;
  // 0.1 of the half swing leaves room for the higher modes and the 12-mode truncation of the
  // static deflection (observed 3.3e-7 m = 0.018 of the half swing of 1.8e-5 m).
  BOOST_TEST(std::abs(center - w_static) <= 0.1 * (hi2 - lo2) / 2);
}

// A 100 t mass crossing a free-free beam in free fall: uniform gravity deforms nothing, so
// every point falls as -g t^2 / 2 and the wheel force is zero. The force-interpolated
// generalized-alpha (alpha_acceleration_form = false, not the default) is first order when M
// varies (integrator.hpp); the default acceleration form (Arnold & Bruls) is second order.
// Both are checked, each against its own error bound.
BOOST_AUTO_TEST_CASE(heavy_mass_free_free_fall) {
  Scene scene = extreme::load("heavy_free_free_fall");
  for (bool accel_form : {false, true}) {
    scene.run.integrator.alpha_acceleration_form = accel_form;
    const RunResult r = extreme::run(scene);
    BOOST_REQUIRE_MESSAGE(r.ok, r.message);
    const int mid = extreme::column(r, "midspan [m]"), q = extreme::column(r, "quarter [m]");
    const int fy = extreme::column(r, "F_w0_y [N]");
    double werr = 0, ferr = 0, fall = 0;
    for (const Eigen::VectorXd& row : r.rows) {
      const double exact = -9.81 * row(0) * row(0) / 2;
      werr = std::max({werr, std::abs(row(mid) - exact), std::abs(row(q) - exact)});
      ferr = std::max(ferr, std::abs(row(fy)));
      fall = std::max(fall, std::abs(exact));
    }
    BOOST_TEST_MESSAGE("heavy_free_free_fall (" << (accel_form ? "acceleration" : "force-interpolated")
                                                << " form): fall " << fall << " m, max|w + g t^2/2| " << werr
                                                << " m, max|F_y| " << ferr << " N (weight 981000 N), steps "
                                                << r.stats.steps << ", energy balance " << r.energy_balance_max);
    // Bounds: force-interpolated, first order: observed 3.2e-4 x the fall at 4039 steps
    // (halves with the step); 1e-3 x fall. Acceleration form: second order, 1e-5 x fall.
    BOOST_CHECK_LT(werr, (accel_form ? 1e-5 : 1e-3) * fall);
    BOOST_CHECK_LT(ferr, (accel_form ? 1e-4 : 1e-2) * 981000.0);
  }
}
