#include "series/free_free_modes.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include <cfloat>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace flextrack::validation::series {

namespace {

void require(bool ok, const std::string& what, double got) {
  if (!ok) throw std::invalid_argument(what + ", got " + std::to_string(got));
}

double characteristic(double x, void*) { return std::cos(x) - 1.0 / std::cosh(x); }

}  // namespace

double freeFreeBetaL(int n) {
  require(n >= 1, "freeFreeBetaL: expected a flexible mode index n >= 1", n);
  const double pi = std::numbers::pi;
  double lo = (n + 0.5) * pi - 0.5;
  double hi = (n + 0.5) * pi + 0.5;
  // On the bracket |cos| changes sign through +-0.48 while 1/cosh < 0.03 (x > 4.2): one root.
  gsl_function f{&characteristic, nullptr};
  gsl_root_fsolver* s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!s) throw std::runtime_error("freeFreeBetaL: gsl_root_fsolver_alloc failed");
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  int status = gsl_root_fsolver_set(s, &f, lo, hi);
  double root = 0.5 * (lo + hi);
  for (int it = 0; status == GSL_SUCCESS; ++it) {
    if (it == 200) {
      status = GSL_EMAXITER;
      break;
    }
    status = gsl_root_fsolver_iterate(s);
    if (status != GSL_SUCCESS) break;
    root = gsl_root_fsolver_root(s);
    lo = gsl_root_fsolver_x_lower(s);
    hi = gsl_root_fsolver_x_upper(s);
    status = gsl_root_test_interval(lo, hi, 0.0, 4.0 * DBL_EPSILON);
    if (status == GSL_SUCCESS) break;      // converged
    if (status == GSL_CONTINUE) status = GSL_SUCCESS;  // keep iterating
  }
  gsl_set_error_handler(old);
  gsl_root_fsolver_free(s);
  if (status != GSL_SUCCESS)
    throw std::runtime_error("freeFreeBetaL: brent did not converge for n = " + std::to_string(n) +
                             " (gsl status " + std::to_string(status) + ")");
  return root;
}

void FreeBeam::validate() const {
  require(std::isfinite(length) && length > 0, "FreeBeam.length: expected a finite value > 0", length);
  require(std::isfinite(EI) && EI > 0, "FreeBeam.EI: expected a finite value > 0", EI);
  require(std::isfinite(rho) && rho > 0, "FreeBeam.rho: expected a finite value > 0", rho);
  require(std::isfinite(zeta) && zeta >= 0 && zeta < 1, "FreeBeam.zeta: expected 0 <= zeta < 1", zeta);
}

FreeFreeModes::FreeFreeModes(const FreeBeam& beam, int n_flexible) : beam_(beam) {
  beam.validate();
  require(n_flexible >= 0, "FreeFreeModes: expected n_flexible >= 0", n_flexible);
  const int m = n_flexible + 2;
  beta_ = Eigen::VectorXd::Zero(m);
  sigma_ = Eigen::VectorXd::Zero(m);
  a_ = Eigen::VectorXd::Zero(m);
  b_ = Eigen::VectorXd::Zero(m);
  const double L = beam.length;
  for (int j = 2; j < m; ++j) {
    const double bl = freeFreeBetaL(j - 1);
    const double E = std::exp(-bl), s = std::sin(bl), c = std::cos(bl);
    const double D = 1.0 - E * E - 2.0 * E * s;
    beta_[j] = bl / L;
    sigma_[j] = (1.0 + E * E - 2.0 * E * c) / D;
    a_[j] = (1.0 - E * (s + c)) / D;
    b_[j] = (c - s - E) / D;
  }
}

double FreeFreeModes::omega(int j) const {
  if (j < 2) return 0.0;
  return beta_[j] * beta_[j] * std::sqrt(beam_.EI / beam_.rho);
}

double FreeFreeModes::flexShape(int j, double x, int k) const {
  const double bt = beta_[j];
  const double bx = bt * x;
  const double cx = std::cos(bx), sx = std::sin(bx);
  const double em = std::exp(-bx), ep = std::exp(-bt * (beam_.length - x));
  const double sg = sigma_[j];
  double trig = 0.0;
  switch (k) {
    case 0: trig = cx - sg * sx; break;
    case 1: trig = -sx - sg * cx; break;
    case 2: trig = -cx + sg * sx; break;
    default: trig = sx + sg * cx; break;
  }
  const double sign = (k % 2 == 0) ? 1.0 : -1.0;
  return std::pow(bt, k) * (trig + sign * a_[j] * em + b_[j] * ep);
}

double FreeFreeModes::shape(int j, double x, int k) const {
  require(j >= 0 && j < size(), "FreeFreeModes::shape: expected a mode index in [0, size())", j);
  require(k >= 0 && k <= 3, "FreeFreeModes::shape: expected a derivative order 0..3", k);
  require(x >= 0 && x <= beam_.length, "FreeFreeModes::shape: expected x in [0, L]", x);
  const double L = beam_.length;
  if (j == 0) return k == 0 ? 1.0 : 0.0;
  if (j == 1) {
    if (k == 0) return std::sqrt(3.0) * (2.0 * x / L - 1.0);
    return k == 1 ? 2.0 * std::sqrt(3.0) / L : 0.0;
  }
  return flexShape(j, x, k);
}

void FreeFreeModes::evaluate(double x, Eigen::Ref<Eigen::VectorXd> phi, Eigen::Ref<Eigen::VectorXd> dphi,
                             Eigen::Ref<Eigen::VectorXd> ddphi) const {
  const double L = beam_.length;
  phi[0] = 1.0;
  dphi[0] = 0.0;
  ddphi[0] = 0.0;
  phi[1] = std::sqrt(3.0) * (2.0 * x / L - 1.0);
  dphi[1] = 2.0 * std::sqrt(3.0) / L;
  ddphi[1] = 0.0;
  for (int j = 2; j < size(); ++j) {
    const double bt = beta_[j];
    const double bx = bt * x;
    const double cx = std::cos(bx), sx = std::sin(bx);
    const double em = a_[j] * std::exp(-bx), ep = b_[j] * std::exp(-bt * (L - x));
    const double sg = sigma_[j];
    phi[j] = cx - sg * sx + em + ep;
    dphi[j] = bt * (-sx - sg * cx - em + ep);
    ddphi[j] = bt * bt * (-cx + sg * sx + em + ep);
  }
}

double freeFreeShapeTextbook(double betaL, double L, double x) {
  const double sigma = (std::cosh(betaL) - std::cos(betaL)) / (std::sinh(betaL) - std::sin(betaL));
  const double bx = betaL * x / L;
  return std::cosh(bx) + std::cos(bx) - sigma * (std::sinh(bx) + std::sin(bx));
}

}  // namespace flextrack::validation::series
