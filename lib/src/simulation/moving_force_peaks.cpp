// Extremes of the probes between output rows from the closed form of the modes
// (moving_force_peaks.hpp).

#include "simulation/moving_force_peaks.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "integrators/modal_exact.hpp"
#include "simulation/run_setup.hpp"

namespace flextrack::detail {

void ModalSegment::at(double tau, Eigen::VectorXd& d, Eigen::VectorXd& v, Eigen::VectorXd& a,
                      Eigen::VectorXd* jerk) const {
  const double u = h > 0 ? tau / h : 0.0;
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    double q = d0(i), w = v0(i);
    if (tau > 0) {  // the load in powers of tau / tau for modeStep
      const double F[4] = {G(i, 0), G(i, 1) * u, G(i, 2) * u * u, G(i, 3) * u * u * u};
      modeStep(m(i), c(i), k(i), tau, F, q, w);
    }
    const double f = G(i, 0) + u * (G(i, 1) + u * (G(i, 2) + u * G(i, 3)));
    d(i) = q;
    v(i) = w;
    a(i) = (f - c(i) * w - k(i) * q) / m(i);
    if (jerk) {
      const double f_t = h > 0 ? (G(i, 1) + u * (2 * G(i, 2) + u * 3 * G(i, 3))) / h : 0.0;  // df/dt
      (*jerk)(i) = (f_t - c(i) * a(i) - k(i) * w) / m(i);
    }
  }
}

void PeakFinder::begin(const ReducedModel& model, const RunSpec& run, const std::vector<std::string>& columns,
                       double omega_max) {
  m1_ = model.m1();
  std::vector<std::string> names;
  const std::vector<ProbeRows> rows = probeRows(model, run, names);
  for (std::size_t j = 0; j < rows.size(); ++j) {
    const ProbeRows& r = rows[j];
    const bool kind = r.quantity == flextrack::Probe::Quantity::Displacement || r.quantity == flextrack::Probe::Quantity::Acceleration;
    // Only the functionals of eta_1 alone: a probe on q_2b or eta_2 (a vehicle point) keeps the
    // rows' extremes.
    const bool structure_only = (r.rc.size() == 0 || r.rc.isZero(0.0)) && (r.rn.size() == 0 || r.rn.isZero(0.0)) &&
                                r.r1_s.size() == 0;
    if (!kind || !structure_only || 3 + j >= columns.size()) continue;
    Probe p;
    p.r1 = r.r1;
    p.acceleration = r.quantity == flextrack::Probe::Quantity::Acceleration;
    p.env.column = columns[3 + j];  // the probes' columns follow t, tau, s (ProbeColumns)
    probes_.push_back(std::move(p));
  }
  piece_ = omega_max > 0 ? std::numbers::pi / (4 * omega_max) : 0.0;
  const int n = model.size();
  d_.setZero(n);
  v_.setZero(n);
  a_.setZero(n);
  j_.setZero(n);
  slope_a_.assign(probes_.size(), 0.0);
}

double PeakFinder::value(const Probe& p, const Eigen::VectorXd& d, const Eigen::VectorXd& a) const {
  return p.acceleration ? p.r1.dot(a.head(m1_)) : p.r1.dot(d.head(m1_));
}

double PeakFinder::slope(const Probe& p, const Eigen::VectorXd& v, const Eigen::VectorXd& jerk) const {
  return p.acceleration ? p.r1.dot(jerk.head(m1_)) : p.r1.dot(v.head(m1_));
}

void PeakFinder::take(double t, double s, const Eigen::VectorXd& d, const Eigen::VectorXd& a) {
  for (Probe& p : probes_) {
    p.env.add(value(p, d, a), t, s, !p.any);
    p.any = true;
  }
}

void PeakFinder::search(const ModalSegment& seg, double t_end, const MotionProfile& motion) {
  if (probes_.empty() || !(seg.h > 0)) return;
  const double span = std::min(seg.h, t_end - seg.ta);
  if (!(span > 0)) return;
  const int pieces = std::max(1, static_cast<int>(std::ceil(span / piece_)));
  seg.at(0.0, d_, v_, a_, &j_);
  for (std::size_t q = 0; q < probes_.size(); ++q) slope_a_[q] = slope(probes_[q], v_, j_);
  for (int i = 1; i <= pieces; ++i) {
    const double ta = span * (i - 1) / pieces, tb = i == pieces ? span : span * i / pieces;
    seg.at(tb, d_, v_, a_, &j_);
    take(seg.ta + tb, motion.s(seg.ta + tb), d_, a_);
    for (std::size_t q = 0; q < probes_.size(); ++q) {
      Probe& p = probes_[q];
      const double ga = slope_a_[q], gb = slope(p, v_, j_);
      slope_a_[q] = gb;
      if (!((ga > 0 && gb < 0) || (ga < 0 && gb > 0))) continue;
      // Illinois regula falsi on the slope: the probe's error at the root is y''/2 dtau^2, so
      // a bracket of 1e-9 of the piece (or 60 iterations) leaves the extreme at round-off.
      double a = ta, b = tb, fa = ga, fb = gb;
      int side = 0;
      Eigen::VectorXd& d = d_;
      for (int it = 0; it < 60 && b - a > 1e-9 * (tb - ta); ++it) {
        const double x = (a * fb - b * fa) / (fb - fa);
        const double xc = std::clamp(x, a, b);
        seg.at(xc, d, v_, a_, &j_);
        const double fx = slope(p, v_, j_);
        if (fx == 0) {
          a = b = xc;
          break;
        }
        if ((fx > 0) == (fa > 0)) {
          a = xc;
          fa = fx;
          if (side == -1) fb /= 2;
          side = -1;
        } else {
          b = xc;
          fb = fx;
          if (side == +1) fa /= 2;
          side = +1;
        }
      }
      const double root = 0.5 * (a + b);
      seg.at(root, d_, v_, a_, nullptr);
      const double y = value(p, d_, a_);
      p.env.add(y, seg.ta + root, motion.s(seg.ta + root), !p.any);
      p.any = true;
      seg.at(tb, d_, v_, a_, &j_);  // back to the piece's end for the next probe
    }
  }
}

void PeakFinder::finish(RunResult& res) const {
  res.peaks.clear();
  for (const Probe& p : probes_)
    if (p.any) res.peaks.push_back(p.env);
}

}  // namespace flextrack::detail
