// Profiles finer than the step, and piecewise-linear profiles whose kinks are switch points
// (docs/theory.md, "Track irregularity" and "Switch points: the velocity jump"), against an
// independent modal solution of the vehicle-bridge case: a pinned beam (L 25 m, EI 3.5e10 x
// 1.3901 N m^2, 18358 kg/m, undamped, no self weight) crossed by a 5750 kg body on a
// 1595 kN/m spring (and a 4e5 N s/m damper) over a massless contact point, from the left support
// in static equilibrium, over a 10 mm ramp of the rail profile from L/3 to L/2.
#include <boost/test/unit_test.hpp>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/fixtures.hpp"
#include "common/run_columns.hpp"
#include "flextrack/track/irregularity.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double L = 25, EI = 3.5e10 * 1.3901, rhoA = 18358, Mb = 5750, kv = 1595e3, g = 9.81;
constexpr double kRamp = 0.01, kRampStart = L / 3, kRampEnd = L / 2;
int kModes = 20;  // modes kept on both sides (the convergence test keeps fewer)

// The ramp: 0 before L/3, rising linearly to 10 mm at L/2, 10 mm after.
double ramp(double x) {
  if (x <= kRampStart) return 0;
  if (x >= kRampEnd) return kRamp;
  return kRamp * (x - kRampStart) / (kRampEnd - kRampStart);
}
double rampSlope(double x) { return x > kRampStart && x < kRampEnd ? kRamp / (kRampEnd - kRampStart) : 0.0; }

struct Motion {
  double v0 = 25, a = 0;
  double x(double t) const { return v0 * t + 0.5 * a * t * t; }
  double v(double t) const { return v0 + a * t; }
  double timeAt(double x) const { return a == 0 ? x / v0 : (-v0 + std::sqrt(v0 * v0 + 2 * a * x)) / a; }
};

// The independent solution: sine modes phi_n = sin(n pi x / L) of the pinned Euler-Bernoulli
// beam (modal mass rhoA L / 2, omega_n = (n pi / L)^2 sqrt(EI / rhoA)), the body y_b (up) on
// spring kv and damper c over the contact point y_c = w(x, t) + r(x), x = x(t), which is
// massless: the load on the beam is P = kv (y_b - y_c) + c (y_b' - y_c') at x (up). The ramp's
// slope jumps at L/3 and L/2; the damper's force jumps with y_c' there, so the solver is
// stopped at those times and restarted (a discontinuous right-hand side). GSL's rk8pd at
// relative and absolute tolerance 1e-12 (on metres and m/s).
struct Reference {
  Motion m;
  double c = 0;
};

int referenceRhs(double t, const double y[], double f[], void* params) {
  const Reference& R = *static_cast<const Reference*>(params);
  const double x = R.m.x(t), v = R.m.v(t);
  double w = 0, w_t = 0, w_x = 0;
  for (int n = 1; n <= kModes; ++n) {
    const double k = n * kPi / L;
    w += y[2 * (n - 1)] * std::sin(k * x);
    w_t += y[2 * (n - 1) + 1] * std::sin(k * x);
    w_x += y[2 * (n - 1)] * k * std::cos(k * x);
  }
  const double yc = w + ramp(x), yc_t = w_t + v * (w_x + rampSlope(x));
  const double yb = y[2 * kModes], yb_t = y[2 * kModes + 1];
  const double P = kv * (yb - yc) + R.c * (yb_t - yc_t);
  for (int n = 1; n <= kModes; ++n) {
    const double k = n * kPi / L, omega2 = k * k * k * k * EI / rhoA;
    f[2 * (n - 1)] = y[2 * (n - 1) + 1];
    f[2 * (n - 1) + 1] = -omega2 * y[2 * (n - 1)] + 2 / (rhoA * L) * P * std::sin(k * x);
  }
  f[2 * kModes] = yb_t;
  f[2 * kModes + 1] = -g - P / Mb;
  return GSL_SUCCESS;
}

// Midspan deflection of the reference at `times` (increasing, from 0).
std::vector<double> referenceMidspan(const Reference& R, const std::vector<double>& times) {
  const int dim = 2 * kModes + 2;
  std::vector<double> y(dim, 0.0);
  y[2 * kModes] = -Mb * g / kv;  // static on the support: the beam unloaded there (phi_n(0) = 0)
  gsl_odeiv2_system sys{referenceRhs, nullptr, static_cast<std::size_t>(dim), const_cast<Reference*>(&R)};
  std::vector<double> stops = {R.m.timeAt(kRampStart), R.m.timeAt(kRampEnd)};
  std::vector<double> out;
  double t = 0;
  std::size_t next_stop = 0;
  gsl_odeiv2_driver* d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-5, 1e-12, 1e-12);
  for (double te : times) {
    while (next_stop < stops.size() && stops[next_stop] <= te) {
      if (stops[next_stop] > t) {
        BOOST_REQUIRE(gsl_odeiv2_driver_apply(d, &t, stops[next_stop], y.data()) == GSL_SUCCESS);
        gsl_odeiv2_driver_reset(d);  // the right-hand side jumps here
      }
      ++next_stop;
    }
    if (te > t) BOOST_REQUIRE(gsl_odeiv2_driver_apply(d, &t, te, y.data()) == GSL_SUCCESS);
    double w = 0;
    for (int n = 1; n <= kModes; ++n) w += y[2 * (n - 1)] * std::sin(n * kPi / 2);
    out.push_back(w);
  }
  gsl_odeiv2_driver_free(d);
  return out;
}

// The vehicle: wheel node 0 (massless, Ux and Uy held by the contact) and body node 1 (Uy
// only, mass Mb) on the spring kv and, with c > 0, a damper c (FeModel::D).
FeModel bodyOnSpring(double c) {
  FeModel v;
  v.dim = 2;
  v.name = "vehicle";
  v.nodes = Eigen::MatrixX3d::Zero(2, 3);
  v.nodes.row(1) << 0, 1, 0;
  v.dof = Eigen::Matrix<int, Eigen::Dynamic, 6>::Constant(2, 6, -1);
  v.dof(0, Ux) = 0;
  v.dof(0, Uy) = 1;
  v.dof(1, Uy) = 2;
  std::vector<Eigen::Triplet<double>> m = {{2, 2, Mb}};
  std::vector<Eigen::Triplet<double>> k = {{1, 1, kv}, {2, 2, kv}, {1, 2, -kv}, {2, 1, -kv}};
  std::vector<Eigen::Triplet<double>> d = {{1, 1, c}, {2, 2, c}, {1, 2, -c}, {2, 1, -c}};
  v.M.resize(3, 3);
  v.K.resize(3, 3);
  v.M.setFromTriplets(m.begin(), m.end());
  v.K.setFromTriplets(k.begin(), k.end());
  if (c > 0) {
    Eigen::SparseMatrix<double> D(3, 3);
    D.setFromTriplets(d.begin(), d.end());
    v.D = D;
  }
  return v;
}

// The ramp tabulated every `spacing` m over sigma = -1 .. L + 1 (its kinks on table points).
std::shared_ptr<const RailProfile> rampTable(double spacing, TableInterpolation interp) {
  std::vector<double> x, r;
  const long n = std::lround((L + 2) / spacing);
  for (long i = 0; i <= n; ++i) {
    x.push_back(-1 + static_cast<double>(i) * spacing);
    r.push_back(ramp(x.back()));
  }
  return std::make_shared<const RailProfile>(RailProfile::table(x, r, interp));
}

ModelSpec vbiModel(double c, std::shared_ptr<const RailProfile> profile) {
  ModelSpec spec;
  BeamSection sec;
  sec.E = 3.5e10;
  sec.Iz = 1.3901;
  sec.A = 1.0;
  sec.rho = rhoA;
  spec.structure = makeBeam(2, L, 100, sec, MassKind::Consistent, BeamEnds::PinnedPinned);
  spec.structure_modes = kModes;
  spec.structure_mode_kinds = {ModeKind::Transverse};
  spec.vehicle = bodyOnSpring(c);
  spec.vehicle_modes = 1;
  if (c > 0) spec.vehicle_damping.kind = DampingSpec::Kind::Matrix;
  spec.wheels = {Wheel{0, 0}};
  spec.rails = {wholeBeamRail(spec.structure, 2, 2)};
  spec.gravity = Eigen::Vector3d(0, -g, 0);
  spec.structure_gravity = false;
  auto ti = std::make_shared<TrackIrregularity>();
  ti->rails.assign(1, RailIrregularity{std::move(profile), nullptr});
  spec.irregularity = ti;
  return spec;
}

struct Compared {
  double peak = 0, diff = 0;
  double relative() const { return diff / peak; }
};

RunSpec vbiRun(const Motion& m, double dt) {
  RunSpec run;
  run.motion = m.a == 0 ? makeConstantSpeed(0, m.v0) : makeConstantAcceleration(0, m.v0, m.a);
  run.integrator.dt = dt;
  run.integrator.rho_inf = 1.0;
  run.t_end = m.timeAt(L);
  run.output_dt = 0;
  run.initial.kind = InitialState::Kind::Static;
  run.probes = {Probe{Probe::Kind::RailPoint, 0, Uy, 0, L / 2, "midspan"}};
  return run;
}

// flextrack's midspan history against the reference at the output times.
Compared compare(const ReducedModel& model, const Reference& R, double dt) {
  const RunResult res = simulate(model, vbiRun(R.m, dt));
  BOOST_REQUIRE_MESSAGE(res.ok, res.message);
  const int cm = column(res, "midspan");
  std::vector<double> t, w;
  for (const Eigen::VectorXd& row : res.rows) {
    t.push_back(row(0));
    w.push_back(row(cm));
  }
  const std::vector<double> ref = referenceMidspan(R, t);
  Compared c;
  for (std::size_t i = 0; i < t.size(); ++i) {
    c.peak = std::max(c.peak, std::abs(ref[i]));
    c.diff = std::max(c.diff, std::abs(w[i] - ref[i]));
  }
  return c;
}

std::string refusal(const ReducedModel& model, const RunSpec& run) {
  try {
    simulate(model, run);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// The four runs of the case (undamped and with the 4e5 N s/m damper, at 25 m/s and
// accelerating from 25 m/s at 10 m/s^2, up to 33.5 m/s) with the ramp tabulated every 1, 2 and
// 5 mm as a piecewise-linear table, at dt 1e-4 s (2.5 to 3.4 mm of travel a step): the kinks
// are switch points, so each table is the ramp itself (the 5 mm table cuts the corner at L/3,
// which falls between its points, over 5 mm) and the run follows it. Tolerance: the same 20
// modes on both sides; they differ by the FE dispersion of the 100-element mesh ((k h)^4 / 2880
// in frequency: 5e-5 at mode 20) and by generalized alpha's phase error (omega dt)^2 / 12, which
// reaches O(1) for the highest kept modes at this step; measured 1.7e-5 (undamped) to 3.8e-4
// (damped, accelerating) of the peak. Allowed 1e-3, a third of the 3e-3 a run must meet here.
BOOST_AUTO_TEST_CASE(linear_tables_of_the_ramp_match_the_modal_solution) {
  for (double c : {0.0, 4e5})
    for (double a : {0.0, 10.0}) {
      Reference R;
      R.m.a = a;
      R.c = c;
      for (double h : {1e-3, 2e-3, 5e-3}) {
        const ReducedModel model(vbiModel(c, rampTable(h, TableInterpolation::Linear)));
        const Compared r = compare(model, R, 1e-4);
        BOOST_TEST_MESSAGE("c " << c << " N s/m, a " << a << " m/s^2, table every " << h * 1e3 << " mm: peak "
                                << r.peak << " m, largest difference " << r.relative() << " of it");
        BOOST_TEST(r.relative() < 1e-3);
      }
    }
}

// With the damper the contact velocity, and so the damper force, jumps at each kink: the run
// ends a step there and restarts (the switch point), so the error stays second order in dt.
// 8 modes on both sides, so that omega dt < 0.7 for all of them from dt 4e-4 s (the
// asymptotic range); measured ratios 2.4, 4.06, 4.06 from 4e-4 to 5e-5 s. Required: a ratio
// above 3.5 at each halving from 2e-4 s (first order would give 2).
BOOST_AUTO_TEST_CASE(linear_table_with_the_damper_converges_at_second_order) {
  kModes = 8;
  Reference R;
  R.c = 4e5;
  const ReducedModel model(vbiModel(R.c, rampTable(1e-3, TableInterpolation::Linear)));
  std::vector<double> e;
  for (double dt : {2e-4, 1e-4, 5e-5}) {
    e.push_back(compare(model, R, dt).relative());
    BOOST_TEST_MESSAGE("dt " << dt << " s: largest difference " << e.back() << " of the peak");
  }
  kModes = 20;
  BOOST_TEST(e[0] / e[1] > 3.5);
  BOOST_TEST(e[1] / e[2] > 3.5);
}

// A cubic spline through the same 1 mm table puts a spike of r'' at each kink, a few
// millimetres wide, which a step of 2.5 mm of travel samples or misses: the run is refused,
// naming the profile, the speed and the step it needs. The 5 mm spline at 25 m/s and dt 1e-4 s
// is resolved (accepted) and within 1e-3 of the peak (measured 1.8e-5); accelerating to
// 33.5 m/s it is refused (defect 8.6e-2).
BOOST_AUTO_TEST_CASE(a_spline_finer_than_the_step_is_refused_with_the_step_it_needs) {
  Reference R;
  const ReducedModel fine(vbiModel(0, rampTable(1e-3, TableInterpolation::Spline)));
  const std::string why = refusal(fine, vbiRun(R.m, 1e-4));
  BOOST_TEST_MESSAGE(why);
  BOOST_TEST(why.find("track.irregularity: the vertical profile of rail 0") != std::string::npos);
  BOOST_TEST(why.find("25 m/s") != std::string::npos);
  BOOST_TEST(why.find("it needs a step of at most") != std::string::npos);
  BOOST_TEST(why.find("\"interpolation\": \"linear\"") != std::string::npos);
  const ReducedModel coarse(vbiModel(0, rampTable(5e-3, TableInterpolation::Spline)));
  BOOST_TEST(refusal(coarse, vbiRun(R.m, 1e-4)).empty());
  BOOST_TEST(compare(coarse, R, 1e-4).relative() < 1e-3);
  R.m.a = 10;
  BOOST_TEST(refusal(coarse, vbiRun(R.m, 1e-4)).find("33.541 m/s") != std::string::npos);
}

// A PSD profile down to 0.1 m at 50 m/s with dt 2 ms travels one shortest wavelength a step:
// refused. The step it names (0.1 m / 50 m/s / 2^k) meets the limit: the run at that step is
// accepted.
BOOST_AUTO_TEST_CASE(a_psd_profile_shorter_than_the_step_is_refused) {
  PsdSpec ps;
  ps.kind = SpectrumKind::GermanLow;
  ps.wavelength_min = 0.1;
  ps.wavelength_max = 20;
  ps.length = 60;
  auto p = std::make_shared<const RailProfile>(generatePsdProfile(ps).profile);
  const ReducedModel model(vbiModel(0, p));
  Motion m;
  m.v0 = 50;
  RunSpec run = vbiRun(m, 2e-3);
  const std::string why = refusal(model, run);
  BOOST_TEST_MESSAGE(why);
  BOOST_TEST(why.find("50 m/s") != std::string::npos);
  BOOST_TEST(why.find("interpolation") == std::string::npos);  // not a table: no table advice
  const std::size_t at = why.find("it needs a step of at most ");
  BOOST_REQUIRE(at != std::string::npos);
  const double dt_needed = std::stod(why.substr(at + 27));
  BOOST_TEST(dt_needed < 2e-3 / 8);
  BOOST_TEST(refusal(model, vbiRun(m, dt_needed)).empty());
}


// The scene key: "interpolation": "linear" makes a piecewise-linear table whose kinks are its
// interior points where the slope changes; the default stays the cubic spline; a bad value
// names the key and the choices.
BOOST_AUTO_TEST_CASE(scene_table_interpolation_key) {
  auto scene = [](const std::string& interp) {
    return std::string(R"({
      "structure": {"type": "beam", "dim": 2, "length": 20.0, "elements": 10,
                    "E": 2.1e11, "A": 0.1, "I": 0.01, "mass_per_length": 1000.0, "modes": 4},
      "vehicle": {"type": "point_mass", "mass": 4000.0},
      "motion": {"type": "constant_speed", "speed": 25.0},
      "loads": {"gravity": [0.0, -9.81], "gravity_on_structure": false},
      "track": {"irregularity": {"type": "table", "sigma": [-1, 5, 7, 9, 25], "r": [0, 0, 0.002, 0.004, 0.004])") +
           interp + R"(}},
      "integrator": {"steps": 400},
      "time": {"end": "exit"}
    })";
  };
  const Scene lin = parseScene(scene(R"(, "interpolation": "linear")"), "kink.json");
  const RailProfile& p = *lin.model.irregularity->rails[0].vertical;
  BOOST_TEST(p.isLinear());
  // 7 is on a straight stretch (slope 1e-3 on both sides): kinks at 5 and 9 only.
  BOOST_TEST(p.kinks() == std::vector<double>({5.0, 9.0}));
  std::size_t cache = 0;
  BOOST_TEST(p.eval(5.0, cache, Side::kBehind).r_s == 0.0);
  BOOST_TEST(p.eval(5.0, cache, Side::kAhead).r_s == 1e-3, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(p.eval(6.0, cache).r == 1e-3, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(p.eval(8.0, cache).r_ss == 0.0);
  const Scene spl = parseScene(scene(""), "kink.json");
  BOOST_TEST(!spl.model.irregularity->rails[0].vertical->isLinear());
  BOOST_TEST(spl.model.irregularity->rails[0].vertical->kinks().empty());
  try {
    parseScene(scene(R"(, "interpolation": "cubic")"), "kink.json");
    BOOST_FAIL("no error for interpolation \"cubic\"");
  } catch (const std::exception& e) {
    BOOST_TEST_MESSAGE(e.what());
    BOOST_TEST(std::string(e.what()).find("track.irregularity.interpolation") != std::string::npos);
  }
  // A run over the linear table makes its two kinks switch points (velocity updates beyond the
  // element boundaries' 10 + entry and exit).
  const ReducedModel model(lin.model);
  const RunResult res = simulate(model, lin.run);
  BOOST_REQUIRE_MESSAGE(res.ok, res.message);
  const ReducedModel model_spl(spl.model);
  const RunResult res_spl = simulate(model_spl, spl.run);
  BOOST_REQUIRE_MESSAGE(res_spl.ok, res_spl.message);
  BOOST_TEST(res.velocity_updates == res_spl.velocity_updates + 2);
}
