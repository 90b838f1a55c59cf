// Tests of the lift-off check (lib/src/simulation/lift_off.cpp) and of what every integrator's steps
// hand to the run's observers (lib/src/simulation/stepper.cpp): the normal force against closed forms
// on a rigid rail, at every step of every method, counted along the rail's normal; and the
// energy balance integrated on the steps whatever the output grid (docs/theory.md,
// "Lift-off", "Energy balance", "The run loop: stepper and observers").
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "common/fixtures.hpp"
#include "common/run_columns.hpp"
#include "flextrack/track/irregularity.hpp"
#include "flextrack/simulation/observers.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kG = 9.81;

const char* kindName(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::GeneralizedAlpha: return "generalized-alpha";
    case IntegratorKind::Newmark: return "newmark";
    case IntegratorKind::RungeKutta: return "runge-kutta";
    case IntegratorKind::RungeKutta8: return "runge-kutta-8";
    case IntegratorKind::Bdf: return "bdf";
    case IntegratorKind::Gauss: return "gauss";
    case IntegratorKind::Radau: return "radau";
  }
  return "?";
}

// A point mass m at speed v on the rigid approach track (G = 0) over a harmonic vertical
// profile r(sigma) = a sin(k sigma + phi), k = 2 pi / lambda. Its wheel follows y = r(sigma(t))
// exactly, so y'' = v^2 r'' and the rail holds it with N = m (g + v^2 r''(sigma)), tensile where
// v^2 a k^2 sin(k sigma + phi) > g.
struct ProfileCase {
  double m = 1000, v = 20, a = 2.6e-3, lambda = 2.0, phi = 0.2;
  // The wheel starts at sigma = -4 m (two wavelengths before sigma = 0) and travels 1.2 m,
  // all on the 5 m approach track.
  double s0 = -4.0, t_end = 0.06;
  double k() const { return 2 * kPi / lambda; }
};

ReducedModel profileModel(const ProfileCase& c) {
  ModelSpec spec;
  spec.structure = testBeam2d(4);
  spec.structure_modes = 4;
  spec.vehicle = makePointMass(2, c.m, Eigen::Vector3d::Zero());
  spec.wheels = {Wheel{0, 0}};
  spec.rails = {wholeBeamRail(spec.structure, 5.0, 1.0)};
  spec.gravity = Eigen::Vector3d(0, -kG, 0);
  auto ti = std::make_shared<TrackIrregularity>();
  ti->rails.assign(1, RailIrregularity{std::make_shared<RailProfile>(RailProfile::harmonics({{c.a, c.lambda, c.phi}})),
                                       nullptr});
  spec.irregularity = ti;
  return ReducedModel(spec);
}

// N(t) / m of the closed form, with sigma(t) from the model's own rail coordinate at s(t).
double normalPerMass(const ProfileCase& c, const ReducedModel& model, double t) {
  const double sigma = model.contact().sigma(0, c.s0 + c.v * t);
  return kG - c.v * c.v * c.a * c.k() * c.k() * std::sin(c.k() * sigma + c.phi);
}

// The first time the closed-form N turns tensile in (0, t_end): a scan at 1e-6 s (the tensile
// stretch lasts 9 ms), then bisection to 1e-15 s.
double firstTensileTime(const ProfileCase& c, const ReducedModel& model) {
  double lo = 0, hi = -1;
  for (double t = 1e-6; t <= c.t_end; t += 1e-6) {
    if (normalPerMass(c, model, t) < 0) {
      hi = t;
      break;
    }
    lo = t;
  }
  BOOST_REQUIRE(hi > 0);
  while (hi - lo > 1e-15) {
    const double mid = 0.5 * (lo + hi);
    (normalPerMass(c, model, mid) < 0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

RunSpec profileRun(const ProfileCase& c, IntegratorKind kind, LiftOffPolicy policy) {
  RunSpec run;
  run.motion = makeConstantSpeed(c.s0, c.v);
  run.integrator.kind = kind;
  run.integrator.dt = c.t_end / 4000;  // 4000 steps
  run.t_end = c.t_end;
  run.output_dt = c.t_end / 6;         // 7 output samples
  run.on_lift_off = policy;
  return run;
}

// Counts the observers' advance() calls: the power grid's intervals.
class AdvanceCounter final : public RunObserver {
 public:
  bool advance(const RunState&) override { return ++count, true; }
  long count = 0;
};

const IntegratorKind kAllKinds[] = {IntegratorKind::GeneralizedAlpha, IntegratorKind::Newmark,
                                    IntegratorKind::Gauss,            IntegratorKind::Radau,
                                    IntegratorKind::RungeKutta,       IntegratorKind::RungeKutta8,
                                    IntegratorKind::Bdf};

}  // namespace

// Every accepted step of every method reaches the observers' advance(), whatever the output
// grid: on the approach track at constant speed there are no switch points or breakpoints,
// so the advances are exactly the steps.
BOOST_AUTO_TEST_CASE(every_step_of_every_integrator_reaches_the_observers) {
  const ProfileCase c;
  const ReducedModel model = profileModel(c);
  for (IntegratorKind kind : kAllKinds) {
    AdvanceCounter counter;
    const RunResult res = simulate(model, profileRun(c, kind, LiftOffPolicy::Warn), {&counter});
    BOOST_REQUIRE_MESSAGE(res.ok, res.message);
    BOOST_TEST_MESSAGE(kindName(kind) << ": " << res.stats.steps << " steps, " << counter.count << " advances");
    BOOST_TEST(counter.count == res.stats.steps, kindName(kind));
  }
}

// The first tensile time and the lowest normal force against the closed form, for the
// fixed-step methods (4000 steps of dt = 1.5e-5 s, 7 output samples).
BOOST_AUTO_TEST_CASE(lift_off_is_found_at_the_closed_form_time_by_every_fixed_step_method) {
  const ProfileCase c;
  const ReducedModel model = profileModel(c);
  const double t_star = firstTensileTime(c, model);
  // The lowest N of the closed form: at sin = 1, m (g - v^2 a k^2).
  const double N_min = c.m * (kG - c.v * c.v * c.a * c.k() * c.k());
  BOOST_TEST_MESSAGE("closed form: first tensile at t = " << t_star << " s, N_min = " << N_min << " N");
  BOOST_REQUIRE(N_min < 0);
  for (IntegratorKind kind : {IntegratorKind::GeneralizedAlpha, IntegratorKind::Newmark, IntegratorKind::Gauss,
                              IntegratorKind::Radau}) {
    const RunSpec warn = profileRun(c, kind, LiftOffPolicy::Warn);
    const double dt = warn.integrator.dt;
    const RunResult res = simulate(model, warn);
    BOOST_REQUIRE_MESSAGE(res.ok, res.message);
    BOOST_TEST_MESSAGE(kindName(kind) << ": detected " << res.lift_off.detected << " at t = " << res.lift_off.t
                                      << " s, lowest normal force " << res.lift_off.min_normal << " N");
    BOOST_TEST(res.lift_off.checked);
    BOOST_TEST(res.lift_off.detected, kindName(kind));
    BOOST_TEST(!res.lift_off.on_structure);
    // The sign change lies in the step whose end is the first tensile sample, and the time is
    // interpolated inside it: within one step of the closed form's. (The normal force at the
    // samples is the closed form to round-off: on a rigid rail F_c = f_2c - Mcc p'' is
    // algebraic in the prescribed motion.)
    BOOST_TEST(std::abs(res.lift_off.t - t_star) <= dt, kindName(kind));
    // The lowest sampled N is above the true minimum by at most the parabola's rise over half a
    // step: N'' / 2 (dt / 2)^2 with |N''| <= m v^4 a k^4; plus 1e-9 m g of round-off.
    const double rise = 0.5 * c.m * std::pow(c.v, 4) * c.a * std::pow(c.k(), 4) * 0.25 * dt * dt;
    BOOST_TEST(res.lift_off.min_normal >= N_min - 1e-9 * c.m * kG, kindName(kind));
    BOOST_TEST(res.lift_off.min_normal <= N_min + rise + 1e-9 * c.m * kG, kindName(kind));

    // "stop": the run ends there, failed, naming the lift-off.
    const RunResult stopped = simulate(model, profileRun(c, kind, LiftOffPolicy::Stop));
    BOOST_TEST(!stopped.ok, kindName(kind));
    BOOST_TEST(stopped.message.find("lift-off") != std::string::npos, stopped.message);
    BOOST_TEST(std::abs(stopped.lift_off.t - t_star) <= dt, kindName(kind));
  }
}

// A point mass braking at s'' on a rail inclined by theta: a pinned beam along x under
// gravity tilted by theta from -y (the 6 degree beam seen in its own frame; pinned supports
// need a beam along an axis), the wheel on its rigid approach track (G = 0). Normal to the
// rail it has no acceleration, so the rail's normal force is N = m g cos(theta) whatever s'';
// along the rail the drive carries m (g sin(theta) - s''), which is no normal force. In 3D
// the same in the rail's normal plane (the weight has no lateral part there).
BOOST_AUTO_TEST_CASE(the_normal_force_on_an_incline_is_m_g_cos_theta_whatever_the_braking) {
  const double m = 1000, theta = 6 * kPi / 180;
  for (int dim : {2, 3}) {
    ModelSpec spec;
    spec.structure = makeBeam(dim, 10.0, 8, testBeamSection(), MassKind::Consistent, BeamEnds::PinnedPinned);
    spec.structure_modes = 6;
    spec.vehicle = makePointMass(dim, m, Eigen::Vector3d::Zero());
    spec.wheels = {Wheel{0, 0}};
    spec.rails = {wholeBeamRail(spec.structure, 8.0, 1.0)};
    spec.gravity = kG * Eigen::Vector3d(-std::sin(theta), -std::cos(theta), 0);  // uphill along +x
    const ReducedModel model(spec);
    for (double decel : {-5.0, -60.0}) {
      RunSpec run;
      run.motion = makeConstantAcceleration(-6.0, 20.0, decel);  // 0.2 s: at most 4 m, on the approach
      run.integrator.dt = 1e-3;
      run.t_end = 0.2;
      run.output_dt = 0.01;
      EnvelopeRecorder env;
      const RunResult res = simulate(model, run, {&env});
      BOOST_REQUIRE_MESSAGE(res.ok, res.message);
      const double expect = m * kG * std::cos(theta);
      BOOST_TEST_MESSAGE(dim << "D, s'' = " << decel << " m/s^2: lowest normal force " << res.lift_off.min_normal
                             << " N, m g cos(theta) = " << expect << " N");
      // F_c is algebraic in the prescribed motion on a rigid rail: round-off of a few products
      // of m g sized terms, 1e-9 relative.
      BOOST_TEST(res.lift_off.checked);
      BOOST_TEST(!res.lift_off.detected);
      BOOST_TEST(std::abs(res.lift_off.min_normal - expect) <= 1e-9 * expect);
      BOOST_REQUIRE(env.wheels().size() == 1u);
      BOOST_TEST(std::abs(env.wheels()[0].min_normal - expect) <= 1e-9 * expect);
    }
  }
}

// The contact normal: gravity without its part along the rail, normalized; none when gravity
// is along the rail or absent.
BOOST_AUTO_TEST_CASE(the_contact_normal_lies_in_the_rails_normal_plane) {
  const Eigen::Vector3d e = Eigen::Vector3d(1, 2, 2) / 3.0, g(0.3, -9.7, 1.1);
  const Eigen::Vector3d n = contactNormal(g, e);
  BOOST_TEST(std::abs(n.norm() - 1) < 1e-15);
  BOOST_TEST(std::abs(n.dot(e)) < 1e-15);
  const Eigen::Vector3d g_perp = g - g.dot(e) * e;  // n is along it
  BOOST_TEST((n - g_perp / g_perp.norm()).norm() < 1e-15);
  BOOST_TEST(n.dot(g) > 0);
  BOOST_TEST(contactNormal(Eigen::Vector3d::Zero(), e).norm() == 0.0);
  BOOST_TEST(contactNormal(-kG * e, e).norm() == 0.0);
}

// A sprung "dashpot" vehicle (wheel 50 kg, body 500 kg on a spring of 4 ms period, modal
// damping 5 %) crossing a 6 m pinned beam under Gauss and Radau collocation. The energy
// balance is integrated on the integrator's steps, so 100 output samples give the residual of
// an output at every step (to round-off), and that residual is the trapezoidal rule's on the
// steps: the powers oscillate at the chassis frequency omega at most (the bilinear terms at 2
// omega carry the vibration's square, 5 orders below the static terms here), and the trapezoid
// of an oscillation at omega over steps dt errs by (omega dt)^2 / 12 of what it exchanges,
// which is at most the energy scale; the collocation's own error, (omega dt)^5 and below, is
// far under it. Bound: (omega dt)^2 / 12 of the scale, 2.2e-5 at dt = 1e-5 s.
BOOST_AUTO_TEST_CASE(the_energy_balance_is_integrated_on_the_steps_whatever_the_output_grid) {
  const double mw = 50, M = 500, omega = 2 * kPi / 4e-3, kv = M * omega * omega, L = 6, v = 30;
  FeModel veh;
  veh.dim = 2;
  veh.name = "vehicle";
  veh.nodes = Eigen::MatrixX3d::Zero(2, 3);
  veh.nodes.row(1) << 0, 1, 0;
  veh.dof = Eigen::Matrix<int, Eigen::Dynamic, 6>::Constant(2, 6, -1);
  veh.dof(0, Ux) = 0, veh.dof(0, Uy) = 1, veh.dof(1, Ux) = 2, veh.dof(1, Uy) = 3;
  const std::vector<Eigen::Triplet<double>> mt = {{0, 0, mw}, {1, 1, mw}, {2, 2, M}, {3, 3, M}};
  const std::vector<Eigen::Triplet<double>> kt = {{0, 0, kv}, {2, 2, kv}, {0, 2, -kv}, {2, 0, -kv},
                                                  {1, 1, kv}, {3, 3, kv}, {1, 3, -kv}, {3, 1, -kv}};
  veh.M.resize(4, 4);
  veh.K.resize(4, 4);
  veh.M.setFromTriplets(mt.begin(), mt.end());
  veh.K.setFromTriplets(kt.begin(), kt.end());
  ModelSpec spec;
  spec.structure = makeBeam(2, L, 12, testBeamSection(), MassKind::Consistent, BeamEnds::PinnedPinned);
  spec.structure_modes = 6;
  spec.vehicle = veh;
  spec.vehicle_modes = 2;
  spec.vehicle_damping.kind = DampingSpec::Kind::Modal;
  spec.vehicle_damping.ratio = 0.05;
  spec.wheels = {Wheel{0, 0}};
  spec.rails = {wholeBeamRail(spec.structure, 1.0, 1.0)};
  spec.gravity = Eigen::Vector3d(0, -kG, 0);
  const ReducedModel model(spec);
  const double dt = 1e-5, t_end = L / v;
  for (IntegratorKind kind : {IntegratorKind::Radau, IntegratorKind::Gauss}) {
    std::vector<RunResult> res;
    for (double out_dt : {t_end / 100, dt}) {
      RunSpec run;
      run.motion = makeConstantSpeed(0.0, v);
      run.integrator.kind = kind;
      run.integrator.dt = dt;
      run.t_end = t_end;
      run.output_dt = out_dt;
      res.push_back(simulate(model, run));
      BOOST_REQUIRE_MESSAGE(res.back().ok, res.back().message);
    }
    const RunResult &coarse = res[0], &fine = res[1];
    BOOST_TEST_MESSAGE(kindName(kind) << ": energy residual " << coarse.energy_balance_max << " with 100 samples, "
                                      << fine.energy_balance_max << " with a sample every step");
    const double bound = std::pow(omega * dt, 2) / 12;
    BOOST_TEST(coarse.energy_balance_max <= bound, kindName(kind));
    BOOST_TEST(fine.energy_balance_max <= bound, kindName(kind));
    // The same steps, the same sums: at each of the 100 output times E_residual is the one of
    // the run with a row every step, to round-off (the steps' end times differ in the last
    // bits, the stage iterations converge to 1e-13): 1e-9 of the energy scale. (The maxima
    // differ more: energy_balance_max and its scale are maxima over the rows written.)
    const int cr = column(coarse, "E_residual");
    BOOST_REQUIRE(coarse.rows.size() == 101u);
    BOOST_REQUIRE(fine.rows.size() == 20001u);
    double worst = 0;
    for (std::size_t i = 0; i < coarse.rows.size(); ++i) {
      const Eigen::VectorXd& fr = fine.rows[200 * i];
      BOOST_REQUIRE(std::abs(fr(0) - coarse.rows[i](0)) < 1e-12);
      worst = std::max(worst, std::abs(coarse.rows[i](cr) - fr(cr)));
    }
    BOOST_TEST(worst <= 1e-9 * fine.energy_scale, kindName(kind));
  }
}

// The end of the tensile window of the closed form that starts at t_a (bisection to 1e-15 s).
double tensileWindowEnd(const ProfileCase& c, const ReducedModel& model, double t_a) {
  double lo = t_a + 1e-9, hi = lo;
  BOOST_REQUIRE(normalPerMass(c, model, lo) < 0);
  while (normalPerMass(c, model, hi) < 0) hi += 1e-7;
  while (hi - lo > 1e-15) {
    const double mid = 0.5 * (lo + hi);
    (normalPerMass(c, model, mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// A tensile window shorter than a step that falls strictly between two step ends: three
// collocation steps of h = 1 ms (the step the profile check accepts for this profile at
// 20 m/s: 1.25 ms at most) with a tensile window of 0.4 h centred in the second one, so both of
// its ends are compressive and only a middle stage is tensile (Gauss s = 3: c = 0.5; Radau IIA
// s = 3: c = (4 + sqrt 6) / 10 = 0.645). The window: N / m = g - A sin(theta) with
// A = v^2 a k^2 is tensile for |theta - pi / 2| < acos(g / A), so A = g / cos(k v W / 2) makes
// it W long. The lift-off is found at the stages, whether the step ends inside an advance (one
// output interval) or at its end (an output every step).
BOOST_AUTO_TEST_CASE(a_tensile_window_inside_one_collocation_step_is_found_at_its_stages) {
  ProfileCase c;
  const double h = 1e-3, W = 0.4 * h;
  c.a = kG / std::cos(c.k() * c.v * W / 2) / (c.v * c.v * c.k() * c.k());
  {
    // Centre the first tensile window at 1.5 h: move the start.
    const ReducedModel model0 = profileModel(c);
    const double t_a = firstTensileTime(c, model0), t_b = tensileWindowEnd(c, model0, t_a);
    c.s0 += c.v * (0.5 * (t_a + t_b) - 1.5 * h);
  }
  c.t_end = 3 * h;
  const ReducedModel model = profileModel(c);
  const double t_a = firstTensileTime(c, model), t_b = tensileWindowEnd(c, model, t_a);
  BOOST_TEST_MESSAGE("closed form: tensile in [" << t_a << ", " << t_b << "] s, steps end at 1, 2, 3 ms");
  BOOST_REQUIRE(h < t_a && t_b < 2 * h);
  for (IntegratorKind kind : {IntegratorKind::Gauss, IntegratorKind::Radau}) {
    const bool gauss = kind == IntegratorKind::Gauss;
    // The nodes of the 3-stage methods (Hairer & Wanner, Tables 5.2 and 5.5).
    const std::vector<double> nodes = gauss ? std::vector<double>{0.5 - std::sqrt(15.0) / 10, 0.5, 0.5 + std::sqrt(15.0) / 10}
                                            : std::vector<double>{(4 - std::sqrt(6.0)) / 10, (4 + std::sqrt(6.0)) / 10, 1.0};
    // The closed form at the stage times: the first tensile stage and the lowest N there.
    double t_first = -1, N_stage_min = 1e300, t_before = h;
    for (double ci : nodes) {
      const double ti = h + ci * h, N = c.m * normalPerMass(c, model, ti);
      N_stage_min = std::min(N_stage_min, N);
      if (N < 0 && t_first < 0) t_first = ti;
      if (t_first < 0) t_before = ti;
    }
    BOOST_REQUIRE(t_first > 0);
    for (double out_dt : {c.t_end, h}) {
      RunSpec run = profileRun(c, kind, LiftOffPolicy::Warn);
      run.integrator.dt = h;
      run.integrator.stages = 3;
      run.output_dt = out_dt;
      const RunResult res = simulate(model, run);
      BOOST_REQUIRE_MESSAGE(res.ok, res.message);
      BOOST_TEST_MESSAGE(kindName(kind) << ", output every " << out_dt << " s: detected " << res.lift_off.detected
                                        << " at t = " << res.lift_off.t << " s, lowest normal force "
                                        << res.lift_off.min_normal << " N (closed form at the stages "
                                        << N_stage_min << " N)");
      BOOST_TEST(res.stats.steps == 3);
      BOOST_TEST(res.lift_off.detected, kindName(kind));
      // The sign change lies between the last compressive sample (a stage or the step's start)
      // and the first tensile stage, and it is interpolated there.
      BOOST_TEST(res.lift_off.t > t_before, kindName(kind));
      BOOST_TEST(res.lift_off.t <= t_first, kindName(kind));
      BOOST_TEST(res.lift_off.t >= t_a - (t_first - t_before), kindName(kind));
      // The stage's normal force is the closed form's at the stage time: on a rigid rail F_c is
      // algebraic in the prescribed motion; 1e-9 m g of round-off.
      BOOST_TEST(std::abs(res.lift_off.min_normal - N_stage_min) <= 1e-9 * c.m * kG, kindName(kind));
      // "stop" ends the run there.
      run.on_lift_off = LiftOffPolicy::Stop;
      const RunResult stopped = simulate(model, run);
      BOOST_TEST(!stopped.ok, kindName(kind));
      BOOST_TEST(stopped.message.find("lift-off") != std::string::npos, stopped.message);
    }
  }
}
