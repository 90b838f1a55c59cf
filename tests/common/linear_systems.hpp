#pragma once
/// @file
/// Test fixtures for the integrators: small linear second-order systems, the closed-form
/// damped SDOF response, and an independent reference solution by GSL rk8pd.

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "flextrack/integrators/integrator.hpp"
#include "flextrack/algorithm/evaluate.hpp"

namespace flextrack::testing {

/// M a + C v + K d = F with constant matrices.
class ConstantSystem final : public SecondOrderSystem {
 public:
  ConstantSystem(Eigen::MatrixXd M, Eigen::MatrixXd C, Eigen::MatrixXd K, Eigen::VectorXd F)
      : M_(std::move(M)), C_(std::move(C)), K_(std::move(K)), F_(std::move(F)) {}
  int size() const override { return static_cast<int>(M_.rows()); }
  void evaluate(double, Eigen::Ref<Eigen::MatrixXd> M, Eigen::Ref<Eigen::MatrixXd> C,
                Eigen::Ref<Eigen::MatrixXd> K, Eigen::Ref<Eigen::VectorXd> F) override {
    M = M_;
    C = C_;
    K = K_;
    F = F_;
  }
  Eigen::MatrixXd M_, C_, K_;
  Eigen::VectorXd F_;
};

/// A system given by a callback (for time-varying and deliberately broken systems). The
/// callback receives preallocated storage and must not allocate.
class CallbackSystem final : public SecondOrderSystem {
 public:
  using Fill = std::function<void(double, Eigen::Ref<Eigen::MatrixXd>, Eigen::Ref<Eigen::MatrixXd>,
                                  Eigen::Ref<Eigen::MatrixXd>, Eigen::Ref<Eigen::VectorXd>)>;
  CallbackSystem(int n, Fill fill) : n_(n), fill_(std::move(fill)) {}
  int size() const override { return n_; }
  void evaluate(double t, Eigen::Ref<Eigen::MatrixXd> M, Eigen::Ref<Eigen::MatrixXd> C,
                Eigen::Ref<Eigen::MatrixXd> K, Eigen::Ref<Eigen::VectorXd> F) override {
    fill_(t, M, C, K, F);
  }

 private:
  int n_;
  Fill fill_;
};

/// Free response of m a + c v + k d = 0 (underdamped), closed form:
///   d(t) = exp(-sigma t) (d0 cos(wd t) + (v0 + sigma d0)/wd sin(wd t)),
///   sigma = zeta wn, wd = wn sqrt(1 - zeta^2).
struct DampedSdof {
  double wn = 2 * std::numbers::pi;  // natural circular frequency [rad/s], with m = 1
  double zeta = 0.05;
  double d0 = 1, v0 = 0.5;

  double sigma() const { return zeta * wn; }
  double wd() const { return wn * std::sqrt(1 - zeta * zeta); }
  double d(double t) const {
    const double B = (v0 + sigma() * d0) / wd();
    return std::exp(-sigma() * t) * (d0 * std::cos(wd() * t) + B * std::sin(wd() * t));
  }
  double v(double t) const {
    // d/dt of d(t): the cos coefficient is -sigma d0 + wd B = v0.
    const double B = (v0 + sigma() * d0) / wd();
    return std::exp(-sigma() * t) *
           (v0 * std::cos(wd() * t) - (sigma() * B + wd() * d0) * std::sin(wd() * t));
  }
  ConstantSystem system() const {
    Eigen::MatrixXd M(1, 1), C(1, 1), K(1, 1);
    M << 1;
    C << 2 * zeta * wn;
    K << wn * wn;
    return ConstantSystem(M, C, K, Eigen::VectorXd::Zero(1));
  }
};

/// Reference solution of a SecondOrderSystem by GSL's rk8pd (Prince-Dormand 8(9)) with
/// y-error control at `eps`, independent of flextrack's integrators.
inline std::pair<Eigen::VectorXd, Eigen::VectorXd> referenceSolution(
    SecondOrderSystem& system, double t0, const Eigen::VectorXd& d0, const Eigen::VectorXd& v0,
    double t1, double eps) {
  struct Data {
    SecondOrderSystem* system;
    int n;
  } data{&system, system.size()};
  auto f = [](double t, const double y[], double dydt[], void* params) -> int {
    auto* p = static_cast<Data*>(params);
    const int n = p->n;
    Eigen::MatrixXd M(n, n), C(n, n), K(n, n);
    Eigen::VectorXd F(n);
    p->system->evaluate(t, M, C, K, F);
    const Eigen::Map<const Eigen::VectorXd> d(y, n), v(y + n, n);
    Eigen::Map<Eigen::VectorXd>(dydt, n) = v;
    Eigen::Map<Eigen::VectorXd>(dydt + n, n) = M.ldlt().solve(F - C * v - K * d);
    return GSL_SUCCESS;
  };
  const int n = system.size();
  gsl_odeiv2_system sys{f, nullptr, static_cast<size_t>(2 * n), &data};
  gsl_odeiv2_driver* driver = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-4, eps, eps);
  Eigen::VectorXd y(2 * n);
  y << d0, v0;
  double t = t0;
  const int status = gsl_odeiv2_driver_apply(driver, &t, t1, y.data());
  gsl_odeiv2_driver_free(driver);
  if (status != GSL_SUCCESS) throw std::runtime_error("referenceSolution: rk8pd failed");
  return {y.head(n), y.tail(n)};
}

}  // namespace flextrack::testing
