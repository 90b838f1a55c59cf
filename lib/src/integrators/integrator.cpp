// makeIntegrator: option validation and dispatch; helpers shared by the integrators.

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "integrators/collocation.hpp"
#include "flextrack/integrators/integrator.hpp"
#include "integrators/generalized_alpha.hpp"
#include "integrators/gsl_integrator.hpp"
#include "integrators/integrator_detail.hpp"
#include "integrators/modal_exact.hpp"

namespace flextrack {

namespace detail {

void checkState(int n, const Eigen::VectorXd& d, const Eigen::VectorXd& v, const char* who) {
  const std::pair<const Eigen::VectorXd*, const char*> vectors[] = {{&d, "d"}, {&v, "v"}};
  for (const auto& [x, name] : vectors) {
    if (x->size() != n) {
      throw std::invalid_argument(std::string(who) + ": " + name + " has size " +
                                  std::to_string(x->size()) + ", expected the system size " +
                                  std::to_string(n));
    }
    for (Eigen::Index i = 0; i < x->size(); ++i) {
      if (!std::isfinite((*x)[i])) {
        throw std::invalid_argument(std::string(who) + ": " + name + "[" + std::to_string(i) +
                                    "] = " + formatDouble((*x)[i]) + ", expected a finite value");
      }
    }
  }
}

void checkTarget(double t_now, double t_target, const char* who) {
  if (!std::isfinite(t_target) || t_target < t_now) {
    throw std::invalid_argument(std::string(who) + ": t_target = " + formatDouble(t_target) +
                                ", expected a finite time >= t() = " + formatDouble(t_now));
  }
}

}  // namespace detail

namespace {

using detail::formatDouble;

void requireOption(bool ok, const char* field, double value, const char* expected) {
  if (!ok) {
    throw std::invalid_argument(std::string("makeIntegrator: IntegratorOptions::") + field + " = " +
                                formatDouble(value) + ", expected " + expected);
  }
}

const char* form(const IntegratorOptions& o) {
  return o.alpha_acceleration_form ? ", acceleration form (Arnold-Bruls)" : ", force-interpolated form";
}

}  // namespace

void LowRankForm::resize(int n, int r) {
  for (Eigen::VectorXd* x : {&dM, &dC, &dK, &F}) x->setZero(n);
  L.setZero(n, r);
  for (Eigen::MatrixXd* Y : {&YM, &YC, &YK}) Y->setZero(r, n);
}

void SecondOrderSystem::evaluateLowRank(double, LowRankForm&) {
  throw std::logic_error("SecondOrderSystem::evaluateLowRank: this system has no low-rank form (lowRank() = " +
                         std::to_string(lowRank()) + ")");
}

double Integrator::interiorStage(int i, Eigen::VectorXd&, Eigen::VectorXd&, Eigen::VectorXd&) const {
  throw std::out_of_range("Integrator::interiorStage: stage " + std::to_string(i) + " of a method without stages");
}

std::unique_ptr<Integrator> makeIntegrator(const IntegratorOptions& o) {
  // dt is the step of the fixed-step methods and the first trial step of the adaptive ones.
  requireOption(std::isfinite(o.dt) && o.dt > 0, "dt", o.dt, "a finite step > 0 [s]");
  switch (o.kind) {
    case IntegratorKind::GeneralizedAlpha: {
      requireOption(o.rho_inf >= 0 && o.rho_inf <= 1, "rho_inf", o.rho_inf, "a value in [0, 1]");
      const detail::AlphaParameters p = detail::chungHulbertParameters(o.rho_inf);
      return std::make_unique<detail::GeneralizedAlphaIntegrator>(
          o.dt, p, o.alpha_acceleration_form,
          "generalized-alpha rho_inf=" + formatDouble(o.rho_inf) + " (alpha_m=" +
              formatDouble(p.alpha_m) + ", alpha_f=" + formatDouble(p.alpha_f) +
              ", beta=" + formatDouble(p.beta) + ", gamma=" + formatDouble(p.gamma) +
              ") dt=" + formatDouble(o.dt) + form(o), o.reuse_factorizations,
          o.structured_solve);
    }
    case IntegratorKind::Newmark: {
      // gamma < 1/2 is negatively damped (unstable); gamma > 1 and beta > 1/2 are far outside
      // any use. beta = 0 (central difference, conditionally stable) is allowed.
      requireOption(o.gamma >= 0.5 && o.gamma <= 1, "gamma", o.gamma, "a value in [0.5, 1]");
      requireOption(o.beta >= 0 && o.beta <= 0.5, "beta", o.beta, "a value in [0, 0.5]");
      detail::AlphaParameters p;
      p.alpha_m = 0;
      p.alpha_f = 0;
      p.beta = o.beta;
      p.gamma = o.gamma;
      return std::make_unique<detail::GeneralizedAlphaIntegrator>(
          o.dt, p, o.alpha_acceleration_form,
          "Newmark beta=" + formatDouble(o.beta) + " gamma=" + formatDouble(o.gamma) +
              " dt=" + formatDouble(o.dt) + form(o), o.reuse_factorizations,
          o.structured_solve);
    }
    case IntegratorKind::RungeKutta:
    case IntegratorKind::RungeKutta8:
    case IntegratorKind::Bdf: {
      requireOption(std::isfinite(o.rtol) && o.rtol > 0, "rtol", o.rtol, "a finite value > 0");
      requireOption(std::isfinite(o.atol) && o.atol > 0, "atol", o.atol, "a finite value > 0");
      requireOption(o.max_steps > 0, "max_steps", static_cast<double>(o.max_steps), "a count > 0");
      using Method = detail::GslIntegrator::Method;
      const Method method = o.kind == IntegratorKind::Bdf          ? Method::Msbdf
                            : o.kind == IntegratorKind::RungeKutta8 ? Method::Rk8pd
                                                                    : Method::Rkf45;
      return std::make_unique<detail::GslIntegrator>(method, o.dt, o.rtol, o.atol, o.max_steps);
    }
    case IntegratorKind::Gauss:
    case IntegratorKind::Radau: {
      requireOption(o.stages >= 1 && o.stages <= 5, "stages", o.stages, "a whole number in 1..5");
      return std::make_unique<detail::CollocationIntegrator>(
          o.kind == IntegratorKind::Gauss ? detail::CollocationFamily::Gauss : detail::CollocationFamily::Radau,
          o.stages, o.dt, o.low_rank);
    }
    case IntegratorKind::ModalExact:
      return std::make_unique<detail::ModalExactIntegrator>(o.dt);
  }
  throw std::invalid_argument("makeIntegrator: IntegratorOptions::kind = " +
                              std::to_string(static_cast<int>(o.kind)) +
                              ", expected one of GeneralizedAlpha, Newmark, RungeKutta, Bdf, RungeKutta8, Gauss, Radau, ModalExact");
}

}  // namespace flextrack
