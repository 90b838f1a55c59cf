#include "flextrack/track/irregularity.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fft_halfcomplex.h>
#include <gsl/gsl_interp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include "common/text_detail.hpp"

namespace flextrack {

namespace {

using detail::num;
constexpr double kTwoPi = 2 * std::numbers::pi;

}  // namespace

struct RailProfile::Spline {
  gsl_interp* interp = nullptr;
  ~Spline() { gsl_interp_free(interp); }
};

RailProfile RailProfile::table(const std::vector<double>& sigma, const std::vector<double>& r,
                               TableInterpolation interpolation) {
  if (sigma.size() != r.size())
    throw std::invalid_argument("r: found " + std::to_string(r.size()) + " values, expected " +
                                std::to_string(sigma.size()) + " (one per sigma)");
  if (sigma.size() < 3)
    throw std::invalid_argument("sigma: found " + std::to_string(sigma.size()) +
                                " points, expected at least 3 for a cubic spline");
  for (std::size_t i = 0; i < sigma.size(); ++i) {
    if (!std::isfinite(sigma[i])) throw std::invalid_argument("sigma[" + std::to_string(i) + "]: found a non-finite value");
    if (!std::isfinite(r[i])) throw std::invalid_argument("r[" + std::to_string(i) + "]: found a non-finite value");
    if (i > 0 && !(sigma[i] > sigma[i - 1]))
      throw std::invalid_argument("sigma[" + std::to_string(i) + "]: found " + num(sigma[i], 10) +
                                  " after " + num(sigma[i - 1], 10) + ", expected strictly increasing rail coordinates");
  }
  RailProfile p;
  p.x_ = sigma;
  p.y_ = r;
  p.lo_ = p.x_.front();
  p.hi_ = p.x_.back();
  if (interpolation == TableInterpolation::Linear) {
    p.linear_ = true;
    // A kink is a point where the slopes on either side differ by more than 1e-9 of the
    // table's largest slope: finer differences are the round-off of a straight stretch
    // tabulated point by point (its slopes agree to ~1e-13), and a real kink that small changes
    // the wheel's velocity by 1e-9 of its largest profile velocity, left to the integrator.
    double slope_max = 0;
    for (std::size_t i = 1; i < sigma.size(); ++i)
      slope_max = std::max(slope_max, std::abs((r[i] - r[i - 1]) / (sigma[i] - sigma[i - 1])));
    for (std::size_t i = 1; i + 1 < sigma.size(); ++i) {
      const double before = (r[i] - r[i - 1]) / (sigma[i] - sigma[i - 1]);
      const double ahead = (r[i + 1] - r[i]) / (sigma[i + 1] - sigma[i]);
      if (std::abs(ahead - before) > 1e-9 * slope_max) p.kinks_.push_back(sigma[i]);
    }
    return p;
  }
  auto s = std::make_shared<Spline>();
  s->interp = gsl_interp_alloc(gsl_interp_cspline, p.x_.size());
  if (!s->interp) throw std::runtime_error("RailProfile: gsl_interp_alloc failed");
  const int status = gsl_interp_init(s->interp, p.x_.data(), p.y_.data(), p.x_.size());
  if (status != GSL_SUCCESS) throw std::invalid_argument(std::string("RailProfile: gsl_interp_init: ") + gsl_strerror(status));
  p.spline_ = s;
  return p;
}

RailProfile RailProfile::periodicSamples(double sigma0, double h, const std::vector<double>& r) {
  if (!(h > 0) || !std::isfinite(h) || !std::isfinite(sigma0) || r.size() < 3)
    throw std::invalid_argument("RailProfile::periodicSamples: needs h > 0, a finite start and at least 3 samples");
  RailProfile p;
  const std::size_t n = r.size();
  p.x_.resize(n + 1);
  p.y_.resize(n + 1);
  for (std::size_t j = 0; j <= n; ++j) {
    p.x_[j] = sigma0 + static_cast<double>(j) * h;
    p.y_[j] = r[j % n];  // the last point repeats the first: the period closes exactly
  }
  auto s = std::make_shared<Spline>();
  s->interp = gsl_interp_alloc(gsl_interp_cspline_periodic, n + 1);
  if (!s->interp) throw std::runtime_error("RailProfile: gsl_interp_alloc failed");
  const int status = gsl_interp_init(s->interp, p.x_.data(), p.y_.data(), n + 1);
  if (status != GSL_SUCCESS) throw std::invalid_argument(std::string("RailProfile: gsl_interp_init: ") + gsl_strerror(status));
  p.spline_ = s;
  // Periodic: defined for every sigma (a spline with an infinite range is the periodic one).
  p.lo_ = -std::numeric_limits<double>::infinity();
  p.hi_ = std::numeric_limits<double>::infinity();
  return p;
}

RailProfile RailProfile::harmonics(std::vector<Harmonic> h) {
  if (h.empty()) throw std::invalid_argument("components: found none, expected at least one harmonic");
  for (std::size_t j = 0; j < h.size(); ++j) {
    const std::string w = "components[" + std::to_string(j) + "]";
    if (!(h[j].wavelength > 0) || !std::isfinite(h[j].wavelength))
      throw std::invalid_argument(w + ".wavelength: found " + num(h[j].wavelength, 10) + ", expected a wavelength > 0 [m]");
    if (!std::isfinite(h[j].amplitude)) throw std::invalid_argument(w + ".amplitude: found a non-finite value");
    if (!std::isfinite(h[j].phase)) throw std::invalid_argument(w + ".phase: found a non-finite value");
  }
  RailProfile p;
  p.h_ = std::move(h);
  p.lo_ = -std::numeric_limits<double>::infinity();
  p.hi_ = std::numeric_limits<double>::infinity();
  return p;
}

ProfileValue RailProfile::eval(double sigma, std::size_t& cache, Side side) const {
  ProfileValue v;
  if (linear_) {
    if (!(sigma >= lo_ - 1e-12 * (1 + std::abs(lo_)) && sigma <= hi_ + 1e-12 * (1 + std::abs(hi_))))
      throw std::out_of_range("track irregularity: sigma = " + num(sigma, 10) + " m is outside the profile (" + num(lo_, 10) +
                              " .. " + num(hi_, 10) + " m)");
    gsl_interp_accel acc{cache, 0, 0};
    std::size_t i = gsl_interp_accel_find(&acc, x_.data(), x_.size(), sigma);  // x_i <= sigma < x_{i+1}
    if (i + 1 >= x_.size()) i = x_.size() - 2;
    // At a point (to the resolution of a switch point's position) the interval on `side`.
    if (side == Side::kBehind && i > 0 && std::abs(sigma - x_[i]) <= 1e-12 * (1 + std::abs(x_[i]))) --i;
    if (side == Side::kAhead && i + 2 < x_.size() && std::abs(sigma - x_[i + 1]) <= 1e-12 * (1 + std::abs(x_[i + 1]))) ++i;
    cache = acc.cache;
    v.r_s = (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]);
    v.r = y_[i] + v.r_s * (sigma - x_[i]);
    return v;
  }
  if (!spline_) {
    for (const Harmonic& h : h_) {
      const double k = kTwoPi / h.wavelength;
      const double a = k * sigma + h.phase;
      const double sn = std::sin(a), cs = std::cos(a);
      v.r += h.amplitude * sn;
      v.r_s += h.amplitude * k * cs;
      v.r_ss -= h.amplitude * k * k * sn;
    }
    return v;
  }
  if (std::isinf(lo_)) {  // periodic samples: wrap into the sampled period [x_0, x_0 + period)
    const double period = x_.back() - x_.front();
    double u = std::fmod(sigma - x_.front(), period);
    if (u < 0) u += period;
    sigma = std::min(x_.front() + u, x_.back());
  }
  if (!(sigma >= lo_ && sigma <= hi_))
    throw std::out_of_range("track irregularity: sigma = " + num(sigma, 10) + " m is outside the profile (" + num(lo_, 10) +
                            " .. " + num(hi_, 10) + " m)");
  // A gsl_interp_accel is {cache, miss_count, hit_count}: the caller keeps the cache, so a
  // const profile is shared by any number of workspaces and threads.
  gsl_interp_accel acc{cache, 0, 0};
  const gsl_interp* in = spline_->interp;
  gsl_interp_eval_e(in, x_.data(), y_.data(), sigma, &acc, &v.r);
  gsl_interp_eval_deriv_e(in, x_.data(), y_.data(), sigma, &acc, &v.r_s);
  gsl_interp_eval_deriv2_e(in, x_.data(), y_.data(), sigma, &acc, &v.r_ss);
  cache = acc.cache;
  return v;
}

// ---- spectra

double iso8608ClassG0(int c) {
  if (c < 0 || c > 7) throw std::invalid_argument("class: found index " + std::to_string(c) + ", expected A..H");
  // ISO 8608, Table 1 (class geometric means): 16e-6 m^3 for A, x4 per class.
  return 16e-6 * std::pow(4.0, c);
}

namespace {
// German spectra (ORE B176 as used by DB): S(Omega) = A Omega_c^2 / ((Omega^2 + Omega_r^2)
// (Omega^2 + Omega_c^2)) [m^2 / (rad/m)], Omega [rad/m].
struct German {
  double A, Wc, Wr;
};
German german(SpectrumKind k) {
  constexpr double Wc = 0.8246, Wr = 0.0206;
  switch (k) {
    case SpectrumKind::GermanLow: return {4.032e-7, Wc, Wr};
    case SpectrumKind::GermanHigh: return {1.080e-6, Wc, Wr};
    case SpectrumKind::GermanLowLateral: return {2.119e-7, Wc, Wr};
    case SpectrumKind::GermanHighLateral: return {6.125e-7, Wc, Wr};
    default: throw std::logic_error("german(): not a German spectrum");
  }
}
}  // namespace

double psdValue(const PsdSpec& spec, double n) {
  if (spec.kind == SpectrumKind::Iso8608) {
    const double n0 = 0.1;
    return iso8608ClassG0(spec.iso_class) * (n0 / n) * (n0 / n);
  }
  const German g = german(spec.kind);
  const double W = kTwoPi * n;
  // G(n) dn = S(Omega) dOmega with Omega = 2 pi n.
  return kTwoPi * g.A * g.Wc * g.Wc / ((W * W + g.Wr * g.Wr) * (W * W + g.Wc * g.Wc));
}

double psdBandVariance(const PsdSpec& spec, double n_lo, double n_hi) {
  if (spec.kind == SpectrumKind::Iso8608) {
    const double n0 = 0.1;
    return iso8608ClassG0(spec.iso_class) * n0 * n0 * (1 / n_lo - 1 / n_hi);
  }
  const German g = german(spec.kind);
  // 1/((W^2+a^2)(W^2+b^2)) = (1/(b^2-a^2)) (1/(W^2+a^2) - 1/(W^2+b^2)).
  auto F = [&](double W) {
    return (std::atan(W / g.Wr) / g.Wr - std::atan(W / g.Wc) / g.Wc) / (g.Wc * g.Wc - g.Wr * g.Wr);
  };
  return g.A * g.Wc * g.Wc * (F(kTwoPi * n_hi) - F(kTwoPi * n_lo));
}

GeneratedProfile generatePsdProfile(const PsdSpec& spec) {
  if (!(spec.wavelength_min > 0) || !std::isfinite(spec.wavelength_min))
    throw std::invalid_argument("wavelength_min: found " + num(spec.wavelength_min, 10) + ", expected a wavelength > 0 [m]");
  if (!(spec.wavelength_max > spec.wavelength_min) || !std::isfinite(spec.wavelength_max))
    throw std::invalid_argument("wavelength_max: found " + num(spec.wavelength_max, 10) +
                                ", expected a wavelength > wavelength_min = " + num(spec.wavelength_min, 10) + " m");
  if (!(spec.length > 0) || !std::isfinite(spec.length) || !std::isfinite(spec.sigma_start))
    throw std::invalid_argument("psd profile: length " + num(spec.length, 10) + " m, expected > 0");
  if (spec.kind == SpectrumKind::Iso8608) iso8608ClassG0(spec.iso_class);  // range check
  GeneratedProfile g;
  // Period: at least the requested length and 10 longest wavelengths (dn <= n_min / 10).
  const double period_min = std::max(spec.length, 10 * spec.wavelength_max);
  // Samples: h <= wavelength_min / 32 (the spline's r'' error at the shortest wavelength is
  // about (2 pi h / lambda)^2 / 12 = 0.3 %); a power of two for the FFT.
  std::size_t n = 64;
  while (static_cast<double>(n) < 32 * period_min / spec.wavelength_min) n *= 2;
  if (n > (std::size_t(1) << 26))
    throw std::invalid_argument("psd profile: " + num(period_min, 10) + " m at wavelength_min " + num(spec.wavelength_min, 10) +
                                " m needs more than 2^26 samples; shorten the run or raise wavelength_min");
  g.period = period_min;
  g.spacing = g.period / static_cast<double>(n);
  g.dn = 1 / g.period;
  // The band asked for, [n_lo, n_hi], and the harmonics n_k = k dn inside it.
  const double n_lo = 1 / spec.wavelength_max, n_hi = 1 / spec.wavelength_min;
  g.k_min = static_cast<int>(std::ceil(g.period / spec.wavelength_max - 1e-9));
  g.k_max = static_cast<int>(std::floor(g.period / spec.wavelength_min + 1e-9));
  if (g.k_min < 1) g.k_min = 1;
  if (g.k_min > g.k_max)
    throw std::invalid_argument("wavelength_min: the band " + num(spec.wavelength_min, 10) + " .. " +
                                num(spec.wavelength_max, 10) + " m holds no harmonic of the profile's period " +
                                num(g.period, 10) + " m; widen the band or lengthen the profile");
  // Harmonic k carries the variance of its cell: the integral of G over
  // [(k - 1/2) dn, (k + 1/2) dn] clipped to the band (the end cells run to the band's edges),
  // so that the cells tile the band and the profile's mean square over one period is the
  // integral of G over the band asked for, in closed form (psdBandVariance).
  auto cell = [&](int k) {
    const double a = k == g.k_min ? n_lo : (k - 0.5) * g.dn, b = k == g.k_max ? n_hi : (k + 0.5) * g.dn;
    return psdBandVariance(spec, a, b);
  };
  // Half-complex coefficients c_k = (A_k / 2) e^{i phi_k}: the backward transform gives
  // x_j = sum_k A_k cos(2 pi k j / n + phi_k) (GSL mixed-radix layout: data[2k-1] = Re c_k,
  // data[2k] = Im c_k, k < n/2).
  std::vector<double> data(n, 0.0);
  std::mt19937_64 rng(spec.seed);
  for (int k = g.k_min; k <= g.k_max; ++k) {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;  // uniform in [0, 1), portable
    const double phi = kTwoPi * u;
    const double A = std::sqrt(2 * cell(k));
    g.amplitudes.push_back(A);
    data[2 * k - 1] = 0.5 * A * std::cos(phi);
    data[2 * k] = 0.5 * A * std::sin(phi);
  }
  gsl_fft_halfcomplex_wavetable* wt = gsl_fft_halfcomplex_wavetable_alloc(n);
  gsl_fft_real_workspace* ws = gsl_fft_real_workspace_alloc(n);
  const int status = (wt && ws) ? gsl_fft_halfcomplex_backward(data.data(), 1, n, wt, ws) : GSL_ENOMEM;
  gsl_fft_halfcomplex_wavetable_free(wt);
  gsl_fft_real_workspace_free(ws);
  if (status != GSL_SUCCESS) throw std::runtime_error(std::string("psd profile: FFT failed: ") + gsl_strerror(status));
  g.samples = data;
  g.profile = RailProfile::periodicSamples(spec.sigma_start, g.spacing, data);
  return g;
}

}  // namespace flextrack
