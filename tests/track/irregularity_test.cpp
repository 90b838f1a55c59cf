// Tests of the track irregularity (flextrack/track/irregularity.hpp): the profiles
// themselves (spline, harmonics, PSD generator against the spectra's closed-form variance),
// and whole runs: a sprung mass on a rigid rail against the closed-form base-excitation
// transmissibility, the energy balance with the profile, and the terms a run uses.
#include <boost/test/unit_test.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <tuple>
#include <numbers>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include "common/fixtures.hpp"
#include "common/run_columns.hpp"
#include "flextrack/common/errors.hpp"
#include "flextrack/track/irregularity.hpp"
#include "flextrack/scene/scene.hpp"
#include <nlohmann/json.hpp>
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;

namespace {

constexpr double kPi = std::numbers::pi;

// A planar sprung mass: wheel node 0 (mass mw) at (x0, 0) on the rail, body node 1 (mass M)
// at (x0, 1), joined by springs kx (along x) and ky (along y). Held at the wheel, the body has
// the two fixed-interface modes omega = sqrt(k / M).
FeModel sprungMass(double x0, double mw, double M, double kx, double ky) {
  FeModel v;
  v.dim = 2;
  v.name = "vehicle";
  v.nodes = Eigen::MatrixX3d::Zero(2, 3);
  v.nodes.row(0) << x0, 0, 0;
  v.nodes.row(1) << x0, 1, 0;
  v.dof = Eigen::Matrix<int, Eigen::Dynamic, 6>::Constant(2, 6, -1);
  v.dof(0, Ux) = 0;
  v.dof(0, Uy) = 1;
  v.dof(1, Ux) = 2;
  v.dof(1, Uy) = 3;
  std::vector<Eigen::Triplet<double>> m = {{0, 0, mw}, {1, 1, mw}, {2, 2, M}, {3, 3, M}};
  std::vector<Eigen::Triplet<double>> k = {{0, 0, kx}, {2, 2, kx}, {0, 2, -kx}, {2, 0, -kx},
                                           {1, 1, ky}, {3, 3, ky}, {1, 3, -ky}, {3, 1, -ky}};
  v.M.resize(4, 4);
  v.K.resize(4, 4);
  v.M.setFromTriplets(m.begin(), m.end());
  v.K.setFromTriplets(k.begin(), k.end());
  return v;
}

std::shared_ptr<TrackIrregularity> sameOnEveryRail(int rails, std::shared_ptr<const RailProfile> vertical) {
  auto ti = std::make_shared<TrackIrregularity>();
  ti->rails.assign(rails, RailIrregularity{vertical, nullptr});
  return ti;
}

// Amplitude of the component at omega of samples y(t) (least squares on sin, cos and a mean).
double amplitudeAt(const std::vector<double>& t, const std::vector<double>& y, double omega) {
  Eigen::MatrixXd A(t.size(), 3);
  Eigen::VectorXd b(t.size());
  for (size_t i = 0; i < t.size(); ++i) {
    A(i, 0) = std::sin(omega * t[i]);
    A(i, 1) = std::cos(omega * t[i]);
    A(i, 2) = 1;
    b(i) = y[i];
  }
  const Eigen::Vector3d x = A.colPivHouseholderQr().solve(b);
  return std::hypot(x(0), x(1));
}

}  // namespace

// ---- profiles

// The table is GSL's natural cubic spline: through samples of a sine at spacing h it gives
// r, r_s, r_ss with errors O(h^4), O(h^3), O(h^2) away from the ends. With lambda = 2 m and
// h = 0.05 m (k h = 0.157): r to (k h)^4 / 384 ~ 1.6e-6 of the amplitude (the cubic spline's
// interpolation bound 5/384 h^4 |r''''| is 1e-5 a; allowed 2e-5 a), r_s to h^3 k^4 / 24 /
// k ~ 1.6e-4 relative (allowed 5e-4), r_ss to (k h)^2 / 12 = 2e-3 relative (allowed 5e-3).
BOOST_AUTO_TEST_CASE(table_profile_is_a_c2_cubic_spline) {
  const double a = 0.01, lambda = 2.0, k = 2 * kPi / lambda, h = 0.05;
  std::vector<double> x, r;
  for (int i = 0; i <= 400; ++i) {
    x.push_back(-5 + i * h);
    r.push_back(a * std::sin(k * x.back()));
  }
  const RailProfile p = RailProfile::table(x, r);
  BOOST_TEST(p.sigmaMin() == -5.0);
  BOOST_TEST(p.sigmaMax() == x.back());
  std::size_t cache = 0;
  double e0 = 0, e1 = 0, e2 = 0;
  for (double s = 0.0; s < 10.0; s += 0.0137) {  // interior: 5 m from the natural ends
    const ProfileValue v = p.eval(s, cache);
    e0 = std::max(e0, std::abs(v.r - a * std::sin(k * s)));
    e1 = std::max(e1, std::abs(v.r_s - a * k * std::cos(k * s)));
    e2 = std::max(e2, std::abs(v.r_ss + a * k * k * std::sin(k * s)));
  }
  BOOST_TEST_MESSAGE("spline errors: r " << e0 / a << ", r_s " << e1 / (a * k) << ", r_ss " << e2 / (a * k * k));
  BOOST_TEST(e0 < 2e-5 * a);
  BOOST_TEST(e1 < 5e-4 * a * k);
  BOOST_TEST(e2 < 5e-3 * a * k * k);
  // The cache is only a hint: a lookup far from the last one gives the same value.
  std::size_t far = 399;
  BOOST_TEST(p.eval(1.234, far).r == p.eval(1.234).r);
  BOOST_CHECK_THROW(p.eval(15.5), std::out_of_range);
}

BOOST_AUTO_TEST_CASE(bad_profiles_are_refused_with_the_index_and_value) {
  auto message = [](auto f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string m1 = message([] { RailProfile::table({0, 1, 1, 2}, {0, 0, 0, 0}); });
  BOOST_TEST(m1.find("sigma[2]: found 1 after 1, expected strictly increasing") != std::string::npos, m1);
  const std::string m2 = message([] { RailProfile::harmonics({{0.01, -2.0, 0}}); });
  BOOST_TEST(m2.find("components[0].wavelength: found -2, expected a wavelength > 0") != std::string::npos, m2);
  const std::string m3 = message([] { RailProfile::table({0, 1}, {0, 0}); });
  BOOST_TEST(m3.find("expected at least 3") != std::string::npos, m3);
}

// Harmonics are evaluated exactly: r = a sin(k sigma + phi), r_s = a k cos, r_ss = -a k^2 sin.
BOOST_AUTO_TEST_CASE(harmonic_profile_and_its_derivatives) {
  const RailProfile p = RailProfile::harmonics({{0.002, 4.0, 0.3}, {0.001, 1.5, -1.0}});
  const double s = 2.7;
  double r = 0, rs = 0, rss = 0;
  for (auto [a, l, ph] : {std::tuple{0.002, 4.0, 0.3}, std::tuple{0.001, 1.5, -1.0}}) {
    const double k = 2 * kPi / l;
    r += a * std::sin(k * s + ph);
    rs += a * k * std::cos(k * s + ph);
    rss -= a * k * k * std::sin(k * s + ph);
  }
  const ProfileValue v = p.eval(s);
  BOOST_TEST(v.r == r, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(v.r_s == rs, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(v.r_ss == rss, boost::test_tools::tolerance(1e-14));
}

// The random profile against the spectrum's formula. The generator puts on n_k = k / L_p
// harmonics whose A_k^2 / 2 is the integral of G over the harmonic's cell (the band's
// [n_lo, n_hi] split at the midpoints between harmonics); over one period L_p they are
// orthogonal, so the mean square of the samples is the integral of G over the band, which
// psdBandVariance gives in closed form, and per band of whole cells (octaves) the periodogram
// computed here by a direct DFT of the samples is that band's integral. Both to round-off
// (the sums of ~1e4 squares, the DFT's ~1e-13); allowed 3e-3, the bound that the midpoint
// rule (G(n_k) dn per harmonic) would meet at the low end (its error there is about
// dn^2 / 24 G''/G = 2.5e-3 for ISO 8608, G ~ n^-2, with dn <= n_min / 10). The band asked for
// is tested on its own, against an independent quadrature, below.
BOOST_AUTO_TEST_CASE(psd_profile_has_the_variance_and_spectrum_of_the_formula) {
  for (SpectrumKind kind : {SpectrumKind::Iso8608, SpectrumKind::GermanLow, SpectrumKind::GermanHigh}) {
    PsdSpec spec;
    spec.kind = kind;
    spec.iso_class = 2;  // C
    spec.wavelength_min = 2.0;
    spec.wavelength_max = 50.0;
    spec.seed = 42;
    spec.sigma_start = -10;
    spec.length = 300;
    const GeneratedProfile g = generatePsdProfile(spec);
    BOOST_TEST(g.period >= 500.0);  // 10 longest wavelengths
    const double lo = 1 / spec.wavelength_max, hi = 1 / spec.wavelength_min;
    const double var_formula = psdBandVariance(spec, lo, hi);
    double ms = 0;
    for (double y : g.samples) ms += y * y;
    ms /= static_cast<double>(g.samples.size());
    BOOST_TEST_MESSAGE("spectrum " << static_cast<int>(kind) << ": sample variance " << ms << " m^2, formula "
                                   << var_formula << " m^2, ratio " << ms / var_formula);
    BOOST_TEST(std::abs(ms / var_formula - 1) < 3e-3);
    // Octave bands from n_min: the periodogram |X_k|^2 (one-sided, per dn) summed over the band.
    const std::size_t N = g.samples.size();
    for (double b_lo = 1 / spec.wavelength_max; b_lo * 2 <= 1 / spec.wavelength_min; b_lo *= 2) {
      const int k0 = static_cast<int>(std::ceil(b_lo / g.dn)), k1 = static_cast<int>(std::floor(2 * b_lo / g.dn)) - 1;
      double power = 0;
      for (int k = k0; k <= k1; ++k) {
        double re = 0, im = 0;
        for (std::size_t j = 0; j < N; j += 1) {
          const double ph = 2 * kPi * static_cast<double>(k) * static_cast<double>(j) / static_cast<double>(N);
          re += g.samples[j] * std::cos(ph);
          im -= g.samples[j] * std::sin(ph);
        }
        const double amp = 2 * std::hypot(re, im) / static_cast<double>(N);  // A_k
        power += amp * amp / 2;
      }
      const double band = psdBandVariance(spec, std::max(lo, (k0 - 0.5) * g.dn), std::min(hi, (k1 + 0.5) * g.dn));
      BOOST_TEST(std::abs(power / band - 1) < 3e-3, "band from " << b_lo << " cycles/m: " << power << " vs " << band);
    }
    // The spline between the samples keeps the variance: mean square at off-grid points.
    double ms_off = 0;
    const int M = 20000;
    std::size_t cache = 0;
    for (int i = 0; i < M; ++i) {
      const double s = spec.sigma_start + (i + 0.37) * g.period / M;
      const double r = g.profile.eval(s, cache).r;
      ms_off += r * r;
    }
    ms_off /= M;
    // Spline error at the shortest wavelength (h <= lambda_min / 32): (k h)^4 / 384 ~ 4e-6 of
    // its amplitude; the off-grid mean square is a different quadrature of the same periodic
    // function (20000 points, 400 per shortest wavelength): exact for these trigonometric
    // polynomials but for that error. Allowed 1e-4.
    BOOST_TEST(std::abs(ms_off / ms - 1) < 1e-4);
  }
}

// The variance of a random profile is that of the band asked for, [1/wavelength_max,
// 1/wavelength_min], not of a band widened by half a frequency step at each end (the harmonics
// at the band's edges carry only the half of their frequency cell inside the band). Checked at
// the default period (10 wavelength_max), where both edges fall on harmonics, against an
// independent quadrature: GSL's adaptive QAGS of the spectrum written out here from
// docs/theory.md ("Track irregularity"), not the library's psdValue or psdBandVariance.
// The mean square of the samples over one period is sum A_k^2 / 2 exactly (the harmonics are
// orthogonal on the sampling grid, k_max < n / 2), up to round-off: n ~ 2^13 squares summed and
// one FFT, ~1e-13 relative. QAGS is asked for 1e-11 relative. Allowed 1e-9: a cell-width error
// at the edges (the widened band) is 5e-2 to 8e-2 here, and the midpoint rule's interior error
// would be 1e-3 (see above).
namespace {
double testSpectrum(SpectrumKind kind, double n) {
  if (kind == SpectrumKind::Iso8608) return 64e-6 * (0.1 / n) * (0.1 / n);  // class B: 4 x 16e-6 m^3
  const double A = kind == SpectrumKind::GermanHigh ? 1.080e-6 : 4.032e-7, Wc = 0.8246, Wr = 0.0206;
  const double W = 2 * kPi * n;
  return 2 * kPi * A * Wc * Wc / ((W * W + Wr * Wr) * (W * W + Wc * Wc));  // G(n) = 2 pi S(2 pi n)
}
}  // namespace

BOOST_AUTO_TEST_CASE(psd_profile_has_the_variance_of_the_band_asked_for) {
  struct Case {
    SpectrumKind kind;
    double lambda_min, lambda_max;
  };
  gsl_integration_workspace* work = gsl_integration_workspace_alloc(1000);
  for (const Case& c : {Case{SpectrumKind::GermanHigh, 1, 20}, Case{SpectrumKind::GermanLow, 2, 20},
                        Case{SpectrumKind::Iso8608, 1, 20}, Case{SpectrumKind::GermanHigh, 1, 80}}) {
    PsdSpec spec;
    spec.kind = c.kind;
    spec.iso_class = 1;  // B
    spec.wavelength_min = c.lambda_min;
    spec.wavelength_max = c.lambda_max;
    spec.seed = 3;
    spec.length = 10 * c.lambda_max;  // the default period: both band edges on harmonics
    const GeneratedProfile g = generatePsdProfile(spec);
    double ms = 0;
    for (double y : g.samples) ms += y * y;
    ms /= static_cast<double>(g.samples.size());
    gsl_function f;
    SpectrumKind kind = c.kind;
    f.function = [](double n, void* k) { return testSpectrum(*static_cast<SpectrumKind*>(k), n); };
    f.params = &kind;
    double var = 0, err = 0;
    const int status = gsl_integration_qags(&f, 1 / c.lambda_max, 1 / c.lambda_min, 0.0, 1e-11, 1000, work, &var, &err);
    BOOST_REQUIRE(status == GSL_SUCCESS);
    BOOST_TEST_MESSAGE("spectrum " << static_cast<int>(c.kind) << " " << c.lambda_min << " .. " << c.lambda_max
                                   << " m, period " << g.period << " m: mean square / band integral = " << ms / var);
    BOOST_TEST(std::abs(ms / var - 1) < 1e-9, "mean square " << ms << " m^2, integral of G over the band " << var
                                                                << " m^2, ratio " << ms / var);
  }
  gsl_integration_workspace_free(work);
}

BOOST_AUTO_TEST_CASE(psd_profile_is_repeatable_by_its_seed) {
  PsdSpec spec;
  spec.wavelength_min = 1.0;
  spec.wavelength_max = 20.0;
  spec.length = 100;
  spec.seed = 7;
  const GeneratedProfile a = generatePsdProfile(spec), b = generatePsdProfile(spec);
  BOOST_TEST(a.samples == b.samples);
  spec.seed = 8;
  const GeneratedProfile c = generatePsdProfile(spec);
  BOOST_TEST(a.samples != c.samples);
  // The profile is periodic (period L_p >= 10 wavelength_max = 200 m here) and defined for
  // every sigma: one period on, the same value (to the round-off of wrapping sigma, r' x 1e-13).
  BOOST_TEST(a.period >= 200.0);
  for (double x : {-37.1, 3.3, 150.0})
    BOOST_TEST(std::abs(a.profile.eval(x).r - a.profile.eval(x + a.period).r) < 1e-12);
  // ISO 8608 class A: G_d(n0) = 16e-6 m^3, classes x4 each.
  BOOST_TEST(iso8608ClassG0(0) == 16e-6, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(iso8608ClassG0(7) == 262144e-6, boost::test_tools::tolerance(1e-15));
  spec.wavelength_max = 0.5;
  BOOST_CHECK_THROW(generatePsdProfile(spec), std::invalid_argument);
}

// ---- runs

// A sprung mass rolls at constant speed v on the rigid approach track (G = 0: a rigid rail)
// over a harmonic profile r = a sin(2 pi sigma / lambda). Its wheel follows y_b = r(v t);
// the body (mass M on spring k and the modal damping of Eq. 28, which for the one vertical
// fixed-interface mode is a dashpot c = 2 zeta sqrt(k M) between body and wheel) is the
// classical base-excited oscillator. In steady state its absolute displacement has the
// amplitude a T(omega), omega = 2 pi v / lambda,
//   T = sqrt((k^2 + (c omega)^2) / ((k - M omega^2)^2 + (c omega)^2))
// (e.g. Thomson & Dahl, Theory of Vibration with Applications, Sec. 3.5). flextrack gets it
// only through the profile terms (s'^2 K~_gamma p_ss on the eta_2 row). Tolerance: with
// zeta = 0.2 and omega_n = 2 pi rad/s the transient has decayed by exp(-zeta omega_n 10 s) =
// 3.5e-6 when the fit starts; what remains is generalized alpha's second-order error, about
// 0.6 (omega dt)^2 as measured (9.3e-5 at omega = 2 omega_n, dt = 1e-3 s; 8e-6 at omega_n,
// 1e-7 at omega_n / 2). Allowed 2e-4 at dt = 1e-3 s, and the error must fall at second order:
// by more than 3 (4 expected) at dt / 2.
BOOST_AUTO_TEST_CASE(sprung_mass_on_a_rigid_rail_follows_the_base_excitation_transmissibility) {
  const double M = 1000, mw = 50, k = M * std::pow(2 * kPi, 2), zeta = 0.2, a = 0.005, lambda = 1.0;
  const double c = 2 * zeta * std::sqrt(k * M);
  auto relativeError = [&](double ratio, double dt) {
    const double omega = ratio * 2 * kPi, v = omega * lambda / (2 * kPi);
    ModelSpec spec;
    spec.structure = testBeam2d(4);
    spec.structure_modes = 4;
    spec.vehicle = sprungMass(0.0, mw, M, k, k);
    spec.vehicle_modes = 2;
    spec.vehicle_damping.kind = DampingSpec::Kind::Modal;
    spec.vehicle_damping.ratio = zeta;
    spec.wheels = {Wheel{0, 0}};
    const double t_end = 14.0;
    // The whole run on the approach track: the wheel starts v t_end + 1 m before the rail.
    spec.rails = {wholeBeamRail(spec.structure, v * t_end + 2, 1)};
    spec.irregularity = sameOnEveryRail(1, std::make_shared<RailProfile>(RailProfile::harmonics({{a, lambda, 0.0}})));
    const ReducedModel model(spec);
    RunSpec run;
    run.motion = makeConstantSpeed(-(v * t_end + 1), v);
    run.integrator.dt = dt;
    run.t_end = t_end;
    run.output_dt = 0.01;
    run.probes = {Probe{Probe::Kind::VehicleDof, 1, Uy, 0, 0, "body"}};
    const RunResult res = simulate(model, run);
    BOOST_REQUIRE_MESSAGE(res.ok, res.message);
    const int cb = column(res, "body"), cr = column(res, "r_w0"), con = column(res, "on_w0");
    std::vector<double> t, y, rw;
    for (const Eigen::VectorXd& row : res.rows) {
      BOOST_REQUIRE(row(con) == 0.0);  // never on the structure
      if (row(0) < 10.0) continue;
      t.push_back(row(0));
      y.push_back(row(cb));
      rw.push_back(row(cr));
    }
    const double T = std::sqrt((k * k + std::pow(c * omega, 2)) / (std::pow(k - M * omega * omega, 2) + std::pow(c * omega, 2)));
    const double A = amplitudeAt(t, y, omega);
    BOOST_TEST_MESSAGE("omega/omega_n = " << ratio << ", dt = " << dt << " s: amplitude " << A
                                          << " m, closed form a T = " << a * T << " m, relative error " << A / (a * T) - 1);
    // The profile column is the profile under the wheel: amplitude a at omega, exactly.
    BOOST_TEST(amplitudeAt(t, rw, omega) == a, boost::test_tools::tolerance(1e-9));
    // The terms the run used name the profile's.
    const std::vector<std::string> names = res.terms.names();
    BOOST_TEST((std::find(names.begin(), names.end(), "s'^2K~_gamma p_ss") != names.end()));
    return A / (a * T) - 1;
  };
  for (double ratio : {0.5, 1.0, 2.0}) BOOST_TEST(std::abs(relativeError(ratio, 1e-3)) < 2e-4);
  const double e1 = relativeError(2.0, 1e-3), e2 = relativeError(2.0, 5e-4);
  BOOST_TEST(std::abs(e1 / e2) > 3.0);
}

// ---- scenes

namespace {

// A mass on a pinned beam over a harmonic rail profile (the reference model's scene, shorter).
nlohmann::json profileScene() {
  return nlohmann::json::parse(R"({
    "structure": {"type": "beam", "dim": 2, "length": 20.0, "elements": 20,
                  "E": 2.1e11, "A": 0.1, "I": 0.01, "mass_per_length": 1000.0, "modes": 8,
                  "damping": {"modal_ratio": 0.01}},
    "vehicle": {"type": "point_mass", "mass": 4000.0},
    "motion": {"type": "constant_speed", "speed": 25.0},
    "loads": {"gravity": [0.0, -9.81], "gravity_on_structure": false},
    "track": {"irregularity": {"type": "harmonics", "components": [{"amplitude": 0.002, "wavelength": 5.0}]}},
    "integrator": {"steps": 2000},
    "time": {"end": "exit"},
    "output": {"samples": 200, "probes": [{"label": "midspan", "rail": 0, "fraction": 0.5}]}
  })");
}

std::string sceneError(const nlohmann::json& j) {
  try {
    parseScene(j.dump(), "irr.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

// The energy balance dE/dt = P_drive + ... holds exactly for the reduced model with the drive
// power -s' F_c . (G_s q_1b + p_s), p_s = e + r_s (docs/theory.md): it checks the profile's
// terms against the energy, which the K~ terms do not enter. The residual falls at second order
// in the step (measured 4.4e-5 -> 1.1e-5 at half the step); integrated without s'^2 K~_gamma
// p_ss (RunSpec::terms) the wheel does not follow the profile's curvature and the residual is
// of the order of the energy the profile feeds in (> 1e-2; measured 6.4e-2).
BOOST_AUTO_TEST_CASE(energy_balance_closes_with_the_profile_and_fails_without_its_term) {
  const Scene s = parseScene(profileScene().dump(), "irr.json");
  const ReducedModel model(s.model);
  RunSpec run = s.run;
  const RunResult a = simulate(model, run);
  run.integrator.dt /= 2;
  const RunResult b = simulate(model, run);
  BOOST_REQUIRE(a.ok && b.ok);
  BOOST_TEST_MESSAGE("energy residual " << a.energy_balance_max << " at dt, " << b.energy_balance_max << " at dt/2");
  BOOST_TEST(a.energy_balance_max < 1e-3);
  BOOST_TEST(a.energy_balance_max / b.energy_balance_max > 3.0);
  TermSet dropped = termsForRun(model, *s.run.motion, s.run.t_start, s.run.t_end);
  BOOST_TEST(dropped.k_gamma_tilde);
  dropped.k_gamma_tilde = false;
  run = s.run;
  run.terms = dropped;
  const RunResult c = simulate(model, run);
  BOOST_TEST_MESSAGE("without s'^2 K~_gamma p_ss: " << c.energy_balance_max);
  BOOST_TEST(c.energy_balance_max > 1e-2);
}

// A table sampled from the same harmonic (every 0.05 m: the spline's r_ss error is
// (k h)^2 / 12 = 1.3e-3 of the curvature) gives the same crossing to that order: midspan
// deflection within 3e-3 of its peak (the profile's share of the response is a fraction of it).
BOOST_AUTO_TEST_CASE(table_profile_run_equals_the_harmonic_run) {
  nlohmann::json j = profileScene();
  const RunResult h = simulate(ReducedModel(parseScene(j.dump(), "irr.json").model), parseScene(j.dump(), "irr.json").run);
  nlohmann::json sig = nlohmann::json::array(), r = nlohmann::json::array();
  for (int i = 0; i <= 480; ++i) {
    const double x = -2 + 0.05 * i;
    sig.push_back(x);
    r.push_back(0.002 * std::sin(2 * kPi * x / 5.0));
  }
  j["track"]["irregularity"] = {{"type", "table"}, {"sigma", sig}, {"r", r}};
  const Scene st = parseScene(j.dump(), "irr.json");
  const RunResult t = simulate(ReducedModel(st.model), st.run);
  BOOST_REQUIRE(h.ok && t.ok);
  const int c = column(h, "midspan");
  double peak = 0, diff = 0;
  for (size_t i = 0; i < h.rows.size(); ++i) {
    peak = std::max(peak, std::abs(h.rows[i](c)));
    diff = std::max(diff, std::abs(h.rows[i](c) - t.rows[i](c)));
  }
  BOOST_TEST_MESSAGE("table vs harmonics: max midspan difference " << diff << " m of " << peak << " m");
  BOOST_TEST(diff < 3e-3 * peak);
}

BOOST_AUTO_TEST_CASE(bad_irregularity_keys_name_the_file_key_and_value) {
  nlohmann::json j = profileScene();
  j["track"]["irregularity"] = {{"type", "table"}, {"sigma", {0.0, 5.0, 4.0, 30.0}}, {"r", {0, 0, 0, 0}}};
  std::string m = sceneError(j);
  BOOST_TEST(m.find("irr.json:track.irregularity.sigma[2]: found 4.0, expected a rail coordinate greater than the previous one") != std::string::npos, m);
  j["track"]["irregularity"] = {{"type", "harmonics"}, {"components", {{{"amplitude", 0.001}, {"wavelength", -3.0}}}}};
  m = sceneError(j);
  BOOST_TEST(m.find("irr.json:track.irregularity.components[0].wavelength: found -3.0, expected a number > 0") != std::string::npos, m);
  j["track"]["irregularity"] = {{"type", "psd"}, {"spectrum", "iso8608"}, {"class", "K"}, {"seed", 3}};
  m = sceneError(j);
  BOOST_TEST(m.find("irr.json:track.irregularity.class: found \"K\"") != std::string::npos, m);
  j["track"]["irregularity"] = {{"type", "psd"}, {"spectrum", "german_mid"}};
  m = sceneError(j);
  BOOST_TEST(m.find("irr.json:track.irregularity.spectrum: found \"german_mid\"") != std::string::npos, m);
  // The run covers sigma = 0 .. 20 m (and a step past it): a table over 0 .. 10 m is too short.
  j["track"]["irregularity"] = {{"type", "table"}, {"sigma", {0.0, 5.0, 10.0}}, {"r", {0, 0.001, 0}}};
  m = sceneError(j);
  BOOST_TEST(m.find("irr.json:track.irregularity.sigma: the table covers sigma = 0 .. 10 m, but the wheels on this rail run over sigma = 0 .. 20") != std::string::npos, m);
  BOOST_TEST(m.find("the profile is shorter than the run") != std::string::npos, m);
  j["track"]["irregularity"] = {{"lateral", {{"type", "harmonics"}, {"components", {{{"amplitude", 0.001}, {"wavelength", 3.0}}}}}}};
  m = sceneError(j);
  BOOST_TEST(m.find("irr.json:track.irregularity.lateral: a planar (dim 2) model has no lateral direction") != std::string::npos, m);
  j["track"] = {{"irregularty", nlohmann::json::object()}};
  m = sceneError(j);
  BOOST_TEST(m.find("did you mean \"irregularity\"") != std::string::npos, m);
}

// The 3D transporter (flexible frame vehicle on four wheels: statically indeterminate on its
// rails, Kcc != 0; Rayleigh vehicle damping: Dcc != 0; trapezoidal motion: s'' != 0) over
// different profiles on its two rails (a German high-disturbance random profile and a lateral
// harmonic on rail 0, a harmonic on rail 1): every profile term of Eq. (62) is on, the energy
// balance closes (it falls with the step) and dropping any one of K~0 r, s' K~_alpha r_s,
// s'^2 K~_gamma p_ss breaks it by more than 30 times (measured: 8.6e-6, 2.3e-6 at dt/2; without
// them 8.7e-3, 9.2e-3, 2.1e-3).
BOOST_AUTO_TEST_CASE(spatial_transporter_uses_every_profile_term_and_the_energy_closes) {
  std::ifstream in(std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/transporter3d.json");
  nlohmann::json j = nlohmann::json::parse(in);
  j["time"]["end"] = 12.0;
  j["vehicle"]["damping"] = {{"rayleigh", {0.5, 1e-4}}};
  j["track"] = nlohmann::json::parse(R"({"irregularity": {"rails": [
      {"vertical": {"type": "psd", "spectrum": "german_high", "wavelength_min": 0.3, "wavelength_max": 10.0, "seed": 1},
       "lateral": {"type": "harmonics", "components": [{"amplitude": 0.001, "wavelength": 0.7}]}},
      {"vertical": {"type": "harmonics", "components": [{"amplitude": 0.002, "wavelength": 0.5, "phase": 1.0}]}}]}})");
  const Scene s = parseScene(j.dump(), std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/tr3d.json");
  const ReducedModel model(s.model);
  const RunResult a = simulate(model, s.run);
  BOOST_REQUIRE_MESSAGE(a.ok, a.message);
  const std::vector<std::string> names = a.terms.names();
  for (const char* t : {"K~0 r", "s'K~_alpha r_s", "s''K~_beta p_s", "s'^2K~_gamma p_ss"})
    BOOST_TEST((std::find(names.begin(), names.end(), t) != names.end()), t);
  for (const char* c : {"r_w3 [m]", "r_lat_w0 [m]"}) BOOST_TEST((std::find(a.columns.begin(), a.columns.end(), c) != a.columns.end()), c);
  RunSpec half = s.run;
  half.integrator.dt /= 2;
  const RunResult b = simulate(model, half);
  BOOST_TEST_MESSAGE("transporter with profiles: energy residual " << a.energy_balance_max << " at dt, "
                                                                   << b.energy_balance_max << " at dt/2");
  BOOST_TEST(a.energy_balance_max < 1e-4);
  BOOST_TEST(a.energy_balance_max / b.energy_balance_max > 2.0);
  for (int drop = 0; drop < 3; ++drop) {
    TermSet t = a.terms;
    (drop == 0 ? t.k0_tilde_r : drop == 1 ? t.k_alpha_tilde : t.k_gamma_tilde) = false;
    RunSpec r = s.run;
    r.terms = t;
    const RunResult c = simulate(model, r);
    BOOST_TEST_MESSAGE("without term " << drop << ": energy residual " << c.energy_balance_max);
    BOOST_TEST(c.energy_balance_max > 30 * a.energy_balance_max, "dropped term " << drop);
  }
}

// A profile alone (no gravity, no loads) excites the vehicle: no "nothing loads the
// structure" warning, and the run is not identically zero.
BOOST_AUTO_TEST_CASE(a_profile_alone_is_an_excitation) {
  nlohmann::json j = profileScene();
  j.erase("loads");
  const Scene s = parseScene(j.dump(), "irr.json");
  for (const std::string& n : s.notes) BOOST_TEST(n.find("nothing loads the structure") == std::string::npos, n);
  const RunResult r = simulate(ReducedModel(s.model), s.run);
  BOOST_REQUIRE(r.ok);
  const int c = column(r, "midspan");
  double peak = 0;
  for (const Eigen::VectorXd& row : r.rows) peak = std::max(peak, std::abs(row(c)));
  BOOST_TEST(peak > 1e-4);
  j.erase("track");
  bool warned = false;
  for (const std::string& n : parseScene(j.dump(), "irr.json").notes) warned = warned || n.find("nothing loads the structure") == 0;
  BOOST_TEST(warned);
}
