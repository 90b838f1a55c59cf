#include "simulation/switch_points.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace flextrack::detail {

bool entersOrLeaves(const Workspace& before, const Workspace& after, int w) {
  const TrackZone zb = before.stencils[w].zone, za = after.stencils[w].zone;
  return zb != za && (zb == TrackZone::Structure || za == TrackZone::Structure);
}

std::vector<double> profileKinks(const ReducedModel& model, double s_lo, double s_hi) {
  std::vector<double> out;
  if (!model.irregular()) return out;
  const ContactKinematics& ck = model.contact();
  const double lo = std::min(s_lo, s_hi), hi = std::max(s_lo, s_hi);
  for (int k = 0; k < ck.numWheels(); ++k) {
    const RailIrregularity& ri = model.irregularity()->rails[ck.wheels()[k].rail];
    for (const RailProfile* p : {ri.vertical.get(), ri.lateral.get()}) {
      if (!p) continue;
      const double d = ck.sigma(k, 0.0);  // sigma = s + d
      const std::vector<double>& x = p->kinks();
      // The kinks with lo < x - d <= hi (+ the tolerance of ContactKinematics::switchPoints).
      for (auto it = std::lower_bound(x.begin(), x.end(), lo + d); it != x.end(); ++it) {
        const double s = *it - d;
        const double tol = 1e-12 * (1 + std::abs(s));
        if (s > hi + tol) break;
        if (s > lo + tol) out.push_back(s);
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end(), [](double a, double b) { return std::abs(a - b) <= 1e-12 * (1 + std::abs(a)); }),
            out.end());
  return out;
}

double crossingTime(const MotionProfile& m, double s_e, double ta, double tb) {
  double fa = m.s(ta) - s_e;
  if (fa == 0) return ta;
  for (int it = 0; it < 200 && tb - ta > 1e-15 * std::max(1.0, std::abs(tb)); ++it) {
    const double tm = 0.5 * (ta + tb);
    const double fm = m.s(tm) - s_e;
    if ((fm > 0) == (fa > 0)) {
      ta = tm;
      fa = fm;
    } else {
      tb = tm;
    }
  }
  return tb;
}

void noteDisplacedRailEnds(const ReducedModel& model, const Workspace& before, const Workspace& after,
                           const Eigen::VectorXd& eta, const Eigen::VectorXd& eta_dot, const Eigen::VectorXd& eta_ddot,
                           double te, Recovered& rec, std::vector<std::string>& notes) {
  const ContactKinematics& ck = model.contact();
  const Workspace& ws_b = before;
  const int nw = ck.numWheels(), per = ck.dim();
  bool recovered = false;
  Eigen::VectorXd q_b, qd_b;  // wheel positions and velocities behind the switch point
  for (int w = 0; w < nw; ++w) {
    if (!entersOrLeaves(ws_b, after, w)) continue;
    const TrackZone za = after.stencils[w].zone;
    if (!recovered) {
      recover(model, ws_b, eta, eta_dot, eta_ddot, te, rec);
      q_b = rec.q2b;
      qd_b = rec.q2b_dot;
      recover(model, after, eta, eta_dot, eta_ddot, te, rec);
      recovered = true;
    }
    // Only the constrained components carry the wheel: a component left free (a wheel rolling
    // along the rail) is an internal vehicle DOF, and q2b there is the rail point's motion.
    Eigen::VectorXd dq = (rec.q2b - q_b).segment(w * per, per), dv = (rec.q2b_dot - qd_b).segment(w * per, per);
    for (int c = 0; c < per; ++c)
      if (!ck.wheels()[w].constrained[c]) dq(c) = dv(c) = 0;
    const double gap = dq.norm();
    // Threshold: 1e-10 of the rail length, far above round-off of a supported end (0)
    // and far below any displacement that matters.
    const std::vector<double>& st = ck.stations(ck.wheels()[w].rail);
    if (gap > 1e-10 * st.back()) {
      std::ostringstream os;
      os << "wheel " << w << (za == TrackZone::Structure ? " enters" : " leaves") << " the structure at t = " << te
         << " s where the rail end is displaced by " << gap << " m from the rigid "
         << (za == TrackZone::Structure ? "approach" : "exit")
         << " track: the wheel jumps by that much and the fixed track takes its transverse velocity "
         << dv.norm()
         << " m/s (momentum is not conserved there; end the run before the wheel leaves a free structure)";
      if (notes.size() < 50) notes.push_back(os.str());
    }
  }
}

void EntryExitUpdates::add(const ReducedModel& model, const Workspace& before, const Workspace& after, double te,
                           double dW, double lost) {
  int wheel = -1;
  bool enters = false;
  for (int w = 0; w < model.contact().numWheels(); ++w) {
    if (!entersOrLeaves(before, after, w)) continue;
    const bool in = after.stencils[w].zone == TrackZone::Structure;
    (in ? entering : leaving)++;
    if (wheel < 0) wheel = w, enters = in;
  }
  if (wheel < 0) return;
  ++count;
  change += dW;
  dissipated += lost;
  if (wheel_largest < 0 || std::abs(dW) > std::abs(largest)) {
    largest = dW;
    t_largest = te;
    wheel_largest = wheel;
    entering_largest = enters;
  }
}

std::string EntryExitUpdates::note() const {
  if (count == 0) return "";
  std::ostringstream os;
  os << count << " velocity update" << (count == 1 ? "" : "s") << " (momentum-consistent, plastic) where wheels enter"
     << " or leave the structure (" << entering << " entering, " << leaving << " leaving): the kinetic energy changes by "
     << change << " J in all, the largest change " << largest << " J (wheel " << wheel_largest
     << (entering_largest ? " entering" : " leaving") << " at t = " << t_largest << " s); the plastic update dissipates "
     << dissipated << " J of it, the rest is the impulsive work of the prescribed travel (summary.json "
     << "velocity_jumps; docs/theory.md, \"Velocity updates\")";
  return os.str();
}

}  // namespace flextrack::detail
