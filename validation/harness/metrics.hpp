#pragma once
/// @file
/// Comparison metrics of the validation harness (header-only, no flextrack dependency):
/// history errors relative to the reference peak, peak errors, medians, log-log rates.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace flextrack::validation::harness {

/// Errors of a sampled history `x` against a reference `ref` on the same samples.
struct HistoryError {
  double max_rel = 0;   ///< max_i |x_i - ref_i| / max_i |ref_i|
  double peak_rel = 0;  ///< (max_i |x_i| - max_i |ref_i|) / max_i |ref_i| (signed)
  double ref_peak = 0;  ///< max_i |ref_i|
};

/// @throws std::invalid_argument if the sizes differ, are empty, or the reference is all zero.
inline HistoryError historyError(const Eigen::Ref<const Eigen::VectorXd>& x,
                                 const Eigen::Ref<const Eigen::VectorXd>& ref) {
  if (x.size() != ref.size() || x.size() == 0)
    throw std::invalid_argument("historyError: sizes " + std::to_string(x.size()) + " and " +
                                std::to_string(ref.size()) + ", expected equal and non-zero");
  HistoryError e;
  e.ref_peak = ref.cwiseAbs().maxCoeff();
  if (!(e.ref_peak > 0)) throw std::invalid_argument("historyError: the reference is identically zero");
  e.max_rel = (x - ref).cwiseAbs().maxCoeff() / e.ref_peak;
  e.peak_rel = (x.cwiseAbs().maxCoeff() - e.ref_peak) / e.ref_peak;
  return e;
}

/// max_i over samples with mask_i of |x_i - ref_i| / scale; 0 if no sample is selected.
inline double maskedMaxError(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& ref,
                             const std::vector<bool>& mask, double scale) {
  if (x.size() != ref.size() || static_cast<std::size_t>(x.size()) != mask.size())
    throw std::invalid_argument("maskedMaxError: sizes differ");
  if (!(scale > 0)) throw std::invalid_argument("maskedMaxError: scale must be > 0");
  double e = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (mask[i]) e = std::max(e, std::abs(x[i] - ref[i]));
  return e / scale;
}

/// Median of a non-empty sample (mean of the middle two for an even count).
inline double median(std::vector<double> v) {
  if (v.empty()) throw std::invalid_argument("median: empty sample");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Least-squares slope p of log(e) = c - p log(m): the error falls like m^-p. Points with
/// e <= floor are left out (they sit at a floor, not on the rate). NaN if fewer than 2 remain.
inline double logLogRate(const std::vector<double>& m, const std::vector<double>& e, double floor = 0) {
  if (m.size() != e.size()) throw std::invalid_argument("logLogRate: sizes differ");
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (!(e[i] > floor) || !(m[i] > 0)) continue;
    const double x = std::log(m[i]), y = std::log(e[i]);
    sx += x; sy += y; sxx += x * x; sxy += x * y; ++n;
  }
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  const double den = n * sxx - sx * sx;
  if (den == 0) return std::numeric_limits<double>::quiet_NaN();
  return -(n * sxy - sx * sy) / den;
}

}  // namespace flextrack::validation::harness
