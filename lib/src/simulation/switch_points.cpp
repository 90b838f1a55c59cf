#include "simulation/switch_points.hpp"
#include "flextrack/algorithm/recover.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace flextrack::detail {

bool entersOrLeaves(const Workspace& before, const Workspace& after, int w) {
  const TrackZone zb = before.stencils[w].zone, za = after.stencils[w].zone;
  return zb != za && (zb == TrackZone::Structure || za == TrackZone::Structure);
}

SwitchPointTable::SwitchPointTable(const ContactKinematics& ck) {
  std::vector<std::pair<double, double>> all;
  for (int k = 0; k < ck.numWheels(); ++k) {
    const std::vector<double>& stations = ck.stations(ck.wheels()[k].rail);
    const double tol = 1e-12 * stations.back();  // as ContactKinematics::switchPoints
    for (double st : stations) all.emplace_back(st - ck.offset(k), tol);
  }
  std::sort(all.begin(), all.end());
  for (const auto& [v, tol] : all) {
    v_.push_back(v);
    tol_.push_back(tol);
    max_tol_ = std::max(max_tol_, tol);
  }
}

// switchPoints takes, per wheel, the points v = station - offset_k with lo + tol < v <=
// hi + tol, then sorts them and merges those within 1e-12 (1 + |v|). Every such v lies in
// (lo, hi + max_tol] (tol >= 0, and rounding keeps the order of lo + tol and hi + tol), so the
// walk over that stretch of the sorted table meets the same points, already in order; the
// merge is the same.
void SwitchPointTable::find(double s_lo, double s_hi, std::vector<double>& out) const {
  const double lo = std::min(s_lo, s_hi), hi = std::max(s_lo, s_hi);
  out.clear();
  const double last = hi + max_tol_;
  for (auto i = static_cast<std::size_t>(std::upper_bound(v_.begin(), v_.end(), lo) - v_.begin());
       i < v_.size() && v_[i] <= last; ++i)
    if (v_[i] > lo + tol_[i] && v_[i] <= hi + tol_[i]) out.push_back(v_[i]);
  out.erase(std::unique(out.begin(), out.end(), [](double a, double b) { return std::abs(a - b) <= 1e-12 * (1 + std::abs(a)); }),
            out.end());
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

void VelocityUpdateLog::add(const ReducedModel& model, const Workspace& before, const Workspace& after, double te,
                            double jump, double dW, double lost, std::vector<VelocityJumpEvent>& events) {
  VelocityJumpEvent e;
  e.t = te;
  e.jump = jump;
  e.energy_change = dW;
  e.dissipated = lost;
  for (int w = 0; w < model.contact().numWheels(); ++w) {
    if (!entersOrLeaves(before, after, w)) continue;
    const bool in = after.stencils[w].zone == TrackZone::Structure;
    (in ? entering : leaving)++;
    if (e.wheel < 0) e.wheel = w, e.entering = in;
  }
  if (e.wheel >= 0) ++at_ends;
  if (count == 0 || std::abs(dW) > std::abs(largest.energy_change)) largest = e;
  if (count == 0 || jump > largest_jump.jump) largest_jump = e;
  ++count;
  change += dW;
  dissipated += lost;
  if (events.size() < RunResult::kMaxListedJumps) events.push_back(e);
}

namespace {

/// "wheel 3 entering at t = 0.25 s", or "at an element boundary or profile kink at t = ...".
std::string where(const VelocityJumpEvent& e) {
  std::ostringstream os;
  if (e.wheel >= 0) os << "wheel " << e.wheel << (e.entering ? " entering" : " leaving");
  else os << "an element boundary or profile kink";
  os << " at t = " << e.t << " s";
  return os.str();
}

/// An energy change named by its sign: "a fall of 9.02 J", "a rise of 0.3 J", "no change".
std::string energyChange(double dW) {
  std::ostringstream os;
  if (dW < 0) os << "a fall of " << -dW << " J";
  else if (dW > 0) os << "a rise of " << dW << " J";
  else os << "no change";
  return os.str();
}

}  // namespace

// One line for the run: a fall of the kinetic energy is not all loss (the prescribed travel
// does impulsive work at the same update, docs/theory.md, "Velocity updates"), and a rise is
// none: the loss named is the plastic one alone, >= 0.
std::string VelocityUpdateLog::note() const {
  if (count == 0) return "";
  std::ostringstream os;
  os << count << " velocity update" << (count == 1 ? "" : "s") << " (momentum-consistent, plastic): " << at_ends
     << " where wheels enter or leave the structure (" << entering << " entering, " << leaving << " leaving), "
     << count - at_ends << " at element boundaries or profile kinks; kinetic energy: " << energyChange(change)
     << " in all, the largest " << energyChange(largest.energy_change) << " (" << where(largest)
     << "); largest |delta eta'| " << largest_jump.jump << " (" << where(largest_jump)
     << "); plastic loss " << dissipated << " J in all (>= 0), impulsive work of the prescribed travel "
     << change + dissipated << " J; each update in summary.json velocity_jumps.events (docs/theory.md, "
     << "\"Velocity updates\")";
  return os.str();
}

}  // namespace flextrack::detail
