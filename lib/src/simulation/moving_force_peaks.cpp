// Extremes of the probes between output rows from the closed form of the modes
// (moving_force_peaks.hpp).

#include "simulation/moving_force_peaks.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "simulation/run_setup.hpp"

namespace flextrack::detail {

void ModalSegment::begin(const Eigen::VectorXd& m, const Eigen::VectorXd& c, const Eigen::VectorXd& k) {
  modes_.assign(static_cast<std::size_t>(m.size()), Mode{});
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    Mode& md = modes_[static_cast<std::size_t>(i)];
    md.m = m(i);
    md.c = c(i);
    md.k = k(i);
    md.w2 = k(i) / m(i);
    md.sigma = c(i) / (2 * m(i));
    md.wd = std::sqrt(md.w2 - md.sigma * md.sigma);
    omega_max_ = std::max(omega_max_, std::sqrt(md.w2));
  }
  for (Series& sr : series_) {
    sr.z.assign(modes_.size(), 1.0);
    sr.z_step.assign(modes_.size(), 1.0);
    sr.valid = false;
  }
}

void ModalSegment::setStep(int series, double step) const {
  Series& sr = series_[series];
  if (sr.step == step && sr.step != 0) return;
  sr.step = step;
  sr.valid = false;
  for (std::size_t i = 0; i < modes_.size(); ++i) {
    const double e = std::exp(-modes_[i].sigma * step);
    sr.z_step[i] = std::complex<double>(e * std::cos(modes_[i].wd * step), e * std::sin(modes_[i].wd * step));
  }
}

void ModalSegment::set(const Eigen::VectorXd& d0, const Eigen::VectorXd& v0,
                       const Eigen::Matrix<double, Eigen::Dynamic, 4>& G, double ta, double h) {
  ta_ = ta;
  h_ = h;
  for (Series& sr : series_) sr.valid = false;
  for (std::size_t i = 0; i < modes_.size(); ++i) {
    Mode& md = modes_[i];
    const Eigen::Index r = static_cast<Eigen::Index>(i);
    md.g[0] = G(r, 0);
    md.g[1] = G(r, 1) / h;
    md.g[2] = G(r, 2) / (h * h);
    md.g[3] = G(r, 3) / (h * h * h);
    // The cubic p with m p'' + c p' + k p = f, from the highest power down (modeStep).
    const double m = md.m, c = md.c, k = md.k;
    md.p[3] = md.g[3] / k;
    md.p[2] = (md.g[2] - 3 * c * md.p[3]) / k;
    md.p[1] = (md.g[1] - 2 * c * md.p[2] - 6 * m * md.p[3]) / k;
    md.p[0] = (md.g[0] - c * md.p[1] - 2 * m * md.p[2]) / k;
    md.q0 = d0(r);
    md.w0 = v0(r);
    md.y0 = d0(r) - md.p[0];
    md.y1 = v0(r) - md.p[1];
  }
}

void ModalSegment::at(double tau, Eigen::VectorXd& d, Eigen::VectorXd& v, Eigen::VectorXd& a, Eigen::VectorXd* jerk,
                      Eigen::VectorXd* f_out, int series) const {
  Series* sr = series >= 0 ? &series_[series] : nullptr;
  const double delta = sr ? tau - (sr->tau + sr->step) : 0.0;
  const bool next = sr && sr->valid && sr->step > 0 && omega_max_ * std::abs(delta) <= 1e-9;
  for (std::size_t i = 0; i < modes_.size(); ++i) {
    const Mode& md = modes_[i];
    const Eigen::Index r = static_cast<Eigen::Index>(i);
    double ecs, esn;  // exp(-sigma tau) cos(omega_d tau), exp(-sigma tau) sin(omega_d tau)
    if (next) {  // z(tau_prev) z(step) (1 + lambda delta), multiplied out (no complex library call)
      const std::complex<double> a = sr->z[i], b = sr->z_step[i];
      const double pr = a.real() * b.real() - a.imag() * b.imag(), pi = a.real() * b.imag() + a.imag() * b.real();
      const double cr = 1.0 - md.sigma * delta, ci = md.wd * delta;
      ecs = pr * cr - pi * ci;
      esn = pr * ci + pi * cr;
    } else {
      const double e = std::exp(-md.sigma * tau);
      ecs = e * std::cos(md.wd * tau);
      esn = e * std::sin(md.wd * tau);
    }
    if (sr) sr->z[i] = std::complex<double>(ecs, esn);
    const double y = md.y0 * ecs + (md.y1 + md.sigma * md.y0) / md.wd * esn;
    const double yd = md.y1 * ecs - (md.sigma * md.y1 + md.w2 * md.y0) / md.wd * esn;
    const double* p = md.p;
    const double* g = md.g;
    const double q = tau > 0 ? p[0] + tau * (p[1] + tau * (p[2] + tau * p[3])) + y : md.q0;
    const double w = tau > 0 ? p[1] + tau * (2 * p[2] + tau * 3 * p[3]) + yd : md.w0;
    const double f = g[0] + tau * (g[1] + tau * (g[2] + tau * g[3]));
    d(r) = q;
    v(r) = w;
    a(r) = (f - md.c * w - md.k * q) / md.m;
    if (f_out) (*f_out)(r) = f;
    if (jerk) {
      const double f_t = g[1] + tau * (2 * g[2] + tau * 3 * g[3]);  // df/dt
      (*jerk)(r) = (f_t - md.c * a(r) - md.k * w) / md.m;
    }
  }
  if (sr) {
    sr->tau = tau;
    sr->valid = true;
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
  rd_.setZero(n);
  rv_.setZero(n);
  ra_.setZero(n);
  rj_.setZero(n);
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
  if (probes_.empty() || !(seg.h() > 0)) return;
  const double span = std::min(seg.h(), t_end - seg.ta());
  if (!(span > 0)) return;
  const int pieces = std::max(1, static_cast<int>(std::ceil(span / piece_)));
  seg.setStep(1, span / pieces);
  seg.at(0.0, d_, v_, a_, &j_, nullptr, 1);
  for (std::size_t q = 0; q < probes_.size(); ++q) slope_a_[q] = slope(probes_[q], v_, j_);
  for (int i = 1; i <= pieces; ++i) {
    const double ta = span * (i - 1) / pieces, tb = i == pieces ? span : span * i / pieces;
    seg.at(tb, d_, v_, a_, &j_, nullptr, 1);
    take(seg.ta() + tb, motion.s(seg.ta() + tb), d_, a_);
    for (std::size_t q = 0; q < probes_.size(); ++q) {
      Probe& p = probes_[q];
      const double ga = slope_a_[q], gb = slope(p, v_, j_);
      slope_a_[q] = gb;
      if (!((ga > 0 && gb < 0) || (ga < 0 && gb > 0))) continue;
      // Illinois regula falsi on the slope: the probe's error at the root is y''/2 dtau^2, so
      // a bracket of 1e-9 of the piece (or 60 iterations) leaves the extreme at round-off.
      double a = ta, b = tb, fa = ga, fb = gb;
      int side = 0;
      // The refinement's own scratch: d_, v_, a_, j_ stay the piece's end for the next probe.
      for (int it = 0; it < 60 && b - a > 1e-9 * (tb - ta); ++it) {
        const double x = (a * fb - b * fa) / (fb - fa);
        const double xc = std::clamp(x, a, b);
        seg.at(xc, rd_, rv_, ra_, &rj_);
        const double fx = slope(p, rv_, rj_);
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
      seg.at(root, rd_, rv_, ra_, nullptr);
      const double y = value(p, rd_, ra_);
      p.env.add(y, seg.ta() + root, motion.s(seg.ta() + root), !p.any);
      p.any = true;
    }
  }
}

void PeakFinder::finish(RunResult& res) const {
  res.peaks.clear();
  for (const Probe& p : probes_)
    if (p.any) res.peaks.push_back(p.env);
}

}  // namespace flextrack::detail
