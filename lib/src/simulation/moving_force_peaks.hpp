#pragma once
// The maxima of the probes between output rows on the event-driven modal_exact path
// (moving_force_exact.hpp): each mode's closed form on a segment between switch points gives
// the probe and its time derivative anywhere in it, so the extremes of the exact solution are
// found where the derivative changes sign, not only at the rows.

#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/simulation/observers.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "flextrack/track/motion.hpp"

namespace flextrack::detail {

/// The closed form of every mode on one segment [ta, ta + h] between switch points:
/// m q'' + c q' + k q = f(t), f = sum_p G(:, p) u^p, u = (t - ta) / h, from (d0, v0) at ta.
/// set() splits each mode's motion into the cubic particular solution p(tau) and the free
/// damped oscillation y(tau) = exp(-sigma tau) (y0 cos(wd tau) + (y1 + sigma y0) / wd sin(wd tau))
/// that matches (d0, v0) (modeStep's closed form, docs/theory.md, "The exact moving-force
/// integrator"), once per segment; at() is then an exponential, a sine and a cosine per mode.
class ModalSegment {
 public:
  /// The modes' diagonals (m > 0, k > 0, 0 <= c^2 < 4 m k: ModalExactIntegrator's checks).
  void begin(const Eigen::VectorXd& m, const Eigen::VectorXd& c, const Eigen::VectorXd& k);
  /// The segment [ta, ta + h], h > 0, its load G (n x 4, powers of u) and the state at ta.
  void set(const Eigen::VectorXd& d0, const Eigen::VectorXd& v0, const Eigen::Matrix<double, Eigen::Dynamic, 4>& G,
           double ta, double h);
  /// The state at ta + tau (0 <= tau <= h): d, v, a = (f - c v - k d) / m and, when `jerk` is
  /// not null, a' = (f' - c a - k v) / m (the load is C^1 along the run: f' exists); `f` the
  /// load at tau when not null.
  /// With `series` (0 or 1) the instant is taken as the next of that series, tau_prev + step
  /// (setStep): exp(-sigma tau) and the sine and cosine of omega_d tau come from the previous
  /// instant's times those of the step, z(tau) = z(tau_prev) z(step) with z(tau) =
  /// exp((-sigma + i omega_d) tau), corrected to first order in the instant's departure delta
  /// from tau_prev + step (the rounding of the rows' times); where omega_max |delta| > 1e-9 (the
  /// dropped (omega delta)^2 / 2 would pass round-off), at the series' first instant of a
  /// segment and without a series they are computed directly.
  void at(double tau, Eigen::VectorXd& d, Eigen::VectorXd& v, Eigen::VectorXd& a, Eigen::VectorXd* jerk,
          Eigen::VectorXd* f = nullptr, int series = -1) const;
  /// The step of series 0 or 1 (the rows' interval, the peak finder's pieces): z(step) per mode.
  void setStep(int series, double step) const;
  double ta() const { return ta_; }
  double h() const { return h_; }

 private:
  struct Mode {
    double m = 1, c = 0, k = 1, sigma = 0, wd = 1, w2 = 1;  // w2 = omega^2 = k / m
    double g[4] = {0, 0, 0, 0};  // the load in powers of tau [s]
    double p[4] = {0, 0, 0, 0};  // the particular solution in powers of tau
    double y0 = 0, y1 = 0;       // the free part and its rate at tau = 0
    double q0 = 0, w0 = 0;       // the state at tau = 0 (at() returns it there, not p + y)
  };
  std::vector<Mode> modes_;
  double ta_ = 0, h_ = 0, omega_max_ = 0;
  struct Series {
    double step = 0, tau = 0;
    bool valid = false;                               // tau and z are the series' last instant
    std::vector<std::complex<double>> z, z_step;      // per mode: z(tau), z(step)
  };
  mutable Series series_[2];  // evaluation caches (set() invalidates them)
};

/// Extremes of the probe columns that are linear functionals of eta_1 alone (displacements
/// and accelerations of structure points: value = r1 . eta_1 or r1 . eta_1'') over the whole
/// run, rows and the instants between them. Each segment is cut into pieces no longer than a
/// quarter of the half-period of the highest mode kept, pi / (4 omega_max), so that the
/// derivative changes sign at most once in a piece; a sign change is refined to its root by
/// regula falsi (Illinois), where the probe is evaluated.
class PeakFinder {
 public:
  /// @param omega_max the highest undamped circular frequency of the modes [rad/s]
  void begin(const ReducedModel& model, const RunSpec& run, const std::vector<std::string>& columns, double omega_max);
  /// The values of the probes at (t, s) with the state (d, a): a candidate (the rows, the
  /// segments' ends).
  void take(double t, double s, const Eigen::VectorXd& d, const Eigen::VectorXd& a);
  /// The extremes inside [ta, ta + h] up to t_end (the rows' end: a failed run stops there).
  void search(const ModalSegment& seg, double t_end, const MotionProfile& motion);
  /// RunResult::peaks: one ColumnEnvelope per probe column found here.
  void finish(RunResult& res) const;

 private:
  struct Probe {
    Eigen::VectorXd r1;   ///< m1
    bool acceleration;    ///< the column is r1 . eta_1'' (else r1 . eta_1)
    ColumnEnvelope env;
    bool any = false;
  };
  double value(const Probe& p, const Eigen::VectorXd& d, const Eigen::VectorXd& a) const;
  double slope(const Probe& p, const Eigen::VectorXd& v, const Eigen::VectorXd& jerk) const;
  std::vector<Probe> probes_;
  int m1_ = 0;
  double piece_ = 0;  ///< the longest piece [s]
  Eigen::VectorXd d_, v_, a_, j_;  // scratch: the piece's end
  Eigen::VectorXd rd_, rv_, ra_, rj_;  // scratch of the refinement
  std::vector<double> slope_a_;    // per probe: the slope at the piece's start
};

}  // namespace flextrack::detail
