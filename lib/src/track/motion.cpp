// Prescribed motion profiles s(t) (motion.hpp).

#include "flextrack/track/motion.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_spline.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include "common/text_detail.hpp"

namespace flextrack {

namespace {

using detail::num;

void requireFinite(double x, const char* who, const char* name) {
  if (!std::isfinite(x)) {
    throw std::invalid_argument(std::string(who) + ": " + name + " = " + num(x) +
                                ", expected a finite value");
  }
}

void requirePositive(double x, const char* who, const char* name, const char* unit) {
  if (!std::isfinite(x) || !(x > 0)) {
    throw std::invalid_argument(std::string(who) + ": " + name + " = " + num(x) +
                                ", expected a finite value > 0 " + unit);
  }
}

/// Append t to out if it lies strictly inside (t0, t1).
void addIfInside(std::vector<double>& out, double t, double t0, double t1) {
  if (t > t0 && t < t1) out.push_back(t);
}

class ConstantSpeed final : public MotionProfile {
 public:
  ConstantSpeed(double s0, double v) : s0_(s0), v_(v) {}
  double s(double t) const override { return s0_ + v_ * t; }
  double sDot(double) const override { return v_; }
  double sDdot(double) const override { return 0; }
  bool constantSpeed() const override { return true; }
  std::vector<double> breakpoints(double, double) const override { return {}; }

 private:
  double s0_, v_;
};

class ConstantAcceleration final : public MotionProfile {
 public:
  ConstantAcceleration(double s0, double v0, double a) : s0_(s0), v0_(v0), a_(a) {}
  double s(double t) const override { return s0_ + v0_ * t + 0.5 * a_ * t * t; }
  double sDot(double t) const override { return v0_ + a_ * t; }
  double sDdot(double) const override { return a_; }
  bool constantSpeed() const override { return a_ == 0; }
  std::vector<double> breakpoints(double, double) const override { return {}; }

 private:
  double s0_, v0_, a_;
};

/// Rest, accelerate, cruise, decelerate, rest. At a phase boundary s-ddot takes the value of
/// the phase that starts there (right-continuous).
class Trapezoidal final : public MotionProfile {
 public:
  Trapezoidal(double s0, double distance, double v_max, double accel, double decel,
              double t_start)
      : s0_(s0), distance_(distance), accel_(accel), decel_(decel), t0_(t_start) {
    // Distances to reach v_max from rest and to stop from it.
    const double d_acc = v_max * v_max / (2 * accel);
    const double d_dec = v_max * v_max / (2 * decel);
    if (d_acc + d_dec >= distance) {
      // Triangular: v_peak^2 / (2 accel) + v_peak^2 / (2 decel) = distance.
      v_peak_ = std::sqrt(2 * distance * accel * decel / (accel + decel));
      cruise_time_ = 0;
    } else {
      v_peak_ = v_max;
      cruise_time_ = (distance - d_acc - d_dec) / v_max;
    }
    d_acc_ = v_peak_ * v_peak_ / (2 * accel);
    t1_ = t0_ + v_peak_ / accel;   // end of acceleration
    t2_ = t1_ + cruise_time_;      // end of cruise (== t1_ when triangular)
    t3_ = t2_ + v_peak_ / decel;   // at rest again
  }

  double s(double t) const override {
    if (t <= t0_) return s0_;
    if (t < t1_) return s0_ + 0.5 * accel_ * (t - t0_) * (t - t0_);
    if (t < t2_) return s0_ + d_acc_ + v_peak_ * (t - t1_);
    // Deceleration measured back from the end, so that s(t3) = s0 + distance exactly.
    if (t < t3_) return s0_ + distance_ - 0.5 * decel_ * (t3_ - t) * (t3_ - t);
    return s0_ + distance_;
  }
  double sDot(double t) const override {
    if (t <= t0_) return 0;
    if (t < t1_) return accel_ * (t - t0_);
    if (t < t2_) return v_peak_;
    if (t < t3_) return decel_ * (t3_ - t);
    return 0;
  }
  double sDdot(double t) const override {
    if (t < t0_) return 0;
    if (t < t1_) return accel_;
    if (t < t2_) return 0;
    if (t < t3_) return -decel_;
    return 0;
  }
  bool constantSpeed() const override { return false; }
  std::vector<double> breakpoints(double t0, double t1) const override {
    std::vector<double> out;
    addIfInside(out, t0_, t0, t1);
    addIfInside(out, t1_, t0, t1);
    if (t2_ > t1_) addIfInside(out, t2_, t0, t1);
    addIfInside(out, t3_, t0, t1);
    return out;
  }

 private:
  double s0_, distance_, accel_, decel_, t0_;
  double v_peak_ = 0, cruise_time_ = 0, d_acc_ = 0;
  double t1_ = 0, t2_ = 0, t3_ = 0;
};

/// GSL spline through (t_i, s_i); linear extrapolation outside. Evaluations pass a null
/// gsl_interp_accel (GSL then bisects), which keeps the const methods free of mutable state.
class Tabulated final : public MotionProfile {
 public:
  Tabulated(const Eigen::VectorXd& t, const Eigen::VectorXd& s, bool monotone)
      : monotone_(monotone), t_(t) {
    const auto n = static_cast<size_t>(t.size());
    spline_ = gsl_spline_alloc(monotone ? gsl_interp_steffen : gsl_interp_cspline, n);
    if (spline_ == nullptr) throw std::runtime_error("makeTabulated: gsl_spline_alloc failed");
    const int status = gsl_spline_init(spline_, t.data(), s.data(), n);
    if (status != GSL_SUCCESS) {
      gsl_spline_free(spline_);
      throw std::invalid_argument(std::string("makeTabulated: gsl_spline_init failed: ") +
                                  gsl_strerror(status));
    }
    t_first_ = t_[0];
    t_last_ = t_[t_.size() - 1];
    s_first_ = s[0];
    s_last_ = s[s.size() - 1];
    slope_first_ = gsl_spline_eval_deriv(spline_, t_first_, nullptr);
    slope_last_ = gsl_spline_eval_deriv(spline_, t_last_, nullptr);
  }
  ~Tabulated() override { gsl_spline_free(spline_); }
  Tabulated(const Tabulated&) = delete;
  Tabulated& operator=(const Tabulated&) = delete;

  double s(double t) const override {
    if (t < t_first_) return s_first_ + slope_first_ * (t - t_first_);
    if (t > t_last_) return s_last_ + slope_last_ * (t - t_last_);
    return gsl_spline_eval(spline_, t, nullptr);
  }
  double sDot(double t) const override {
    if (t < t_first_) return slope_first_;
    if (t > t_last_) return slope_last_;
    return gsl_spline_eval_deriv(spline_, t, nullptr);
  }
  double sDdot(double t) const override {
    if (t < t_first_ || t > t_last_) return 0;
    return gsl_spline_eval_deriv2(spline_, t, nullptr);
  }
  bool constantSpeed() const override { return false; }
  /// The natural cubic spline is C2 with s'' = 0 at both ends, so s-ddot never jumps, also
  /// not into the linear extrapolation. Steffen's interpolant is only C1: s-ddot jumps at
  /// every knot, and at the ends into the extrapolation.
  std::vector<double> breakpoints(double t0, double t1) const override {
    std::vector<double> out;
    if (!monotone_) return out;
    for (Eigen::Index i = 0; i < t_.size(); ++i) addIfInside(out, t_[i], t0, t1);
    return out;
  }

 private:
  bool monotone_;
  Eigen::VectorXd t_;  // the knots, for breakpoints(); gsl_spline_init copies the table
  gsl_spline* spline_ = nullptr;
  double t_first_ = 0, t_last_ = 0, s_first_ = 0, s_last_ = 0;
  double slope_first_ = 0, slope_last_ = 0;
};

}  // namespace

std::unique_ptr<MotionProfile> makeConstantSpeed(double s0, double v) {
  requireFinite(s0, "makeConstantSpeed", "s0");
  requireFinite(v, "makeConstantSpeed", "v");
  return std::make_unique<ConstantSpeed>(s0, v);
}

std::unique_ptr<MotionProfile> makeConstantAcceleration(double s0, double v0, double a) {
  requireFinite(s0, "makeConstantAcceleration", "s0");
  requireFinite(v0, "makeConstantAcceleration", "v0");
  requireFinite(a, "makeConstantAcceleration", "a");
  return std::make_unique<ConstantAcceleration>(s0, v0, a);
}

std::unique_ptr<MotionProfile> makeTrapezoidal(double s0, double distance, double v_max,
                                               double accel, double decel, double t_start) {
  const char* who = "makeTrapezoidal";
  requireFinite(s0, who, "s0");
  requirePositive(distance, who, "distance", "[m]");
  requirePositive(v_max, who, "v_max", "[m/s]");
  requirePositive(accel, who, "accel", "[m/s^2]");
  requirePositive(decel, who, "decel", "[m/s^2]");
  requireFinite(t_start, who, "t_start");
  return std::make_unique<Trapezoidal>(s0, distance, v_max, accel, decel, t_start);
}

std::unique_ptr<MotionProfile> makeTabulated(const Eigen::VectorXd& t, const Eigen::VectorXd& s,
                                             bool monotone) {
  const char* who = "makeTabulated";
  if (t.size() != s.size()) {
    throw std::invalid_argument(std::string(who) + ": t has " + std::to_string(t.size()) +
                                " points and s has " + std::to_string(s.size()) +
                                ", expected the same number");
  }
  if (t.size() < 3) {
    throw std::invalid_argument(std::string(who) + ": " + std::to_string(t.size()) +
                                " points, expected at least 3");
  }
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(s[i])) {
      throw std::invalid_argument(std::string(who) + ": point " + std::to_string(i) + " is (t=" +
                                  num(t[i]) + ", s=" + num(s[i]) + "), expected finite values");
    }
    if (i > 0 && !(t[i] > t[i - 1])) {
      throw std::invalid_argument(std::string(who) + ": t[" + std::to_string(i) + "] = " +
                                  num(t[i]) + " after t[" + std::to_string(i - 1) + "] = " +
                                  num(t[i - 1]) + ", expected strictly increasing times");
    }
  }
  gsl_set_error_handler_off();  // a GSL failure must throw, not abort()
  return std::make_unique<Tabulated>(t, s, monotone);
}

}  // namespace flextrack
