#pragma once
/// @file
/// Prescribed relative motion s(t) of body 2 along the track, with s-dot and s-ddot
/// (paper, Sec. II: "the rigid-body position of body 2 relative to body 1 is prescribed").

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace flextrack {

/// s(t) [m], s-dot [m/s], s-ddot [m/s^2] of the vehicle along the track.
class MotionProfile {
 public:
  virtual ~MotionProfile() = default;
  virtual double s(double t) const = 0;
  virtual double sDot(double t) const = 0;
  virtual double sDdot(double t) const = 0;
  /// True if s-ddot is identically zero (constant speed): the s-ddot terms of Eq. (62) are skipped.
  virtual bool constantSpeed() const = 0;
  /// Times inside (t0, t1) where s-ddot jumps (phase changes); integrators restart there.
  virtual std::vector<double> breakpoints(double t0, double t1) const = 0;
};

/// s = s0 + v t.
std::unique_ptr<MotionProfile> makeConstantSpeed(double s0, double v);
/// s = s0 + v0 t + a t^2 / 2.
std::unique_ptr<MotionProfile> makeConstantAcceleration(double s0, double v0, double a);
/// Accelerate from rest at `accel` to `v_max`, cruise, decelerate at `decel` to rest after a
/// total travel `distance`, starting at t = t_start (at rest at s0 before). If the distance is
/// too short to reach v_max the profile is triangular. @throws std::invalid_argument on
/// non-positive accel, decel, v_max or distance.
std::unique_ptr<MotionProfile> makeTrapezoidal(double s0, double distance, double v_max,
                                               double accel, double decel, double t_start = 0);
/// Tabulated s(t_i) interpolated by a C2 interpolant (GSL cubic spline, natural ends, or
/// Steffen monotone when `monotone`); s-dot, s-ddot are its derivatives. Outside the table
/// the motion is extrapolated linearly with the end slope. @throws std::invalid_argument on
/// fewer than 3 points, non-increasing t, or non-finite values.
std::unique_ptr<MotionProfile> makeTabulated(const Eigen::VectorXd& t, const Eigen::VectorXd& s,
                                             bool monotone = false);

}  // namespace flextrack
