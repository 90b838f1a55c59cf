// Static response at the probes and the dynamic amplification factor:
//  - a single moving force on a simply supported beam against the classical series solution,
//    with and without the structure's self weight, through the `flextrack run` command line
//    (FLEXTRACK_CLI, set by tests/cmake/static_response.cmake) and its summary.json;
//  - the static influence-line envelope of a 4-axle vehicle against a hand computation from
//    the closed-form deflection of a simply supported beam.

#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <thread>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/algorithm/static_response.hpp"
#include "common/cli_run.hpp"


namespace {

constexpr double kPi = 3.14159265358979323846;

// The beam of the moving-force cases: L = 10 m, EI = 2e11 x 1e-4 = 2e7 N m^2,
// rho A = 7800 x 0.01 = 78 kg/m; the force P = 1000 kg x 9.81 m/s^2.
constexpr double kL = 10.0, kEI = 2.0e7, kRhoA = 78.0, kP = 1000.0 * 9.81;

/// The series solution of the undamped simply supported beam under a force P moving at v
/// (Fryba, "Vibration of solids and structures under moving loads", Eq. 1.29): while the force
/// is on the beam (0 <= t <= L/v),
///   w(x, t) = (2 P / (rho A L)) sum_j sin(j pi x / L) / (omega_j^2 - Omega_j^2)
///             (sin Omega_j t - (Omega_j / omega_j) sin omega_j t),
/// omega_j = (j pi / L)^2 sqrt(EI / rho A), Omega_j = j pi v / L. Returns the largest |w(L/2, t)|
/// over the crossing, sampled at 20000 instants (the first mode, the dominant one, has at most
/// a few periods in the crossing: the sampling error is below (2 pi x 4 / 20000)^2 / 8 = 2e-6).
/// 400 terms: the neglected tail is below (2 / pi^4) sum_{j > 400} j^-4 x 48 < 1e-8 of the
/// static value (the dynamic terms decay as fast as the static ones for Omega_j << omega_j).
double seriesMidspanPeak(double v) {
  const double T = kL / v;
  double peak = 0;
  for (int i = 0; i <= 20000; ++i) {
    const double t = T * i / 20000.0;
    double w = 0;
    for (int j = 1; j <= 400; ++j) {
      const double wj = std::pow(j * kPi / kL, 2) * std::sqrt(kEI / kRhoA), Wj = j * kPi * v / kL;
      w += std::sin(j * kPi / 2) / (wj * wj - Wj * Wj) * (std::sin(Wj * t) - Wj / wj * std::sin(wj * t));
    }
    peak = std::max(peak, std::abs(2 * kP / (kRhoA * kL) * w));
  }
  return peak;
}

/// A moving force (P = 1000 kg x g) crossing the beam at v; with or without the self weight.
std::string movingForceScene(double v, bool self_weight) {
  return R"({
  "structure": {"type": "beam", "length": 10.0, "elements": 20, "E": 2.0e11, "A": 0.01,
                "I": 1.0e-4, "rho": 7800.0, "modes": 16},
  "vehicle": {"type": "point_mass", "mass": 1000.0, "inertia": false},
  "motion": {"type": "constant_speed", "speed": )" +
         std::to_string(v) + R"(},
  "loads": {"gravity": [0.0, -9.81], "gravity_on_structure": )" +
         (self_weight ? "true" : "false") + R"(},
  "initial": {"type": "static"},
  "integrator": {"type": "generalized_alpha", "dt": 2e-5},
  "time": {"end": "exit"},
  "output": {"dt": 2e-5, "probes": [{"label": "mid", "rail": 0, "fraction": 0.5}]}
})";
}

/// The summary's DAF at midspan against the series: the speed gives alpha = pi v / (omega_1 L)
/// = 0.5 (omega_1 = (pi / L)^2 sqrt(EI / rho A) = 49.97 rad/s, v = 79.5 m/s), where the
/// DAF of the undamped beam is about 1.7 (Fryba, Table 1.1).
/// Tolerance 2e-3, the sum of: modal truncation (16 kept modes hold the bending modes j <= 13
/// or so; the odd j >= 15 carry at most (2 / pi^4) sum_{odd j >= 15} j^-4 x 48 < 3e-5 of the
/// static value); time integration (generalized alpha, second order, dt omega_1 = 1e-3: a
/// relative phase error ~ (dt omega)^2 / 12, below 1e-6 for the first mode and below 1e-4 for
/// mode 9); the output sampling of the peak (dt = 2e-5, error below (omega_1 dt)^2 / 8); and
/// the frequencies of the 20-element mesh (cubic Hermite elements: relative error in omega_j of
/// order (j / 20)^4 / 700, below 1e-4 for the modes that carry 99.9% of the response).
void checkDaf(bool self_weight) {
  const double omega1 = std::pow(kPi / kL, 2) * std::sqrt(kEI / kRhoA);
  const double v = 0.5 * omega1 * kL / kPi;
  const double w_static = kP * kL * kL * kL / (48 * kEI);
  const double daf_series = seriesMidspanPeak(v) / w_static;
  const cli_run::Result r =
      cli_run::run("static_response_test", self_weight ? "daf_self_weight" : "daf_no_self_weight",
                   movingForceScene(v, self_weight));
  BOOST_REQUIRE_MESSAGE(r.exit_code == 0, "flextrack run failed: " << r.err);
  const double daf = cli_run::info(r.summary, "mid: DAF");
  BOOST_TEST_MESSAGE((self_weight ? "with" : "without") << " self weight: DAF series " << daf_series
                                                        << ", summary " << daf);
  BOOST_TEST(daf == daf_series, boost::test_tools::tolerance(2e-3));
}

}  // namespace

BOOST_AUTO_TEST_CASE(daf_moving_force_without_self_weight) { checkDaf(false); }
BOOST_AUTO_TEST_CASE(daf_moving_force_with_self_weight) { checkDaf(true); }

namespace {

// The 4-axle case: a 30 m simply supported beam (30 elements), EI = 2e11 x 0.05 = 1e10 N m^2,
// a locomotive of two bogies with unequal axle masses; probe at x = 12 m (a node).
constexpr double kL4 = 30.0, kEI4 = 1.0e10, kXp = 12.0, kG = 9.81;
const double kMass4[4] = {22000.0, 22000.0, 16000.0, 16000.0};  // [kg]
const double kOff4[4] = {0.0, -2.5, -10.0, -12.5};               // [m]

/// Static deflection at x of a simply supported beam under P at a (downward positive):
/// P b x (L^2 - b^2 - x^2) / (6 EI L) for x <= a (b = L - a), and the mirror image for x > a.
double pointLoadDeflection(double P, double a, double x) {
  if (a < 0 || a > kL4) return 0;  // off the beam: nothing
  if (x > a) return pointLoadDeflection(P, kL4 - a, kL4 - x);
  const double b = kL4 - a;
  return P * b * x * (kL4 * kL4 - b * b - x * x) / (6 * kEI4 * kL4);
}

double handVehicle(double s) {
  double w = 0;
  for (int k = 0; k < 4; ++k) w += pointLoadDeflection(kMass4[k] * kG, s + kOff4[k], kXp);
  return w;
}

}  // namespace

// The static influence-line envelope of a 4-axle vehicle at a probe against a hand computation:
// the closed-form deflection summed over the axles on the beam, maximised over the vehicle
// position by a scan (1 mm steps over every position with a wheel on the beam) refined by golden
// section. The envelope is not the vehicle centred on the probe (the heavy bogie leads): the
// centred value is printed and checked to be smaller, so the check cannot pass with it.
BOOST_AUTO_TEST_CASE(four_axle_envelope_against_hand_computation) {
  const std::string text = R"({
  "structure": {"type": "beam", "length": 30.0, "elements": 30, "E": 2.0e11, "A": 0.5,
                "I": 0.05, "rho": 7800.0, "modes": 12},
  "vehicle": {"type": "wheels", "masses": [22000, 22000, 16000, 16000],
              "offsets": [0.0, -2.5, -10.0, -12.5]},
  "motion": {"type": "constant_speed", "speed": 20.0},
  "loads": {"gravity": [0.0, -9.81]},
  "integrator": {"type": "generalized_alpha", "dt": 1e-3},
  "time": {"end": "exit"},
  "output": {"probes": [{"label": "p12", "rail": 0, "position": 12.0}]}
})";
  const flextrack::Scene scene = flextrack::parseScene(text, "four_axle.json");
  const flextrack::ReducedModel model(scene.model);
  const flextrack::StaticResponse statics(model, scene.wheel_weights);
  const flextrack::ProbeStatics st = statics.probe(scene.run.probes.at(0));
  BOOST_REQUIRE_MESSAGE(st.available, st.reason);
  // Self weight: q x (L^3 - 2 L x^2 + x^3) / (24 EI), q = rho A g; work-equivalent loads on
  // Hermite elements give it exactly at the nodes (same round-off bound as below).
  BOOST_TEST(st.self_weight_applied);
  const double q = 7800.0 * 0.5 * kG;
  BOOST_TEST(st.self_weight == -q * kXp * (std::pow(kL4, 3) - 2 * kL4 * kXp * kXp + std::pow(kXp, 3)) / (24 * kEI4),
             boost::test_tools::tolerance(1e-6));

  // Hand computation: scan, then golden section on the best bracket.
  double best_s = 0, best = 0;
  for (double s = 0; s <= kL4 + 12.5; s += 1e-3)
    if (handVehicle(s) > best) best = handVehicle(s), best_s = s;
  double lo = best_s - 1e-3, hi = best_s + 1e-3;
  const double r = 0.5 * (std::sqrt(5.0) - 1);
  for (int i = 0; i < 100; ++i) {
    const double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo);
    (handVehicle(x1) > handVehicle(x2) ? hi : lo) = handVehicle(x1) > handVehicle(x2) ? x2 : x1;
  }
  best_s = 0.5 * (lo + hi);
  best = handVehicle(best_s);
  double mean_offset = 0;
  for (double o : kOff4) mean_offset += o / 4;
  const double centred = handVehicle(kXp - mean_offset);
  BOOST_TEST_MESSAGE("4-axle envelope at x = 12 m: library " << st.envelope << " m at s = " << st.envelope_s
                                                             << " m; hand " << -best << " m at s = " << best_s
                                                             << " m; vehicle centred on the probe " << -centred << " m");
  // Gravity is -y: the deflection is negative. Hermite beam elements are exact at the nodes for
  // point loads and the influence line of a nodal probe is a cubic between nodes, so the library
  // is exact up to the round-off of the solve (cond(K) ~ 1e9 x 1e-16): 1e-6 leaves a margin of
  // 1e3. The position of a smooth maximum is determined to sqrt(relative round-off) ~ 1e-4 of
  // the span: 0.01 m.
  BOOST_TEST(st.envelope == -best, boost::test_tools::tolerance(1e-6));
  BOOST_TEST(std::abs(st.envelope_s - best_s) < 0.01);
  BOOST_TEST(best > centred * 1.001);
}

// A StaticStiffness shared by several StaticResponse (the cases of a sweep on one model) is
// factorised once, on first use, and gives each of them the ProbeStatics an own one gives,
// to the bit; four threads using one at once get the same numbers (the solves serialised).
BOOST_AUTO_TEST_CASE(a_shared_static_stiffness_is_factorised_once_and_gives_the_same_statics) {
  const flextrack::Scene scene = flextrack::loadScene(std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/example1.json");
  const flextrack::ReducedModel model(scene.model);
  auto shared = std::make_shared<const flextrack::StaticStiffness>(model);
  const flextrack::StaticResponse own(model, scene.wheel_weights);
  std::vector<flextrack::ProbeStatics> got(4);
  std::vector<std::thread> pool;
  for (int t = 0; t < 4; ++t)
    pool.emplace_back([&, t] {
      const flextrack::StaticResponse one(model, scene.wheel_weights, shared);
      got[t] = one.probe(scene.run.probes.at(0));
    });
  for (std::thread& t : pool) t.join();
  const flextrack::ProbeStatics ref = own.probe(scene.run.probes.at(0));
  BOOST_REQUIRE_MESSAGE(ref.available, ref.reason);
  for (const flextrack::ProbeStatics& g : got) {
    BOOST_TEST(g.available);
    BOOST_TEST(g.self_weight == ref.self_weight);
    BOOST_TEST(g.envelope == ref.envelope);
    BOOST_TEST(g.envelope_s == ref.envelope_s);
    BOOST_TEST(g.reduced == ref.reduced);
    BOOST_TEST(g.self_weight_kept == ref.self_weight_kept);
  }
  BOOST_TEST(shared->factorizations() == 1);
}

// The shared stiffness keeps each probe's statics by probe point and wheel weights: other
// weights on the same model are computed anew (the envelope of a linear structure scales with
// them: twice the weights, twice the envelope at the same s, to the round-off of the doubled
// sum) and equal what an own stiffness gives them, to the bit; another probe point likewise.
BOOST_AUTO_TEST_CASE(shared_statics_are_kept_per_probe_point_and_weights) {
  const flextrack::Scene scene = flextrack::loadScene(std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/example1.json");
  const flextrack::ReducedModel model(scene.model);
  auto shared = std::make_shared<const flextrack::StaticStiffness>(model);
  std::vector<double> twice = scene.wheel_weights;
  for (double& w : twice) w *= 2;
  flextrack::Probe p = scene.run.probes.at(0);
  const flextrack::ProbeStatics a = flextrack::StaticResponse(model, scene.wheel_weights, shared).probe(p);
  const flextrack::ProbeStatics b = flextrack::StaticResponse(model, twice, shared).probe(p);
  const flextrack::ProbeStatics b_own = flextrack::StaticResponse(model, twice).probe(p);
  BOOST_REQUIRE_MESSAGE(a.available && b.available, a.reason << " / " << b.reason);
  BOOST_TEST(b.envelope == b_own.envelope);
  BOOST_TEST(b.envelope_s == b_own.envelope_s);
  BOOST_TEST(b.reduced == b_own.reduced);
  BOOST_TEST(b.envelope == 2 * a.envelope, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(b.envelope_s == a.envelope_s);
  p.position *= 0.5;  // another point: a new influence line
  const flextrack::ProbeStatics c = flextrack::StaticResponse(model, scene.wheel_weights, shared).probe(p);
  const flextrack::ProbeStatics c_own = flextrack::StaticResponse(model, scene.wheel_weights).probe(p);
  BOOST_TEST(c.envelope == c_own.envelope);
  BOOST_TEST(c.envelope != a.envelope);
  BOOST_TEST(shared->factorizations() == 1);
}

namespace {

/// Paper Example 1's beam (l = 20 m, rho l = 20,000 kg, EI = 2.1e9 N m^2, 40 elements) with
/// `modes` transverse modes kept and 2 % modal damping, crossed by one wheel at alpha = 0.02,
/// mu = 0.01 (a quasi-static crossing of a light vehicle), gravity on the beam and the wheel,
/// from the static equilibrium under self weight; every step is an output row.
std::string quasiStaticScene(int modes) {
  return R"({
  "structure": {"type": "beam", "dim": 2, "length": 20.0, "elements": 40, "E": 2.1e11, "A": 0.1,
                "I": 0.01, "mass_per_length": 1000.0, "mass": "consistent", "ends": "pinned-pinned",
                "modes": {"count": )" +
         std::to_string(modes) + R"(, "kind": "transverse"}, "damping": {"modal_ratio": 0.02}},
  "nondimensional": {"alpha": 0.02, "mu": 0.01, "gamma": 0.0},
  "vehicle": {"type": "wheels", "count": 1},
  "rails": [{"along": "beam"}],
  "motion": {"type": "constant_speed", "s0": 0.0},
  "loads": {"gravity": [0.0, -9.81]},
  "initial": {"type": "static"},
  "integrator": {"type": "generalized_alpha", "steps": 4000, "rho_inf": 0.9},
  "time": {"start": 0.0, "end": "exit"},
  "output": {"probes": [{"label": "mid", "rail": 0, "fraction": 0.5}]}
})";
}

}  // namespace

// The DAF with few modes kept is the one with many, less the share of the vehicle's static
// response the few miss. 3 transverse modes of the 20 m beam against 40: the 3-mode run starts
// from (and deflects about) its own truncated self-weight sag, so its DAF must be measured from
// that sag. The full FE sag is 0.625 / mu = 62.5 times the vehicle's static deflection here,
// and the 3 modes miss 2.7e-4 of it (the odd terms j >= 5 of the sag's sine series,
// (4 q l^4 / (pi^5 EI)) sum j^-5 sin(j pi / 2)): 62.5 x 2.7e-4 = 1.7 % of the vehicle's
// deflection, by which the DAF drops when it is measured from the full FE sag.
//
// Check: DAF_3 = (1 - r_3) DAF_40, with r_3 = |reduced - envelope| / |envelope| the summary's
// static share the 3 modes miss of the vehicle's load at the envelope position s = 10 m
// (~2.3e-3: 1 - (1 + 3^-4) 96 / pi^4 for the point load at midspan). What else differs between
// the two runs, with tolerance 1e-3 against the sum:
//  - the largest term: the peak of the crossing is not at s = 10 m but within half a
//    wavelength of the first mode's ripple of it, v T_1 / 2 = 4.55 x 0.176 / 2 = 0.4 m, where
//    the dropped modes (j = 5, 7, 9 carry most of r_3, as j^-4) hold their static share times
//    cos(j pi 0.4 / 20) >= 1 - (9 pi 0.02)^2 / 2: at most 0.16 r_3 = 3.7e-4 less;
//  - the free vibration of the dropped modes (a relative amplitude alpha / j on a static share
//    r_3: < 1e-5);
//  - their part of the centripetal load m v^2 w'' of the sagged beam (v^2 |w''_self| / g
//    ~ 5e-4 at v = 4.55 m/s, of which the dropped modes carry < 1 %: ~5e-6);
//  - r_3 (DAF_40 - 1) ~ 1e-5 between the product and the difference;
//  - the time step, the same 4000 in both runs (the DAFs move by 7e-6 at 16000 steps, alike)
//    and the sampled peak of the flat quasi-static curve, to (pi / 4000)^2 / 2 ~ 3e-7.
// The bias this catches, the sag's truncation taken into the DAF, is 1.7e-2.
BOOST_AUTO_TEST_CASE(daf_with_few_modes_is_measured_from_their_own_self_weight_sag) {
  const cli_run::Result few = cli_run::run("static_response_test", "quasi_static_3_modes", quasiStaticScene(3));
  const cli_run::Result many = cli_run::run("static_response_test", "quasi_static_40_modes", quasiStaticScene(40));
  BOOST_REQUIRE_MESSAGE(few.exit_code == 0, "flextrack run failed: " << few.err);
  BOOST_REQUIRE_MESSAGE(many.exit_code == 0, "flextrack run failed: " << many.err);
  const double daf3 = cli_run::info(few.summary, "mid: DAF"), daf40 = cli_run::info(many.summary, "mid: DAF");
  const double env = cli_run::info(few.summary, "mid: static vehicle envelope [m]");
  const double red3 = cli_run::info(few.summary, "mid: static vehicle envelope, kept modes [m]");
  const double r3 = std::abs(red3 - env) / std::abs(env);
  BOOST_TEST_MESSAGE("quasi-static crossing: DAF with 3 modes " << daf3 << ", with 40 modes " << daf40
                                                                << ", static share the 3 modes miss " << r3);
  BOOST_TEST(std::abs(daf3 - (1 - r3) * daf40) < 1e-3);
  // The adequacy figure of the self weight: 1.7 % with 3 modes (past 1 %: a note and a warning
  // on stderr), next to nothing with 40 (the closed forms: the next test case).
  BOOST_TEST(cli_run::info(few.summary, "mid: self_weight_sag_truncation") > 0.01);
  BOOST_TEST(few.err.find("warning: probe mid: the kept modes' self-weight sag") != std::string::npos, few.err);
  BOOST_TEST(cli_run::info(many.summary, "mid: self_weight_sag_truncation") < 1e-4);
  BOOST_TEST(many.err.find("self-weight sag") == std::string::npos, many.err);
}

// The kept modes' self-weight sag, the DAF's baseline, and its distance from the full FE sag (the
// summary's self_weight_sag_truncation) against the closed forms of the pinned beam of the
// quasi-static scene (q = rho l g / l = 9810 N/m, P = mu rho l g = 1962 N, EI = 2.1e9 N m^2): full
// sag at midspan 5 q l^4 / (384 EI) (Hermite elements with work-equivalent loads are exact at the
// nodes), the sine series of a uniform load on the kept modes j = 1, 2, 3, (4 q l^4 / (pi^5 EI))
// sum over odd j <= 3 of j^-5 sin(j pi / 2) = (4 q l^4 / (pi^5 EI)) (1 - 3^-5), and the vehicle's
// envelope P l^3 / (48 EI) at midspan. Tolerances: the full sag and envelope to the round-off of
// the solve, 1e-6 as in the 4-axle case. The kept sag to 1e-6: the 40-element modes 1 and 3 differ
// from the sines by at most O((j pi / 40)^4 / 720) in omega^2 and shape, 5e-8 and 4e-6, and mode 3
// carries 3^-5 of the sag; x20 margin on 5e-8 (an upper estimate: the run agrees to 1e-10). The
// truncation figure is a difference 62.5 x 2.7e-4 of the sag, so the same absolute error 1e-6 x
// 62.5 of the envelope gives 6.25e-5 absolute on it (4e-3 relative).
BOOST_AUTO_TEST_CASE(kept_modes_self_weight_sag_against_the_truncated_sine_series) {
  constexpr double L = 20.0, EI = 2.1e9, q = 1000.0 * 9.81, P = 0.01 * 20000.0 * 9.81;
  const double full = -5 * q * std::pow(L, 4) / (384 * EI);
  const double kept = -4 * q * std::pow(L, 4) / (std::pow(kPi, 5) * EI) * (1 - std::pow(3.0, -5));
  const double env = -P * L * L * L / (48 * EI);
  for (const int modes : {3, 40}) {
    const flextrack::Scene scene = flextrack::parseScene(quasiStaticScene(modes), "quasi_static.json");
    const flextrack::ReducedModel model(scene.model);
    const flextrack::StaticResponse statics(model, scene.wheel_weights);
    const flextrack::ProbeStatics st = statics.probe(scene.run.probes.at(0));
    BOOST_REQUIRE_MESSAGE(st.available, st.reason);
    BOOST_TEST_MESSAGE(modes << " modes: self-weight sag " << st.self_weight << " m, kept modes "
                             << st.self_weight_kept << " m, envelope " << st.envelope
                             << " m, self_weight_sag_truncation " << st.selfWeightTruncation()
                             << " (closed form with 3 modes " << std::abs(kept - full) / std::abs(env) << ")");
    BOOST_TEST(st.self_weight == full, boost::test_tools::tolerance(1e-6));
    BOOST_TEST(st.envelope == env, boost::test_tools::tolerance(1e-6));
    if (modes == 3) {
      BOOST_TEST(st.self_weight_kept == kept, boost::test_tools::tolerance(1e-6));
      BOOST_TEST(std::abs(st.selfWeightTruncation() - std::abs(kept - full) / std::abs(env)) < 6.25e-5);
    } else {
      // 40 of the 80 bending modes: the odd terms j >= 41 of the series, about 41^-4 / 8 = 4e-8
      // of the sag, 3e-6 of the envelope; 1e-4 leaves x30 for the mesh's upper modes, which are
      // not sines.
      BOOST_TEST(st.selfWeightTruncation() < 1e-4);
    }
  }
}
