// A collocation method's error per period of a free oscillation (collocation_accuracy.hpp).

#include "integrators/collocation_accuracy.hpp"

#include <Eigen/LU>
#include <cmath>
#include <numbers>

namespace flextrack::detail {

namespace {

using cd = std::complex<double>;

// Steps of omega h along which the phase of R is followed: the phase grows by about omega h
// over the whole path, so 256 substeps keep each increment far below pi up to omega h = 2 pi.
constexpr int kPhaseSubsteps = 256;
// The scan of N from kMaxSteps down, by factors 2^(1/16), before bisection.
constexpr double kMaxSteps = 1e4;

}  // namespace

std::complex<double> stabilityFunction(const CollocationTableau& t, std::complex<double> z) {
  const int s = t.s;
  const Eigen::MatrixXcd A = Eigen::MatrixXcd::Identity(s, s) - z * t.a.cast<cd>();
  const Eigen::VectorXcd x = A.partialPivLu().solve(Eigen::VectorXcd::Ones(s));
  return 1.0 + z * t.b.cast<cd>().dot(x);  // dot conjugates its first argument: b is real
}

double periodResponseError(const CollocationTableau& t, double omega_h) {
  double phase = 0;
  cd prev = 1.0;
  for (int k = 1; k <= kPhaseSubsteps; ++k) {
    const cd r = stabilityFunction(t, cd(0, omega_h * k / kPhaseSubsteps));
    phase += std::arg(r / prev);
    prev = r;
  }
  const double N = 2 * std::numbers::pi / omega_h;
  return std::abs(std::pow(std::abs(prev), N) * std::exp(cd(0, N * phase)) - 1.0);
}

double minStepsPerPeriod(const CollocationTableau& t, double tol) {
  auto err = [&](double N) { return periodResponseError(t, 2 * std::numbers::pi / N); };
  double good = kMaxSteps, bad = 0;
  for (double N = kMaxSteps; N >= 1; N /= std::exp2(1.0 / 16)) {
    if (err(N) > tol) {
      bad = N;
      break;
    }
    good = N;
  }
  if (bad == 0) return 1.0;  // every N >= 1 is accurate enough
  while (good - bad > 1e-6 * good) {
    const double mid = 0.5 * (good + bad);
    (err(mid) > tol ? bad : good) = mid;
  }
  return good;
}

}  // namespace flextrack::detail
