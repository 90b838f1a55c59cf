#pragma once
/// @file
/// Track irregularity: a rail profile r(sigma) [m], the offset of the rail's
/// running line from the straight line of Sec. IV-A, along the track's normal (vertical
/// profile) and, in 3D, its lateral direction (alignment). The wheels follow it: it enters the
/// contact position p(s) of Eq. (63) and its s-derivatives (docs/theory.md, "Track
/// irregularity"). A profile is a C2 function of the rail coordinate sigma:
///  - a table (sigma_i, r_i) through GSL's natural cubic spline (gsl_interp_cspline), or
///    piecewise linear: C0, its kinks are switch points of the run (docs/theory.md, "Switch
///    points: the velocity jump");
///  - a sum of harmonics a_j sin(2 pi sigma / lambda_j + phi_j), evaluated exactly;
///  - a random profile of a given one-sided PSD (ISO 8608 road classes, the German low/high
///    disturbance spectra for rail) with a seed: random-phase harmonics on the frequency grid
///    of a periodic length, sampled by one inverse FFT and interpolated by GSL's periodic
///    cubic spline (gsl_interp_cspline_periodic).
/// Per step a table costs one cached interval lookup per wheel (the gsl_interp_accel cache
/// kept by the caller), whatever the table size.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "flextrack/track/side.hpp"

namespace flextrack {

/// One harmonic a sin(2 pi sigma / lambda + phase).
struct Harmonic {
  double amplitude = 0;   ///< a [m]
  double wavelength = 1;  ///< lambda > 0 [m]
  double phase = 0;       ///< [rad]
};

/// r(sigma) and its first two derivatives.
struct ProfileValue {
  double r = 0;     ///< [m]
  double r_s = 0;   ///< dr/dsigma [-]
  double r_ss = 0;  ///< d2r/dsigma2 [1/m]
};

/// How a table profile passes through its points.
enum class TableInterpolation {
  Spline,  ///< natural cubic spline: C2
  Linear   ///< piecewise linear: r'' = 0 between the points, r' jumps at them (kinks)
};

/// A rail profile r(sigma): immutable once built, shared by the models that use it.
class RailProfile {
 public:
  /// Natural cubic spline (or piecewise-linear interpolation) through (sigma_i, r_i) (at least
  /// 3 points, sigma strictly increasing, finite values). @throws std::invalid_argument naming
  /// the index and values.
  static RailProfile table(const std::vector<double>& sigma, const std::vector<double>& r,
                           TableInterpolation interpolation = TableInterpolation::Spline);
  /// Sum of harmonics (at least one; wavelengths > 0, finite amplitudes and phases).
  /// @throws std::invalid_argument naming the harmonic.
  static RailProfile harmonics(std::vector<Harmonic> h);
  /// Periodic cubic spline through samples r_0..r_{n-1} of a periodic function at
  /// sigma_0 + j h (j = 0..n-1, period n h); defined on [sigma_0, sigma_0 + n h].
  static RailProfile periodicSamples(double sigma0, double h, const std::vector<double>& r);

  /// Where the profile is defined [m] (harmonics: everywhere, -inf .. inf).
  double sigmaMin() const { return lo_; }
  double sigmaMax() const { return hi_; }
  /// r, r_s, r_ss at sigma in [sigmaMin, sigmaMax]. `cache` is the interval index of the
  /// caller's last lookup (a gsl_interp_accel cache; start at 0): a lookup near the last one
  /// costs O(1). @throws std::out_of_range outside [sigmaMin, sigmaMax].
  /// A piecewise-linear table at a kink (within 1e-12 (1 + |sigma|) of it) gives the slope of
  /// the interval on `side` (track/side.hpp: the one-sided limits of a switch point).
  ProfileValue eval(double sigma, std::size_t& cache, Side side = Side::kAhead) const;
  /// The same without a cache (bisection for a table).
  ProfileValue eval(double sigma) const {
    std::size_t c = 0;
    return eval(sigma, c);
  }
  bool isTable() const { return static_cast<bool>(spline_) || linear_; }
  /// A piecewise-linear table (its kinks are switch points).
  bool isLinear() const { return linear_; }
  /// The rail coordinates where r' jumps (the interior points of a piecewise-linear table
  /// where the slopes on either side differ), increasing; empty for a smooth profile.
  const std::vector<double>& kinks() const { return kinks_; }
  std::size_t tableSize() const { return x_.size(); }
  const std::vector<Harmonic>& harmonicList() const { return h_; }

 private:
  struct Spline;  // the GSL interpolation object (irregularity.cpp)
  std::shared_ptr<const Spline> spline_;
  std::vector<double> x_, y_;
  std::vector<double> kinks_;
  bool linear_ = false;
  std::vector<Harmonic> h_;
  double lo_ = 0, hi_ = 0;
};

/// Displacement PSD models for random profiles. All are one-sided spectra G(n) in the
/// spatial frequency n [cycles/m]: the variance over a band is the integral of G dn.
enum class SpectrumKind {
  Iso8608,     ///< ISO 8608 road class: G(n) = G0 (n / n0)^-2, n0 = 0.1 cycles/m
  GermanLow,   ///< German (DB/ORE B176) low-disturbance vertical profile spectrum
  GermanHigh,  ///< German high-disturbance vertical profile spectrum
  GermanLowLateral,   ///< the same, alignment (lateral)
  GermanHighLateral
};

/// A random profile of a PSD.
struct PsdSpec {
  SpectrumKind kind = SpectrumKind::Iso8608;
  int iso_class = 0;            ///< Iso8608: 0..7 for classes A..H
  double wavelength_min = 0;    ///< shortest wavelength kept [m] (> 0)
  double wavelength_max = 0;    ///< longest wavelength kept [m] (> wavelength_min)
  std::uint64_t seed = 1;       ///< std::mt19937_64 seed of the phases (portable: the engine is fully specified)
  double sigma_start = 0;       ///< first rail coordinate covered [m]
  double length = 0;            ///< the profile covers sigma_start .. sigma_start + period, period >= length
};

/// ISO 8608 G_d(n0) of class c = 0..7 (A..H), the geometric mean of the class [m^3].
double iso8608ClassG0(int iso_class);
/// The spectrum's G(n) [m^2 / (cycles/m)] at n > 0 [cycles/m].
double psdValue(const PsdSpec& spec, double n);
/// Integral of G(n) over [n_lo, n_hi] [m^2], in closed form.
double psdBandVariance(const PsdSpec& spec, double n_lo, double n_hi);

/// A generated random profile and its frequency grid (for the tests and the docs).
struct GeneratedProfile {
  RailProfile profile;
  double period = 0;            ///< L_p [m]: the profile repeats after this length
  double dn = 0;                ///< frequency step 1 / L_p [cycles/m]
  int k_min = 0, k_max = 0;     ///< harmonics n_k = k dn, k = k_min..k_max
  double spacing = 0;           ///< sample spacing h [m]
  std::vector<double> samples;  ///< r at sigma_start + j h, j = 0..n-1
  std::vector<double> amplitudes;  ///< A_k, A_k^2 / 2 = the integral of G over harmonic k's cell, k = k_min..k_max
};

/// r(sigma) = sum_k A_k cos(2 pi n_k (sigma - sigma_start) + phi_k), n_k = k / L_p for the k
/// with n_k in [n_lo, n_hi] = [1/wavelength_max, 1/wavelength_min], A_k^2 / 2 the integral of G
/// over [n_k - dn/2, n_k + dn/2] (the first cell from n_lo, the last to n_hi: the cells tile the
/// band, and the mean square over one period is the integral of G over it), phi_k uniform
/// in [0, 2 pi) from the seed. L_p = max(length, 10 wavelength_max) (so that the lowest
/// harmonic is resolved by 10 frequency steps). Sampled at h <= wavelength_min / 32 by one
/// inverse FFT (GSL mixed radix), interpolated by a periodic cubic spline.
/// @throws std::invalid_argument on a bad band or length.
GeneratedProfile generatePsdProfile(const PsdSpec& spec);

/// The profile of one rail: vertical (along the track frame's normal) and lateral (along
/// travel x normal, 3D only). Either may be absent (zero).
struct RailIrregularity {
  std::shared_ptr<const RailProfile> vertical, lateral;
};

/// Track irregularity of a model: one entry per rail (ModelSpec::rails order).
struct TrackIrregularity {
  std::vector<RailIrregularity> rails;
  /// Where each profile came from, for messages ("track.irregularity.vertical"), per rail.
  std::vector<std::string> vertical_source, lateral_source;
};

}  // namespace flextrack
