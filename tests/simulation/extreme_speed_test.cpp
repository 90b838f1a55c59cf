// Extreme speeds and masses (reference_models/extreme/): supercritical crossings (alpha = 2, 5,
// 10), a quasi-static crossing (alpha = 0.001) against the static deflection of the parked
// vehicle, heavy vehicles (mu = 1, 2, 5, 10). Figures are printed (--log_level=message) and
// listed in docs/stability.md.

#include <boost/test/unit_test.hpp>

#include <Eigen/SparseCholesky>
#include <cmath>
#include <string>

#include "extreme_common.hpp"

using namespace flextrack;

namespace {

/// The scene runs, and its step is converged: the midspan history at the scene's step differs
/// from the one at a quarter of the step by less than 1% of its peak. For a method of order
/// p >= 1 the difference estimates the error of the coarse run to within a factor
/// 1 / (1 - 4^-p) <= 4/3, so the check bounds the coarse error by 1.33%.
void checkConverged(const std::string& name, double energy_bound) {
  const extreme::Refinement ref = extreme::refine(name);
  const Scene& scene = ref.scene;
  const RunResult &coarse = ref.coarse, &fine = ref.fine;
  const int mid = extreme::column(coarse, "midspan [m]");
  const int force = extreme::column(coarse, "F_w0_y [N]");
  const double err = extreme::relativeDifference(coarse, fine, mid);
  const double err_f = extreme::relativeDifference(coarse, fine, force);
  BOOST_TEST_MESSAGE(name << ": steps " << coarse.stats.steps << ", wall " << coarse.wall_seconds
                          << " s, max|w_mid| " << extreme::maxAbs(fine, mid) << " m, error vs 4x steps "
                          << err << " (wheel force " << err_f << "), energy balance " << coarse.energy_balance_max
                          << " (4x steps: " << fine.energy_balance_max << ")");
  BOOST_CHECK_LT(err, 1e-2);
  std::string why;
  BOOST_CHECK_MESSAGE(extreme::energyBalanceConverges(coarse, fine, energy_bound, &why), name << ": " << why);
}

}  // namespace

// Energy bounds, relative to the vibration energy and the work exchanged (not to the travel's
// kinetic energy): generalized-alpha's residual at the scenes' 4000 steps measured 8.6e-7
// (mu 1) to 6.1e-4 (alpha 10), falling 14.7-16 times at a quarter of the step; 1e-3 is the
// largest with a margin of 1.6, and the convergence test of energyBalanceConverges is what
// catches a missing term (a_dropped_term_fails_the_energy_check).
BOOST_AUTO_TEST_CASE(supercritical_alpha2) { checkConverged("supercritical_alpha2", 1e-3); }
BOOST_AUTO_TEST_CASE(supercritical_alpha5) { checkConverged("supercritical_alpha5", 1e-3); }
BOOST_AUTO_TEST_CASE(supercritical_alpha10) { checkConverged("supercritical_alpha10", 1e-3); }
BOOST_AUTO_TEST_CASE(heavy_mu1) { checkConverged("heavy_mu1", 1e-3); }
BOOST_AUTO_TEST_CASE(heavy_mu2) { checkConverged("heavy_mu2", 1e-3); }
BOOST_AUTO_TEST_CASE(heavy_mu5) { checkConverged("heavy_mu5", 1e-3); }
BOOST_AUTO_TEST_CASE(heavy_mu10) { checkConverged("heavy_mu10", 1e-3); }

// The check can fail: the same supercritical crossing integrated without the s'^2 K_gamma term
// (the centripetal stiffness of the wheel riding the curved beam, Eq. 57) is a different,
// wrong model; its balance residual does not fall with the step.
BOOST_AUTO_TEST_CASE(a_dropped_term_fails_the_energy_check) {
  Scene scene = extreme::load("supercritical_alpha5");
  const ReducedModel model(scene.model);
  TermSet terms = termsForRun(model, *scene.run.motion, scene.run.t_start, scene.run.t_end);
  BOOST_REQUIRE(terms.k_gamma);
  terms.k_gamma = false;
  scene.run.terms = terms;
  const RunResult coarse = extreme::run(scene, 1), fine = extreme::run(scene, 4);
  BOOST_REQUIRE_MESSAGE(coarse.ok && fine.ok, coarse.message << fine.message);
  std::string why;
  const bool passes = extreme::energyBalanceConverges(coarse, fine, 1e-3, &why);
  BOOST_TEST_MESSAGE("without s'^2 K_gamma: energy balance " << coarse.energy_balance_max << " (4x steps "
                                                             << fine.energy_balance_max << "): " << why);
  BOOST_TEST(!passes);
}

// alpha = 0.001: the midspan deflection follows the static deflection with the vehicle parked
// at s(t), computed here independently from the full FE stiffness (sparse LDLT) and a point
// load distributed by the cubic Hermite shape functions of the loaded element.
BOOST_AUTO_TEST_CASE(quasistatic_alpha0_001) {
  const Scene scene = extreme::load("quasistatic_alpha0.001");
  const RunResult r = extreme::run(scene);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  const FeModel& beam = scene.model.structure;
  const int n_el = 40, mid_node = 20;
  const double L = 20.0 / n_el, g = 9.81, P = scene.scales.vehicle_mass * g;  // [m], [m/s^2], [N]
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> K(beam.K);
  BOOST_REQUIRE(K.info() == Eigen::Success);
  // Self weight: the work-equivalent gravity load (gravityLoad keeps the consistent-mass
  // coupling to the supported DOFs, which M over the free DOFs alone has lost).
  const Eigen::VectorXd f_self = gravityLoad(beam, scene.model.gravity);
  const double w_self = K.solve(f_self)(beam.dof(mid_node, Uy));
  auto staticAt = [&](double x) {  // midspan deflection, vehicle parked at x on the beam
    Eigen::VectorXd f = f_self;
    if (x >= 0 && x <= 20.0) {
      const int e = std::min(n_el - 1, static_cast<int>(x / L));
      const double xi = (x - e * L) / L;
      const double N[4] = {1 - 3 * xi * xi + 2 * xi * xi * xi, L * (xi - 2 * xi * xi + xi * xi * xi),
                           3 * xi * xi - 2 * xi * xi * xi, L * (-xi * xi + xi * xi * xi)};
      const int dofs[4] = {beam.dof(e, Uy), beam.dof(e, Rz), beam.dof(e + 1, Uy), beam.dof(e + 1, Rz)};
      for (int k = 0; k < 4; ++k)
        if (dofs[k] >= 0) f(dofs[k]) -= P * N[k];
    }
    return K.solve(f)(beam.dof(mid_node, Uy));
  };
  const double w_vehicle = staticAt(10.0) - w_self;  // vehicle at midspan
  const int mid = extreme::column(r, "midspan [m]"), s_col = extreme::column(r, "s [m]");
  double worst = 0;
  for (const Eigen::VectorXd& row : r.rows) worst = std::max(worst, std::abs(row(mid) - staticAt(row(s_col))));
  BOOST_TEST_MESSAGE("quasistatic_alpha0.001: steps " << r.stats.steps << ", wall " << r.wall_seconds
                                                      << " s, w_self " << w_self << " m, w_vehicle(mid) " << w_vehicle
                                                      << " m, max|w - w_static(s)| " << worst << " m = "
                                                      << worst / std::abs(w_vehicle) << " w_vehicle, energy balance "
                                                      << r.energy_balance_max);
  // Bound, the sum of:
  // (a) modal truncation: 12 modes of a pinned-pinned beam; the midspan deflection under a
  //     point load at x is (2 P l^3 / (EI pi^4)) sum_n sin(n pi x / l) sin(n pi / 2) / n^4, so
  //     dropping the odd n >= 13 errs by at most (2 / pi^4) sum_{odd n >= 13} n^-4 < 2e-6
  //     against the midspan value 1/48: below 1e-4 |w_vehicle|;
  // (b) the entry transient: the mass enters over the support where the self-weight sag has
  //     the slope theta = q l^3 / (24 EI) = 1.557e-3 rad, so its vertical velocity jumps by
  //     v theta; the momentum m v theta given to the first mode (modal mass rho l / 2) makes a
  //     free vibration of amplitude at most m v theta / ((rho l / 2) omega_1), which the 1%
  //     damping then decays;
  // (c) the dynamic part of the forced response, O(alpha^2) = 1e-6 relative, and the
  //     damping lag 2 zeta / omega_1 x |dw/dt| ~ 2e-5 |w_vehicle|: absorbed in the margin of (a).
  const double m = scene.scales.vehicle_mass, v = scene.scales.speed;
  const double theta = 1000.0 * g * 20.0 * 20.0 * 20.0 / (24 * 2.1e9);
  const double entry = m * v * theta / (0.5 * 20000.0 * scene.scales.omega1);
  const double bound = 1e-4 * std::abs(w_vehicle) + entry;
  BOOST_TEST_MESSAGE("  bound " << bound << " m (entry transient " << entry << " m)");
  BOOST_CHECK_LT(worst, bound);
  // Energy: measured 1.0e-9 of the vibration energy (a quasi-static crossing: the dynamic part
  // is O(alpha^2) = 1e-6 of the response and its truncation error smaller still); 1e-7 leaves
  // a factor 100.
  BOOST_CHECK_LT(r.energy_balance_max, 1e-7);
}
