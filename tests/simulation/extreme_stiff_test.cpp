// Stiff cases (reference_models/extreme/): a vehicle body on springs whose fixed-interface
// frequency is 1e2 .. 1e5 omega_1, a structure with 150 modes (omega_max / omega_1 > 1e4),
// undamped long runs (energy drift) and a free-free structure (momentum). Explicit Runge-Kutta
// must be refused up front with the stable step named, or handled; generalized-alpha must stay
// stable at steps chosen for the low modes. Figures: docs/stability.md.

#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <cmath>
#include <stdexcept>
#include <string>

#include "extreme_common.hpp"

using namespace flextrack;

namespace {

/// Highest frequency of the reduced system at t = 0 [rad/s], for the messages.
double omegaMax(const Scene& scene) {
  const ReducedModel model(scene.model);
  const Modes& m1 = model.structureModes();
  double w = m1.lambda.size() ? std::sqrt(m1.lambda.maxCoeff()) : 0;
  const VehicleReduction& red = model.vehicleReduction();
  if (red.lambda2.size()) w = std::max(w, std::sqrt(red.lambda2.maxCoeff()));
  return w;
}

/// Generalized-alpha at the scene's step (880 steps per period of mode 1, far above the stable
/// step of an explicit method for the stiff mode) is stable and its low-mode response is
/// converged to 2%: the default acceleration form (Arnold & Bruls) is second order also when M
/// varies (integrator.hpp), so the difference to a quarter of the step is 15/16 of the coarse
/// error; observed differences 0.37% (1e2 omega_1) to 1.37% (1e4) bound the error by 1.5%.
void checkGalpha(const std::string& name) {
  const extreme::Refinement ref = extreme::refine(name);
  const Scene& scene = ref.scene;
  const RunResult &coarse = ref.coarse, &fine = ref.fine;
  const int mid = extreme::column(coarse, "midspan [m]");
  const double err = extreme::relativeDifference(coarse, fine, mid);
  BOOST_TEST_MESSAGE(name << ": omega_max " << omegaMax(scene) << " rad/s, omega_max dt "
                          << omegaMax(scene) * scene.run.integrator.dt << ", steps " << coarse.stats.steps << ", wall "
                          << coarse.wall_seconds << " s, error vs 4x steps " << err << ", energy balance "
                          << coarse.energy_balance_max << " (4x: " << fine.energy_balance_max << ")");
  BOOST_CHECK_LT(err, 1.5e-2);  // difference < 1.5% <=> error < 1.6% (second order)
  // No growth: with the body on stiff springs its displacement follows the wheels, which ride
  // the beam: it stays within twice the largest beam deflection seen.
  if (std::find(coarse.columns.begin(), coarse.columns.end(), "body_uy [m]") != coarse.columns.end()) {
    const int body = extreme::column(coarse, "body_uy [m]");
    BOOST_CHECK_LE(extreme::maxAbs(coarse, body), 2 * extreme::maxAbs(coarse, mid));
  }
  // Energy, relative to the vibration energy and the work exchanged: generalized-alpha
  // (rho_inf = 0.9) dissipates the stiff mode where omega dt >> 1, and the energy the moving
  // contact feeds into it is lost: residual 1.2e-3, 4.9e-2, 0.76, 0.90 at 1e2..1e5 omega_1
  // (omega_max dt 0.7, 7, 72, 715; docs/stability.md). Where the mode is resolved or nearly
  // (omega_max dt < 10) the residual is truncation and falls at second order (1.2e-3 -> 8.1e-5
  // and 4.9e-2 -> 6.0e-3 at a quarter of the step); beyond, algorithmic dissipation can only
  // remove energy: the residual must never be positive (energy created), up to the round-off
  // of the energy sums, 1e-9 of the scale (measured exactly 0 at 1e3..1e5).
  std::string why;
  if (omegaMax(scene) * scene.run.integrator.dt < 10)
    BOOST_CHECK_MESSAGE(extreme::energyBalanceConverges(coarse, fine, 0.1, &why), name << ": " << why);
  BOOST_CHECK_LT(extreme::energyCreated(coarse), omegaMax(scene) * scene.run.integrator.dt < 1 ? 1e-3 : 1e-9);
}

/// Explicit Runge-Kutta on a stiff system: refused before integrating, with the stable step,
/// the mode and the advice in the message, and quickly (no crawl).
/// `kind` replaces the scene's integrator (rk8pd on an RK45 scene) and `c` is its imaginary-axis
/// stability limit (run_setup.cpp: 2.8 for RK45, 3.7 for rk8pd, integrator_rk8pd_test).
void checkExplicitRefused(const std::string& name, IntegratorKind kind = IntegratorKind::RungeKutta, double c = 2.8) {
  Scene scene = extreme::load(name);
  scene.run.integrator.kind = kind;
  const ReducedModel model(scene.model);
  const double h_stable = c / omegaMax(scene);  // the method's imaginary-axis limit
  // A step budget of 1e4: the stiff cases need 4.5e4 (1e4 omega_1) to 4.5e5 (1e5 omega_1)
  // RK45 steps at the stable step, so the up-front estimate must refuse them.
  RunSpec spec = scene.run;
  spec.explicit_step_limit = 1e4;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const RunResult r = simulate(model, spec);
    BOOST_FAIL(name << ": explicit run not refused (ok = " << r.ok << ", " << r.stats.steps << " steps)");
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    BOOST_TEST_MESSAGE(name << ": refused: " << msg);
    BOOST_CHECK(msg.find("stability limit") != std::string::npos);
    BOOST_CHECK(msg.find("mode") != std::string::npos);
    BOOST_CHECK(msg.find("generalized_alpha") != std::string::npos);
    // The named step is 2.8 / omega_max to the 6 digits printed (or close: the reduced
    // system's omega_max at t = 0 includes the contact coupling, within 1% of the separate
    // bodies' largest frequency for these light wheels).
    const std::string key = "stability limit ";
    const std::size_t at = msg.find(key);
    BOOST_REQUIRE(at != std::string::npos);
    const double named = std::stod(msg.substr(at + key.size()));
    BOOST_CHECK_MESSAGE(std::abs(named - h_stable) < 0.01 * h_stable,
                        "stable step named " << named << ", expected " << c << " / omega_max = " << h_stable << " (1%): " << msg);
  }
  BOOST_CHECK_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
}

}  // namespace

BOOST_AUTO_TEST_CASE(stiff_vehicle_galpha_1e2) { checkGalpha("stiff_vehicle_1e2_galpha"); }
BOOST_AUTO_TEST_CASE(stiff_vehicle_galpha_1e3) { checkGalpha("stiff_vehicle_1e3_galpha"); }
BOOST_AUTO_TEST_CASE(stiff_vehicle_galpha_1e4) { checkGalpha("stiff_vehicle_1e4_galpha"); }
BOOST_AUTO_TEST_CASE(stiff_vehicle_galpha_1e5) { checkGalpha("stiff_vehicle_1e5_galpha"); }

// RK45 at 1e2 omega_1: the stable step allows the run.
BOOST_AUTO_TEST_CASE(stiff_vehicle_rk45_1e2_handled) { extreme::checkHandled("stiff_vehicle_1e2_rk45", "stiff_vehicle_1e2_galpha"); }
// msbdf at 1e2 and 1e3 omega_1 (its steps still follow the stiff mode: 10699 and 53245,
// docs/stability.md; 1e4 and 1e5 take 8.5 s and 58 s, too long for the suite).
BOOST_AUTO_TEST_CASE(stiff_vehicle_bdf_1e2_handled) { extreme::checkHandled("stiff_vehicle_1e2_bdf", "stiff_vehicle_1e2_galpha"); }
BOOST_AUTO_TEST_CASE(stiff_vehicle_bdf_1e3_handled) { extreme::checkHandled("stiff_vehicle_1e3_bdf", "stiff_vehicle_1e3_galpha"); }
BOOST_AUTO_TEST_CASE(stiff_vehicle_rk45_1e4_refused) { checkExplicitRefused("stiff_vehicle_1e4_rk45"); }
BOOST_AUTO_TEST_CASE(stiff_vehicle_rk45_1e5_refused) { checkExplicitRefused("stiff_vehicle_1e5_rk45"); }
BOOST_AUTO_TEST_CASE(many_modes_rk45_refused) { checkExplicitRefused("many_modes_rk45"); }
// rk8pd is explicit too: 3.7 / omega_max, about 3.4e4 steps at 1e4 omega_1 (more than the
// budget of 1e4); before the guard covered it, the run was not refused and crawled.
BOOST_AUTO_TEST_CASE(stiff_vehicle_rk8pd_1e4_refused) {
  checkExplicitRefused("stiff_vehicle_1e4_rk45", IntegratorKind::RungeKutta8, 3.7);
}

// 150 modes, omega_max / omega_1 > 1e4: generalized-alpha at 4000 steps (omega_max dt > 30)
// stays stable and gives the low-mode response: midspan within 1% of the 12-mode run of the
// same crossing (the modes 13..150 add less than the truncation bound sum_{n>12} n^-4 to a
// point-load deflection, and their dynamic part is damped).
BOOST_AUTO_TEST_CASE(many_modes_galpha) {
  Scene scene = extreme::load("many_modes_galpha");
  // omega_max / omega_1 of this scene is 21262 (150 modes of a 120-element beam made axially
  // near-rigid, A = 1000 m^2, so that the axial modes do not fill the lowest 150; with A = 0.1
  // they interleave and 150 modes reach only 2427). The issue asks for at least 1e4.
  const double w_ratio = omegaMax(scene) / 35.756;
  BOOST_CHECK_GE(w_ratio, 1e4);
  scene.run.integrator.dt *= 4;  // 1000 steps keeps the test short; still omega_1 dt = 0.35
  const RunResult r = extreme::run(scene);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  // The same scene with the 40-element beam and 12 modes (the other extreme scenes' beam).
  nlohmann::json j = nlohmann::json::parse(std::ifstream(extreme::scenePath("many_modes_galpha")));
  j["structure"]["elements"] = 40;
  j["structure"]["modes"] = 12;
  Scene base = parseScene(j.dump(), extreme::scenePath("many_modes_galpha"));
  base.run.integrator.dt = scene.run.integrator.dt;
  const RunResult r12 = extreme::run(base);
  BOOST_REQUIRE_MESSAGE(r12.ok, r12.message);
  const double diff = extreme::relativeDifference(r, r12, extreme::column(r, "midspan [m]"));
  BOOST_TEST_MESSAGE("many_modes_galpha: omega_max/omega_1 " << w_ratio << ", steps " << r.stats.steps << ", wall "
                                                            << r.wall_seconds << " s, vs 12 modes " << diff
                                                            << ", energy balance " << r.energy_balance_max);
  BOOST_CHECK_LT(diff, 1e-2);
  // Relative to the vibration energy: measured 1.3e-6 (150 modes up to 21262 omega_1, most of
  // them unresolved and dissipated by rho_inf = 0.9, but barely excited); 1e-5 leaves a factor 8.
  BOOST_CHECK_LT(r.energy_balance_max, 1e-5);
}

// Undamped, rho_inf = 1 (no numerical dissipation): the energy balance residual stays bounded
// and does not grow secularly. Run at 1e5 steps here (the scene's 1e6 in docs/stability.md):
// the residual of the second half of the run must not exceed twice that of the first half
// (secular growth would make it grow with time; a bounded oscillating error does not).
BOOST_AUTO_TEST_CASE(undamped_long_run) {
  Scene scene = extreme::load("undamped_1e6_steps");
  scene.run.integrator.dt *= 10;
  const RunResult r = extreme::run(scene);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  const int res = extreme::column(r, "E_residual [J]"), E = extreme::column(r, "E [J]");
  double first = 0, second = 0, scale = 0;
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    (i < r.rows.size() / 2 ? first : second) = std::max(i < r.rows.size() / 2 ? first : second, std::abs(r.rows[i](res)));
    scale = std::max(scale, std::abs(r.rows[i](E)));
  }
  BOOST_TEST_MESSAGE("undamped (1e5 steps): wall " << r.wall_seconds << " s, energy balance " << r.energy_balance_max
                                                  << ", max residual first half " << first << " J, second half "
                                                  << second << " J, energy scale " << scale << " J");
  BOOST_CHECK_LE(second, 2 * first + 1e-12 * scale);
  // Relative to the vibration energy: measured 2.7e-9 (rho_inf = 1, 1e5 steps); 1e-7 leaves a
  // factor 30 (the old bound 1e-3 was against the travel's kinetic energy and could not fail).
  BOOST_CHECK_LT(r.energy_balance_max, 1e-7);
}

// Free-free, undamped, no gravity, no loads: the drive between the two bodies is internal, so
// the transverse momentum P_y of both bodies is conserved while the wheel is on the structure.
// It is not at the exit: the wheel leaves onto the FIXED exit track while the free rail end is
// displaced and moving, so the track takes the wheel's transverse momentum (this was the
// "402 N s drift" once listed as an open defect: all of it is the last sample). The run must
// say so in a note.
BOOST_AUTO_TEST_CASE(free_free_momentum) {
  Scene scene = extreme::load("free_free_undamped");
  scene.run.momentum = true;
  double dL[2] = {0, 0};  // max |L_z - L_z(0)| before the exit, coarse and fine
  auto drift = [&](int steps, RunResult* out) {
    Scene sc = scene;
    sc.run.integrator.dt = (sc.run.t_end - sc.run.t_start) / steps;
    const RunResult r = extreme::run(sc);
    BOOST_REQUIRE_MESSAGE(r.ok, r.message);
    const int py = extreme::column(r, "P_y [N s]"), lz = extreme::column(r, "L_z [N m s]");
    double d = 0, l = 0;
    for (std::size_t i = 0; i + 1 < r.rows.size(); ++i) {  // every sample before the exit
      d = std::max(d, std::abs(r.rows[i](py) - r.rows.front()(py)));
      l = std::max(l, std::abs(r.rows[i](lz) - r.rows.front()(lz)));
    }
    dL[out ? 1 : 0] = l;
    if (out) *out = r;
    return d;
  };
  RunResult r;
  const double d_fine = drift(20000, &r), d_coarse = drift(10000, nullptr);
  // Momentum scale: total mass 24 t times the largest vibration velocity, omega_1 * 5 mm with
  // omega_1 = 81 rad/s for the free-free beam: about 1e4 N s.
  const double scale = 24000.0 * 81.0 * 0.005;
  BOOST_TEST_MESSAGE("free_free_undamped: |P_y - P_y(0)| max " << d_coarse << " / " << d_fine
                                                  << " N s at 10000 / 20000 steps (scale " << scale << "), energy balance "
                                                  << r.energy_balance_max);
  // With a time-varying mass matrix generalized-alpha conserves momentum only to its
  // truncation error: the drift must be second order in dt (measured ratio 3.9; 3..5 allows
  // for the pre-asymptotic range) and small (measured 8.9e-4 N s = 9e-8 of the scale; 1e-6
  // leaves a factor 10 and is far below the 4e-2 the exit causes).
  BOOST_TEST(d_coarse / d_fine > 3.0);
  BOOST_TEST(d_coarse / d_fine < 5.0);
  BOOST_TEST(d_fine < 1e-6 * scale);
  // Relative to the vibration energy (a 5 mm first-mode swing and the wheel's exchange with
  // it): measured 2.6e-6 at 20000 steps; 1e-5 leaves a factor 4.
  BOOST_CHECK_LT(r.energy_balance_max, 1e-5);
  // The exit: the last sample loses the wheel's transverse momentum m * v_y to the fixed track,
  // and the run names it.
  const int py = extreme::column(r, "P_y [N s]");
  const double loss = std::abs(r.rows.back()(py) - r.rows[r.rows.size() - 2](py));
  bool noted = false;
  double dv = 0;
  for (const std::string& n : r.notes)
    if (n.find("wheel 0 leaves the structure") != std::string::npos && n.find("displaced by") != std::string::npos) {
      noted = true;
      const std::size_t at = n.find("transverse velocity ");
      if (at != std::string::npos) dv = std::stod(n.substr(at + 20));
    }
  BOOST_TEST(noted);
  // 4000 kg times the velocity the note reports (printed to 6 digits, so 1e-5 relative), plus
  // the interior drift of the last output interval.
  BOOST_TEST(std::abs(loss - 4000.0 * dv) < 1e-5 * loss + d_fine);

  // Angular momentum: no torque acts while the wheel is on the beam (constant speed, no loads,
  // the contact torques cancel), so L_z is conserved there to the truncation error: second
  // order (measured 0.0485 / 0.0129 N m s, ratio 3.8) and small against m v l = 4000 x 20 x 20
  // = 1.6e6 N m s (measured 8e-9 of it; 1e-7 leaves a factor 12). At the exit the fixed track's
  // impulse changes L by about 8e3 N m s; the balance books it as a jump, so the residual of the
  // last sample stays at the interior drift (measured 3.2e-3 N m s).
  const double L_scale = 4000.0 * 20.0 * 20.0;
  BOOST_TEST_MESSAGE("free_free_undamped: |L_z - L_z(0)| max " << dL[0] << " / " << dL[1] << " N m s");
  BOOST_TEST(dL[0] / dL[1] > 3.0);
  BOOST_TEST(dL[0] / dL[1] < 5.0);
  BOOST_TEST(dL[1] < 1e-7 * L_scale);
  const int lz = extreme::column(r, "L_z [N m s]"), lr = extreme::column(r, "L_z_residual [N m s]");
  BOOST_TEST(std::abs(r.rows.back()(lz) - r.rows.front()(lz)) > 1e3);
  BOOST_TEST(std::abs(r.rows.back()(lr)) < dL[1]);
}
