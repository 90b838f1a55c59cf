// A free-floating structure carrying a vehicle that starts from rest, travels and stops
// (docs/theory.md, "Free structures: the rail turns with the structure"). No external force or
// torque acts on the pair, so the exact solution of the two bodies keeps the total linear and
// angular momentum at their initial values, zero: the centre of mass of the two bodies stays
// where it was, and once the vehicle is at rest on the structure the pair is at rest as one
// rigid body plus its vibration, which carries no angular momentum. The checks read L after
// the stop, where the model's L (docs/theory.md, "Momentum") is the exact angular momentum
// linearised about the configuration at rest, and require it to vanish to the integrator's
// second-order error (it falls about 4 times at half the step) -- nothing in it is integrated
// but the state.
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>

#include "common/core_fixtures.hpp"
#include "common/fixtures.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;

namespace {

struct AfterStop {
  double L = 0;      // largest |L_a| over the samples after the stop, worst axis [N m s]
  double L_run = 0;  // largest |L_a - L_a(0)| over the whole run [N m s]
  double P = 0;      // largest |P_c| over the run [N s]
  double E = 0;      // energy balance residual / scale
  double L_res = 0;  // largest |L_residual| over the run
};

AfterStop afterStop(const ReducedModel& model, RunSpec run, int steps, double t_stop) {
  run.integrator.dt = (run.t_end - run.t_start) / steps;
  const RunResult r = simulate(model, run);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  AfterStop a;
  a.E = r.energy_balance_max;
  for (size_t c = 0; c < r.columns.size(); ++c) {
    const std::string& name = r.columns[c];
    const bool ang = name.rfind("L_", 0) == 0 && name.find("residual") == std::string::npos;
    for (const Eigen::VectorXd& row : r.rows) {
      if (ang) a.L_run = std::max(a.L_run, std::abs(row(c) - r.rows.front()(c)));
      if (ang && row(0) > t_stop) a.L = std::max(a.L, std::abs(row(c)));
      if (name.rfind("P_", 0) == 0) a.P = std::max(a.P, std::abs(row(c)));
      if (name.rfind("L_", 0) == 0 && name.find("residual") != std::string::npos)
        a.L_res = std::max(a.L_res, std::abs(row(c)));
    }
  }
  return a;
}

// From rest, `distance` at up to v_max with accel = decel = a, then `settle` seconds at rest.
RunSpec stopRun(double distance, double v_max, double a, double settle, double* t_stop) {
  RunSpec run;
  run.motion = makeTrapezoidal(0.0, distance, v_max, a, a);
  *t_stop = distance / v_max + v_max / a;
  run.integrator.kind = IntegratorKind::GeneralizedAlpha;
  run.integrator.rho_inf = 1.0;  // no numerical dissipation: conservation is the integrator's alone
  run.t_end = *t_stop + settle;
  run.momentum = true;
  return run;
}

// Planar free-free beam (10 m, 270 kg) and a two-wheel vehicle (340 kg) whose body is 0.8 m
// above the rail: leg stiffness k [N/m] (2e5: a flexible vehicle, 26 rad/s; 2e8: a stiff
// one, 820 rad/s, which the step resolves).
ModelSpec planarPair(double k) {
  ModelSpec spec;
  spec.structure = makeBeam(2, 10.0, 10, testBeamSection(), MassKind::Consistent, BeamEnds::FreeFree);
  spec.structure_modes = 8;
  Eigen::MatrixX3d wheels(2, 3);
  wheels << 2.0, 0, 0, 3.0, 0, 0;
  spec.vehicle = testing::springVehicle(2, wheels, Eigen::Vector3d(2.5, 0.8, 0.0), k, 20.0, 300.0);
  spec.vehicle_modes = 2;
  spec.wheels = {Wheel{0, 0}, Wheel{1, 0}};
  spec.rails = {wholeBeamRail(spec.structure, 0, 0)};
  return spec;
}

// Free-free box truss (8 bays of 1 m) with rails on two longerons and a three-wheel vehicle
// whose body is above and between them (all three components of L take part).
ModelSpec spatialPair(double k) {
  const int bays = 8;
  BeamSection web = testBeamSection();
  web.A = 2e-3;
  ModelSpec spec;
  spec.structure = makeBoxTruss(bays, 1.0, 1.0, testBeamSection(), web, MassKind::Consistent);
  spec.structure_modes = 16;
  Eigen::MatrixX3d wheels(3, 3);
  wheels << 1.5, 0, 0, 2.5, 0, 0, 1.5, 1, 0;
  spec.vehicle = testing::springVehicle(3, wheels, Eigen::Vector3d(2.0, 0.4, 0.8), k, 20.0, 300.0);
  spec.vehicle_modes = 3;
  spec.wheels = {Wheel{0, 0}, Wheel{1, 0}, Wheel{2, 1}};
  Rail r0, r1;
  for (int i = 0; i < bays; ++i) {
    r0.elements.push_back(i);         // longeron 0, (y, z) = (0, 0)
    r1.elements.push_back(bays + i);  // longeron 1, (y, z) = (1, 0)
  }
  spec.rails = {r0, r1};
  return spec;
}

// The planar case: the rotation group is one-dimensional, and the model's L after the stop is
// the integrator's truncation error alone.
void checkPlanarStop(const ReducedModel& model, const char* what, double scale, int steps) {
  double t_stop = 0;
  const RunSpec run = stopRun(4.0, 2.0, 2.0, 1.0, &t_stop);
  const AfterStop coarse = afterStop(model, run, steps, t_stop), fine = afterStop(model, run, 2 * steps, t_stop);
  BOOST_TEST_MESSAGE(what << ": |L| after the stop " << coarse.L << " / " << fine.L << " N m s at " << steps << " / "
                          << 2 * steps << " steps (scale m v L " << scale << "); |L - L0| over the run " << fine.L_run
                          << ", |P| " << fine.P << " N s, L residual " << fine.L_res << ", energy residual "
                          << fine.E);
  // Second order in the step (ratio 4 per halving; 3 allows the pre-asymptotic mix of modes)
  // and small against m v L (1e-6: the bound the constant-speed conservation tests of
  // momentum_test.cpp meet). Without s''K_rot it is 63.7 N m s whatever the step.
  BOOST_TEST(fine.L < 1e-6 * scale);
  BOOST_TEST(coarse.L / fine.L > 3.0);
  // The centre of mass of the pair stays where it was: P = 0 to the integrator's error
  // (measured 2.6e-5 and 1.2e-4 N s; 1e-6 of m v = 680 N s).
  BOOST_TEST(fine.P < 1e-6 * scale / 10.0);
}

// The spatial case: finite rotations do not commute, and the linear model's L after the stop
// keeps an error of second order in the truss's rigid turn, not a step error, and for a
// flexible vehicle a part proportional to its deformation under the traction (quadratic in the
// travel's acceleration; the_spatial_remainder_is_... below takes the two apart). Checked: (a)
// the flexible vehicle's falls at least 3 times when the speed and the acceleration are halved
// (its deformation part: 4; the first-order error of the model without s''K_rot falls 2 times,
// measured below), (b) it is below 2e-3 of that first-order error. The stiff vehicle keeps the
// turn's part only, which at a fixed travel is linear in the acceleration (the turn is set by
// the travel): 2.0e-3 and 1.1e-3 N m s, 1e-4 of the uncorrected model's error, so (a) is not
// asked of it (docs/theory.md, "Free structures", Limits).
void checkSpatialStop(const ReducedModel& model, const char* what, int steps, bool second_order) {
  double t_stop = 0;
  RunSpec full = stopRun(4.0, 2.0, 2.0, 1.0, &t_stop), half = stopRun(4.0, 1.0, 1.0, 1.0, &t_stop);
  const double t_stop_full = 4.0 / 2.0 + 1.0, t_stop_half = t_stop;
  const AfterStop a_full = afterStop(model, full, steps, t_stop_full);
  const AfterStop a_half = afterStop(model, half, steps, t_stop_half);
  TermSet without = termsForRun(model, *full.motion, full.t_start, full.t_end);
  BOOST_REQUIRE(without.free_rotation);
  without.free_rotation = false;
  full.terms = without;
  const AfterStop b_full = afterStop(model, full, steps, t_stop_full);
  half.terms = without;
  const AfterStop b_half = afterStop(model, half, steps, t_stop_half);
  BOOST_TEST_MESSAGE(what << ": |L| after the stop " << a_full.L << " N m s at 2 m/s, 2 m/s^2 and " << a_half.L
                          << " at half; without s''K_rot " << b_full.L << " and " << b_half.L << "; |P| "
                          << a_full.P << " N s, L residual " << a_full.L_res << ", energy residual " << a_full.E);
  if (second_order) BOOST_TEST(a_full.L / a_half.L > 3.0);
  BOOST_TEST(b_full.L / b_half.L < 2.5);  // the uncorrected model: first order
  BOOST_TEST(a_full.L < 2e-3 * b_full.L);
  BOOST_TEST(a_full.P < 1e-6 * 360.0 * 2.0);
}

}  // namespace

BOOST_AUTO_TEST_CASE(planar_free_beam_flexible_vehicle_stops_without_spinning) {
  const ReducedModel model(planarPair(2e5));
  BOOST_REQUIRE(model.structureModes().rigid == 3);
  BOOST_REQUIRE(model.freeRotation().active);
  checkPlanarStop(model, "planar, flexible vehicle", 340.0 * 2.0 * 10.0, 4000);
}

BOOST_AUTO_TEST_CASE(planar_free_beam_stiff_vehicle_stops_without_spinning) {
  const ReducedModel model(planarPair(2e8));
  checkPlanarStop(model, "planar, stiff vehicle", 340.0 * 2.0 * 10.0, 4000);
}

BOOST_AUTO_TEST_CASE(spatial_free_truss_stops_without_spinning) {
  const ReducedModel model(spatialPair(2e5));
  BOOST_REQUIRE(model.structureModes().rigid == 6);
  checkSpatialStop(model, "spatial, flexible vehicle", 4000, true);
}

BOOST_AUTO_TEST_CASE(spatial_free_truss_stiff_vehicle_stops_without_spinning) {
  const ReducedModel model(spatialPair(2e8));
  checkSpatialStop(model, "spatial, stiff vehicle", 4000, false);
}

// A supported structure: the kept modes do not span the rigid-body motions, no s''K_rot.
BOOST_AUTO_TEST_CASE(a_supported_structure_has_no_free_rotation_term) {
  ModelSpec spec = planarPair(2e5);
  spec.structure = makeBeam(2, 10.0, 10, testBeamSection(), MassKind::Consistent, BeamEnds::PinnedPinned);
  spec.structure_modes = 5;
  const ReducedModel model(spec);
  BOOST_TEST(!model.freeRotation().active);
  BOOST_TEST(!model.modelTerms().free_rotation);
}

namespace {

// |L| after the stop of the spatial pair: the truss's density `rho_scale` times the fixture's,
// `m1` structure modes (6: rigid only), `m2` vehicle modes (0: its static extension only),
// leg stiffness k, the 4 m trapezoid at `f` times 2 m/s and 2 m/s^2, steps of dt; with or
// without s''K_rot.
double spatialRemainder(double rho_scale, int m1, int m2, double k, double f, double dt, bool corrected = true,
                        double* turn = nullptr) {
  ModelSpec spec = spatialPair(k);
  BeamSection lon = testBeamSection(), web = testBeamSection();
  web.A = 2e-3;
  lon.rho *= rho_scale;
  web.rho *= rho_scale;
  spec.structure = makeBoxTruss(8, 1.0, 1.0, lon, web, MassKind::Consistent);
  spec.structure_modes = m1;
  spec.vehicle_modes = m2;
  const ReducedModel model(spec);
  double t_stop = 0;
  RunSpec run = stopRun(4.0, 2.0 * f, 2.0 * f, 1.0, &t_stop);
  const int steps = static_cast<int>(std::lround((run.t_end - run.t_start) / dt));
  if (!corrected) {
    run.terms = termsForRun(model, *run.motion, run.t_start, run.t_end);
    run.terms->free_rotation = false;
  }
  if (turn) {  // the truss's attitude at the end, |theta|
    RunSpec r = run;
    r.rigid_body = true;
    r.integrator.dt = (r.t_end - r.t_start) / steps;
    const RunResult res = simulate(model, r);
    BOOST_REQUIRE(res.ok);
    Eigen::Vector3d th;
    for (int a = 0; a < 3; ++a)
      th(a) = res.rows.back()(std::find(res.columns.begin(), res.columns.end(), std::string("theta_") + "xyz"[a] + " [rad]") -
                              res.columns.begin());
    *turn = th.norm();
  }
  return afterStop(model, run, steps, t_stop).L;
}

}  // namespace

// What the spatial remainder is (docs/theory.md, "Free structures", Limits). The truss's turn at
// the stop depends on the travel only (the exact rigid-body solution: theta is a function of
// the vehicle's place on the truss, whatever s(t)), so an error of second order in the rigid
// rotation, O(m* s'' theta^2 |g|) over the ramps, is proportional to the acceleration at a fixed
// travel, as the uncorrected model's first-order error is. A stiff vehicle on a truss kept rigid
// (its 6 rigid modes, the vehicle's static extension only) keeps it whole: (a) not a step error,
// (b) linear in the acceleration, (c) its share of the uncorrected error grows with the turn
// (a heavier truss turns less): second order in the rotation. The flexible vehicle adds a part
// proportional to its deformation under the traction, ~ s''^2 / k: (d) it falls as 1 / k.
BOOST_AUTO_TEST_CASE(the_spatial_remainder_is_second_order_in_the_turn_plus_the_vehicle_deformation) {
  const double dt = 5e-4;
  const double fine = spatialRemainder(1, 6, 0, 2e8, 1.0, dt / 2), coarse = spatialRemainder(1, 6, 0, 2e8, 1.0, dt);
  const double half = spatialRemainder(1, 6, 0, 2e8, 0.5, dt);
  double turn1 = 0, turn2 = 0;
  const double share1 = coarse / spatialRemainder(1, 6, 0, 2e8, 1.0, dt, false, &turn1);
  const double share2 = spatialRemainder(2, 6, 0, 2e8, 1.0, dt) / spatialRemainder(2, 6, 0, 2e8, 1.0, dt, false, &turn2);
  BOOST_TEST_MESSAGE("stiff vehicle, rigid truss: |L| after the stop " << coarse << " / " << fine << " at dt " << dt << " / "
                     << dt / 2 << ", " << half << " at half the acceleration; share of the uncorrected error " << share1
                     << " at a turn of " << turn1 << " rad, " << share2 << " at " << turn2 << " rad (truss twice as heavy)");
  // (a) measured 2.04e-3 at both steps (a step error would fall 4 times): within 3 %.
  BOOST_TEST(std::abs(fine - coarse) < 0.03 * coarse);
  // (b) measured 1.82 times at half the acceleration: a first- and a second-order term in the
  // acceleration would give 2 and 4.
  BOOST_TEST(coarse / half > 1.6);
  BOOST_TEST(coarse / half < 2.2);
  // (c) measured 9.3e-5 and 5.2e-5 at turns |theta| of 0.0318 and 0.0171 rad (1.78 against a
  // turn ratio of 1.86): an error of first order in the rotation keeps its share (1), one of
  // second order scales it with the turn. 1.5 is between the two.
  BOOST_TEST(turn1 / turn2 > 1.5);
  BOOST_TEST(share1 / share2 > 1.5);
  // (d) the full model (16 truss modes, 3 vehicle modes) at k = 2e5 and 6e5 N/m less the stiff
  // vehicle's remainder (2e8): measured 0.0255 and 0.0081 N m s, 3.15 times for 3 times the
  // stiffness. [2.5, 3.8] keeps 1 / k (3) apart from a remainder independent of k (1) and one
  // in 1 / k^2 (9).
  const double stiff = spatialRemainder(1, 16, 3, 2e8, 1.0, dt);
  const double soft = spatialRemainder(1, 16, 3, 2e5, 1.0, dt) - stiff, firmer = spatialRemainder(1, 16, 3, 6e5, 1.0, dt) - stiff;
  BOOST_TEST_MESSAGE("flexible part of the remainder: " << soft << " N m s at k = 2e5, " << firmer << " at 6e5 (ratio " << soft / firmer << ")");
  BOOST_TEST(soft / firmer > 2.5);
  BOOST_TEST(soft / firmer < 3.8);
}
