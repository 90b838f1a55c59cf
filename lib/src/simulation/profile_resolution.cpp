#include "simulation/profile_resolution.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace flextrack::detail {

double profileQuadratureDefect(const ReducedModel& model, const RunSpec& run, const RailProfile& p, int wheel, double h) {
  const MotionProfile& m = *run.motion;
  const ContactKinematics& ck = model.contact();
  const long n = std::max(1L, static_cast<long>(std::ceil((run.t_end - run.t_start) / h - 1e-9)));
  std::size_t cache = 0;
  // u = s' r'(sigma) and its rate a = s'' r' + s'^2 r'' at t; the trapezoidal rule of a over a
  // step is what a second-order one-step method makes of the profile's forcing.
  auto at = [&](double t, double& u, double& a) {
    const double sd = m.sDot(t), sdd = m.sDdot(t);
    const ProfileValue v = p.eval(ck.sigma(wheel, m.s(t)), cache);
    u = sd * v.r_s;
    a = sdd * v.r_s + sd * sd * v.r_ss;
  };
  double u0 = 0, a0 = 0;
  at(run.t_start, u0, a0);
  double a_prev = a0, integral = u0, u_lo = u0, u_hi = u0, defect = 0;
  for (long j = 1; j <= n; ++j) {
    const double ta = run.t_start + static_cast<double>(j - 1) * h;
    const double tb = j == n ? run.t_end : run.t_start + static_cast<double>(j) * h;
    double u = 0, a = 0;
    at(tb, u, a);
    integral += 0.5 * (tb - ta) * (a_prev + a);
    defect = std::max(defect, std::abs(integral - u));
    u_lo = std::min(u_lo, u);
    u_hi = std::max(u_hi, u);
    a_prev = a;
  }
  const double range = u_hi - u_lo;
  return range > 0 ? defect / range : 0.0;
}

void checkProfileResolution(const ReducedModel& model, const RunSpec& run) {
  const TrackIrregularity* ti = model.irregularity();
  const IntegratorKind kind = run.integrator.kind;
  if (!ti || !(kind == IntegratorKind::GeneralizedAlpha || kind == IntegratorKind::Newmark ||
               kind == IntegratorKind::Gauss || kind == IntegratorKind::Radau))
    return;
  const ContactKinematics& ck = model.contact();
  // The inner step of the walk (stepper.cpp): the output interval split into whole steps.
  const double dt = run.integrator.dt;
  const double out_dt = run.output_dt > 0 ? run.output_dt : dt;
  const bool fixed = kind == IntegratorKind::GeneralizedAlpha || kind == IntegratorKind::Newmark;
  const double h = fixed ? out_dt / std::max(1.0, std::ceil(out_dt / dt - 1e-9)) : dt;
  for (int k = 0; k < ck.numWheels(); ++k) {
    const int r = ck.wheels()[k].rail;
    for (int which = 0; which < 2; ++which) {
      const RailProfile* p = which == 0 ? ti->rails[r].vertical.get() : ti->rails[r].lateral.get();
      if (!p || p->isLinear()) continue;
      const double e = profileQuadratureDefect(model, run, *p, k, h);
      if (!(e > kProfileDefectLimit)) continue;
      // The step that meets the limit: halve until it does (at most 2^12 times, and at most
      // 1e8 profile evaluations in all: a few seconds).
      double h_ok = h;
      bool found = false;
      const double steps = (run.t_end - run.t_start) / h;
      for (int i = 1; i <= 12 && !found && steps * std::ldexp(1.0, i + 1) < 1e8; ++i) {
        h_ok /= 2;
        found = profileQuadratureDefect(model, run, *p, k, h_ok) <= kProfileDefectLimit;
      }
      double v_max = 0;
      const int samples = 2000;
      for (int i = 0; i <= samples; ++i)
        v_max = std::max(v_max, std::abs(run.motion->sDot(run.t_start + (run.t_end - run.t_start) * i / samples)));
      std::ostringstream os;
      os << "track.irregularity: the " << (which == 0 ? "vertical" : "lateral") << " profile of rail " << r
         << " is finer than the step follows: under wheel " << k << " at speeds up to " << v_max << " m/s the step "
         << h << " s (" << v_max * h << " m of travel) integrates the profile's base acceleration s'' r' + s'^2 r'' "
         << "with a relative error of " << e << " (limit " << kProfileDefectLimit << "; docs/theory.md, \"Track "
         << "irregularity\"): ";
      if (found) os << "it needs a step of at most " << h_ok << " s (" << v_max * h_ok << " m of travel)";
      else os << "it needs a step below " << h_ok << " s";
      if (p->isTable() && std::isfinite(p->sigmaMin()))  // a table (a PSD profile's periodic samples are not one)
        os << "; a table of a piecewise-linear profile (a ramp, a measured profile given point by point) is followed "
              "exactly with \"interpolation\": \"linear\"";
      throw std::invalid_argument(os.str());
    }
  }
}

}  // namespace flextrack::detail
