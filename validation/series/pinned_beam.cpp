#include "series/pinned_beam.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace flextrack::validation::series {

namespace {
void require(bool ok, const std::string& what, double got) {
  if (!ok) throw std::invalid_argument(what + ", got " + std::to_string(got));
}
}  // namespace

void PinnedBeam::validate() const {
  require(std::isfinite(length) && length > 0, "PinnedBeam.length: expected a finite value > 0", length);
  require(std::isfinite(EI) && EI > 0, "PinnedBeam.EI: expected a finite value > 0", EI);
  require(std::isfinite(rho) && rho > 0, "PinnedBeam.rho: expected a finite value > 0", rho);
  require(std::isfinite(zeta) && zeta >= 0 && zeta < 1, "PinnedBeam.zeta: expected 0 <= zeta < 1", zeta);
}

double PinnedBeam::omega(int n) const {
  const double k = n * std::numbers::pi / length;
  return k * k * std::sqrt(EI / rho);
}

double PinnedBeam::speedForAlpha(double alpha) const { return alpha * omega(1) * length / std::numbers::pi; }

double PinnedBeam::alphaForSpeed(double v) const { return std::numbers::pi * v / (omega(1) * length); }

double staticDeflection(const PinnedBeam& beam, double P, double a, double x) {
  beam.validate();
  const double L = beam.length;
  require(a >= 0 && a <= L, "staticDeflection: expected the force position a in [0, L]", a);
  require(x >= 0 && x <= L, "staticDeflection: expected the evaluation point x in [0, L]", x);
  const double x1 = std::min(x, a);
  const double x2 = L - std::max(x, a);
  return P * x1 * x2 * (L * L - x1 * x1 - x2 * x2) / (6.0 * beam.EI * L);
}

double staticDeflectionSeries(const PinnedBeam& beam, double P, double a, double x, int n_modes) {
  beam.validate();
  const double L = beam.length;
  require(n_modes >= 1, "staticDeflectionSeries: expected n_modes >= 1", n_modes);
  require(a >= 0 && a <= L, "staticDeflectionSeries: expected the force position a in [0, L]", a);
  require(x >= 0 && x <= L, "staticDeflectionSeries: expected the evaluation point x in [0, L]", x);
  const double pi = std::numbers::pi;
  const double c = 2.0 * P * L * L * L / (beam.EI * pi * pi * pi * pi);
  double w = 0.0;
  // Sum from the smallest term up, so that the small tail is not lost against the first term.
  for (int n = n_modes; n >= 1; --n) {
    const double n2 = double(n) * n;
    w += c / (n2 * n2) * std::sin(n * pi * a / L) * std::sin(n * pi * x / L);
  }
  return w;
}

}  // namespace flextrack::validation::series
