// Angular momentum of both bodies and its balance (lib/src/simulation/momentum.hpp): conserved
// where no torque acts (a free-free structure, no loads, no damping, constant speed), and L - L0 -
// integral of the torques - rail-end jumps ~ 0 to the integrator's second-order error otherwise.
// The conservation cases are the independent check: nothing in them is integrated but the state.
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "common/core_fixtures.hpp"
#include "common/fixtures.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;

namespace {

int column(const RunResult& r, const std::string& name) {
  for (size_t c = 0; c < r.columns.size(); ++c)
    if (r.columns[c] == name) return static_cast<int>(c);
  BOOST_FAIL("no column " + name);
  return -1;
}

// A flexible two-wheel vehicle (wheels 1 m apart at x0, x0 + 1; body 0.8 m above the middle
// and, in 3D, 0.3 m to the side, so that all three components of L are exercised), on a rail
// along the whole beam.
ModelSpec vehicleOnBeam(FeModel beam, int modes, double x0, int dim) {
  ModelSpec spec;
  spec.structure = std::move(beam);
  spec.structure_modes = modes;
  Eigen::MatrixX3d wheels(2, 3);
  wheels << x0, 0, 0, x0 + 1, 0, 0;
  const Eigen::Vector3d body(x0 + 0.5, 0.8, dim == 3 ? 0.3 : 0.0);
  // 300 kg body on 2e5 N/m legs: about 26 rad/s, between the beam's modes.
  spec.vehicle = testing::springVehicle(dim, wheels, body, 2e5, 20.0, 300.0);
  spec.vehicle_modes = dim;
  spec.wheels = {Wheel{0, 0}, Wheel{1, 0}};
  spec.rails = {wholeBeamRail(spec.structure, 0, 0)};
  return spec;
}

struct Drift {
  double L = 0;         // max |L - L0| over the run, worst component
  double residual = 0;  // max |L_residual|, worst component
  double P = 0;         // max |P - P0|, worst component
};

Drift drift(const ReducedModel& model, RunSpec run, int steps) {
  run.integrator.dt = (run.t_end - run.t_start) / steps;
  const RunResult r = simulate(model, run);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  Drift d;
  for (size_t c = 0; c < r.columns.size(); ++c) {
    const std::string& name = r.columns[c];
    for (const Eigen::VectorXd& row : r.rows) {
      const double change = std::abs(row(c) - r.rows.front()(c));
      if (name.rfind("L_", 0) == 0 && name.find("residual") == std::string::npos) d.L = std::max(d.L, change);
      if (name.rfind("L_", 0) == 0 && name.find("residual") != std::string::npos)
        d.residual = std::max(d.residual, std::abs(row(c)));
      if (name.rfind("P_", 0) == 0) d.P = std::max(d.P, change);
    }
  }
  return d;
}

RunSpec freeRun(std::shared_ptr<const MotionProfile> motion, double t_end) {
  RunSpec run;
  run.motion = std::move(motion);
  run.integrator.kind = IntegratorKind::GeneralizedAlpha;
  run.integrator.rho_inf = 1.0;  // no numerical dissipation: conservation is the integrator's alone
  run.initial.kind = InitialState::Kind::Mode;
  run.initial.amplitude = 0.01;
  run.t_end = t_end;
  run.momentum = true;
  return run;
}

}  // namespace

BOOST_AUTO_TEST_CASE(columns_are_named_per_axis) {
  const ReducedModel planar(vehicleOnBeam(makeBeam(2, 10.0, 10, testBeamSection(), MassKind::Consistent,
                                                   BeamEnds::FreeFree), 8, 1.0, 2));
  RunSpec run = freeRun(makeConstantSpeed(0.0, 2.0), 0.01);
  run.integrator.dt = 1e-3;
  const RunResult r = simulate(planar, run);
  BOOST_REQUIRE(r.ok);
  BOOST_TEST(column(r, "L_z [N m s]") > column(r, "P_y [N s]"));
  BOOST_TEST(column(r, "L_z_residual [N m s]") > column(r, "L_z [N m s]"));
}

// Planar free-free beam, flexible vehicle, no gravity, no loads, undamped, constant speed, both
// wheels on the beam throughout: no torque acts on the pair, so L_z is a constant of the
// motion of the reduced model (the contact torques cancel because the rail point and the wheel
// coincide; the travel term s' h.(Mcc q_2b) is what makes the vehicle's part consistent).
BOOST_AUTO_TEST_CASE(free_free_constant_speed_conserves_angular_momentum) {
  const ReducedModel model(vehicleOnBeam(makeBeam(2, 10.0, 10, testBeamSection(), MassKind::Consistent,
                                                  BeamEnds::FreeFree), 8, 1.0, 2));
  BOOST_REQUIRE(model.structureModes().rigid == 3);
  const RunSpec run = freeRun(makeConstantSpeed(0.0, 2.0), 3.0);
  const Drift coarse = drift(model, run, 3000), fine = drift(model, run, 6000);
  // Scale: vehicle mass 340 kg x speed 2 m/s x the rail length 10 m.
  const double scale = 340.0 * 2.0 * 10.0;
  BOOST_TEST_MESSAGE("free-free planar: |L_z - L0| max " << coarse.L << " / " << fine.L << " N m s at 3000 / 6000 steps "
                                                         << "(scale " << scale << "), residual " << fine.residual
                                                         << ", |P - P0| " << fine.P);
  // Generalized-alpha with a time-varying mass matrix conserves L only to its truncation
  // error: second order (ratio 4 per halving; 3..5 allows the pre-asymptotic mix of modes),
  // and small.
  BOOST_TEST(coarse.L / fine.L > 3.0);
  BOOST_TEST(coarse.L / fine.L < 5.0);
  BOOST_TEST(fine.L < 1e-6 * scale);
  // The torque integral is zero to round-off here (every term vanishes), so the residual is
  // the drift itself.
  BOOST_TEST(std::abs(fine.residual - fine.L) < 1e-3 * fine.L + 1e-12 * scale);
}

// The same in 3D: a free-free box truss (6 rigid modes) with rails on two longerons and a
// three-wheel vehicle whose body is above and between them. All three components are
// conserved.
BOOST_AUTO_TEST_CASE(spatial_free_free_truss_conserves_all_three_components) {
  const int bays = 8;
  BeamSection web = testBeamSection();
  web.A = 2e-3;
  ModelSpec spec;
  spec.structure = makeBoxTruss(bays, 1.0, 1.0, testBeamSection(), web, MassKind::Consistent);
  spec.structure_modes = 16;
  Eigen::MatrixX3d wheels(3, 3);
  wheels << 0.5, 0, 0, 1.5, 0, 0, 0.5, 1, 0;
  spec.vehicle = testing::springVehicle(3, wheels, Eigen::Vector3d(1.0, 0.4, 0.8), 2e5, 20.0, 300.0);
  spec.vehicle_modes = 3;
  spec.wheels = {Wheel{0, 0}, Wheel{1, 0}, Wheel{2, 1}};
  Rail r0, r1;
  for (int i = 0; i < bays; ++i) {
    r0.elements.push_back(i);         // longeron 0, (y, z) = (0, 0)
    r1.elements.push_back(bays + i);  // longeron 1, (y, z) = (1, 0)
  }
  spec.rails = {r0, r1};
  const ReducedModel model(spec);
  BOOST_REQUIRE(model.structureModes().rigid == 6);
  const RunSpec run = freeRun(makeConstantSpeed(0.0, 2.0), 2.5);
  const Drift coarse = drift(model, run, 5000), fine = drift(model, run, 10000);
  const double scale = 360.0 * 2.0 * 8.0;  // vehicle mass x speed x rail length
  BOOST_TEST_MESSAGE("free-free spatial: |L - L0| max " << coarse.L << " / " << fine.L << " N m s (scale " << scale
                                                        << "), residual " << fine.residual << ", |P - P0| " << fine.P);
  BOOST_TEST(coarse.L / fine.L > 3.0);
  BOOST_TEST(coarse.L / fine.L < 5.0);
  // Measured 2e-6 of the scale (the truss's first flexible mode is faster than the beam's,
  // so the same step count leaves a larger truncation error); 1e-5 leaves a factor 5.
  BOOST_TEST(fine.L < 1e-5 * scale);
}

// With a contact offset (rails[r].offset) on a free-free 3D beam (twist included): the rail
// point the wheel touches is X_axis + c, and a rigid rotation a moves it by a x (X_axis + c)
// (Theta reproduces rigid rotations), the wheel's own motion: the contact torques still cancel
// and L is conserved to the integrator's second-order error, as without the offset.
BOOST_AUTO_TEST_CASE(free_free_beam_with_a_contact_offset_conserves_angular_momentum) {
  // Two rails on the same elements (a load line above and beside the axis on each side; a
  // vehicle on one line would be a mechanism about it) and a three-wheel vehicle.
  ModelSpec spec;
  spec.structure = makeBeam(3, 10.0, 10, testBeamSection(), MassKind::Consistent, BeamEnds::FreeFree);
  spec.structure_modes = 16;
  Rail r0 = wholeBeamRail(spec.structure, 0, 0), r1 = r0;
  r0.offset = Eigen::Vector3d(0, -0.2, 0.3);
  r1.offset = Eigen::Vector3d(0, 0.25, 0.3);
  spec.rails = {r0, r1};
  Eigen::MatrixX3d wheels(3, 3);
  wheels << 1.0, -0.2, 0.3, 2.0, -0.2, 0.3, 1.5, 0.25, 0.3;
  spec.vehicle = testing::springVehicle(3, wheels, Eigen::Vector3d(1.5, 0.1, 1.1), 2e5, 20.0, 300.0);
  spec.vehicle_modes = 3;
  spec.wheels = {Wheel{0, 0}, Wheel{1, 0}, Wheel{2, 1}};
  const ReducedModel model(spec);
  BOOST_REQUIRE(model.structureModes().rigid == 6);
  const RunSpec run = freeRun(makeConstantSpeed(0.0, 2.0), 3.0);
  const Drift coarse = drift(model, run, 3000), fine = drift(model, run, 6000);
  const double scale = 360.0 * 2.0 * 10.0;  // vehicle mass x speed x rail length
  BOOST_TEST_MESSAGE("free-free 3D beam with offset: |L - L0| max " << coarse.L << " / " << fine.L << " N m s (scale "
                                                                     << scale << "), |P - P0| " << fine.P);
  // As the planar and box-truss cases: second order (3..5 per halving; measured 7.8e-3 ->
  // 1.9e-3 N m s, 4.1), and small against the scale (1e-5: the bound of the spatial case;
  // measured 2.6e-7).
  BOOST_TEST(coarse.L / fine.L > 3.0);
  BOOST_TEST(coarse.L / fine.L < 5.0);
  BOOST_TEST(fine.L < 1e-5 * scale);
}

// Accelerating on the free-free beam: the only torque left is the drive term
// s'' h.(Mcc q_2b + Mnc^T eta_2), the moment of the along-track traction about the displaced
// vehicle, which the linearized equations apply at the undisplaced rail point. L changes by
// it; the balance with it closes to second order.
BOOST_AUTO_TEST_CASE(the_drive_term_closes_the_balance_while_accelerating) {
  const ReducedModel model(vehicleOnBeam(makeBeam(2, 10.0, 10, testBeamSection(), MassKind::Consistent,
                                                  BeamEnds::FreeFree), 8, 1.0, 2));
  // Rest, 4 m/s^2 to 3 m/s, cruise, decelerate: 7 m of travel (both wheels stay on the beam).
  const RunSpec run = freeRun(makeTrapezoidal(0.0, 7.0, 3.0, 4.0, 4.0, 0.05), 3.2);
  const Drift coarse = drift(model, run, 3200), fine = drift(model, run, 6400);
  BOOST_TEST_MESSAGE("accelerating: |L_z - L0| max " << fine.L << " N m s, residual " << coarse.residual << " / "
                                                     << fine.residual << " at 3200 / 6400 steps, |P - P0| " << fine.P);
  BOOST_TEST(coarse.residual / fine.residual > 3.0);
  BOOST_TEST(coarse.residual / fine.residual < 5.0);
  // Not conserved (measured |L - L0| / residual ~ 1e2 or more): without the drive term the
  // balance would be off by the change of L itself.
  BOOST_TEST(fine.L > 30 * fine.residual);
}

// A supported, damped, loaded run that enters and leaves over the supports: gravity on both
// bodies, Rayleigh damping on both, a time-varying force on the structure and one on the
// vehicle body, wheels starting on the approach track and ending on the exit track (the track
// torque, and the velocity updates where the wheels enter over the sloped supports). Every
// torque term is active; the balance must close to the integrator's second-order error.
BOOST_AUTO_TEST_CASE(a_supported_damped_loaded_run_closes_the_balance) {
  ModelSpec spec = vehicleOnBeam(testBeam2d(10), 8, -1.5, 2);
  spec.rails = {wholeBeamRail(spec.structure, 2.0, 3.0)};
  spec.gravity = Eigen::Vector3d(0, -9.81, 0);
  spec.structure_damping.kind = DampingSpec::Kind::Rayleigh;
  spec.structure_damping.alpha = 0.2;
  spec.structure_damping.beta = 1e-4;
  spec.vehicle_damping.kind = DampingSpec::Kind::Rayleigh;
  spec.vehicle_damping.alpha = 0.5;
  spec.vehicle_damping.beta = 2e-3;
  NodalLoad on_beam{NodalLoad::Body::Structure, 3, Uy, -500.0, [](double t) { return std::sin(9.0 * t); }};
  NodalLoad on_body{NodalLoad::Body::Vehicle, 2, Ux, 200.0, [](double t) { return std::cos(5.0 * t); }};
  spec.loads = {on_beam, on_body};
  const ReducedModel model(spec);
  RunSpec run;
  run.motion = makeConstantSpeed(0.0, 5.0);
  run.integrator.kind = IntegratorKind::GeneralizedAlpha;
  run.t_end = 2.6;  // both wheels from the approach track, across, onto the exit track
  run.momentum = true;
  auto residual = [&](int steps, double* torque_scale) {
    run.integrator.dt = run.t_end / steps;
    const RunResult r = simulate(model, run);
    BOOST_REQUIRE_MESSAGE(r.ok, r.message);
    BOOST_TEST(r.velocity_jumps > 0);
    const int L = column(r, "L_z [N m s]"), res = column(r, "L_z_residual [N m s]");
    double worst = 0, change = 0;
    for (const Eigen::VectorXd& row : r.rows) {
      worst = std::max(worst, std::abs(row(res)));
      change = std::max(change, std::abs(row(L) - r.rows.front()(L)));
    }
    if (torque_scale) *torque_scale = change;
    return worst;
  };
  double change = 0;
  const double coarse = residual(2600, nullptr), fine = residual(5200, &change);
  BOOST_TEST_MESSAGE("supported, damped, loaded: max |L_z - L0| " << change << " N m s, residual " << coarse << " / "
                                                                  << fine << " at 2600 / 5200 steps");
  BOOST_TEST(coarse / fine > 3.0);
  BOOST_TEST(coarse / fine < 5.0);
  BOOST_TEST(fine < 1e-4 * change);
}
