#include "simulation/lift_off.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace flextrack::detail {

// F_c of recover (Eq. 9 projected on phi~2) is the same at every state when no term of it
// depends on the state or the time: no contact blocks (Mcc, Kcc, Dcc, Mnc, Dnc all zero: the
// moving forces of a train, whose F_c is f2c plus the axle weights), no vehicle modes
// (Mnc^T eta_2'' and Dnc^T eta_2') and no load with a time function. A moving force then never
// lifts off after the start, and its normal force is the same at every step.
bool constantContactForce(const ReducedModel& model) {
  return model.Mcc().isZero(0.0) && model.Kcc().isZero(0.0) && model.Dcc().isZero(0.0) && model.Mnc().isZero(0.0) &&
         model.Dnc().isZero(0.0) && model.m2() == 0 && model.shapedLoads().empty();
}

void LiftOffObserver::begin(const ReducedModel& model, const RunSpec& run, const std::vector<std::string>&) {
  motion_ = run.motion.get();
  policy_ = run.on_lift_off;
  n_ = contactNormal(model);
  dim_ = model.dim();
  nw_ = model.contact().numWheels();
  constant_ = constantContactForce(model);
  found_ = LiftOff{};
  found_.checked = n_.squaredNorm() > 0;
  found_.min_normal = std::numeric_limits<double>::infinity();
  N_prev_ = Eigen::VectorXd::Zero(nw_);
}

double LiftOffObserver::normal(const RunState& x, int k) const {
  double N = 0;  // F_c is the force of the vehicle on the rail: > 0 along n in compression
  for (int c = 0; c < dim_; ++c) N += x.rec.contact_force(k * dim_ + c) * n_(c);
  return N;
}

void LiftOffObserver::take(const RunState& x) {
  if (!found_.checked || constant_) return;
  for (int k = 0; k < nw_; ++k) N_prev_(k) = normal(x, k);
  t_prev_ = x.t;
}

void LiftOffObserver::start(const RunState& x) {
  if (!found_.checked) return;
  // A wheel tensile at the start lifts off at t0.
  for (int k = 0; k < nw_; ++k) N_prev_(k) = std::max(0.0, normal(x, k));
  t_prev_ = x.t;
  check(x);
}

bool LiftOffObserver::check(const RunState& x) {
  bool first = false;
  for (int k = 0; k < nw_; ++k) {
    const double N = normal(x, k);
    found_.min_normal = std::min(found_.min_normal, N);
    if (found_.detected || !(N < 0)) continue;
    // The sign change between the previous sample (compressive, or zero) and this one: linear
    // interpolation; the previous sample already tensile (after an event) gives its time.
    const double Np = N_prev_(k);
    const double t = Np >= 0 && x.t > t_prev_ ? t_prev_ + (x.t - t_prev_) * Np / (Np - N) : t_prev_;
    found_.detected = true;
    found_.wheel = k;
    found_.t = t;
    found_.s = motion_->s(t);
    found_.on_structure = x.ws.stencils[k].zone == TrackZone::Structure;
    first = true;
  }
  take(x);
  return first;
}

bool LiftOffObserver::advance(const RunState& x) {
  // A constant F_c: start() has checked it, and each later check would find the same forces
  // (a wheel tensile at the start is detected there, and a detected lift-off is not reported
  // again), so it is skipped.
  if (!found_.checked || constant_) return true;
  if (!check(x) || policy_ != LiftOffPolicy::Stop) return true;
  std::ostringstream os;
  os << "lift-off: the normal contact force of wheel " << found_.wheel << " turned tensile at t = " << found_.t
     << " s (s = " << found_.s << " m); contact.on_lift_off is \"stop\"";
  message_ = os.str();
  return false;
}

void LiftOffObserver::finish(RunResult& result) {
  if (!std::isfinite(found_.min_normal)) found_.min_normal = 0;
  result.lift_off = found_;
  if (!found_.detected) return;
  std::ostringstream os;
  os << "lift-off: the normal contact force of wheel " << found_.wheel << " turns tensile at t = " << found_.t
     << " s (s = " << found_.s << " m, the wheel on " << (found_.on_structure ? "the structure" : "the rigid track")
     << "; lowest normal force of the run " << found_.min_normal
     << " N): the contact is bilateral, so from there on the rail pulls the wheel down and the results are not "
        "those of a real vehicle, which would leave the rail (contact.on_lift_off: \""
     << (policy_ == LiftOffPolicy::Stop ? "stop" : "warn") << "\")";
  result.notes.push_back(os.str());
}

}  // namespace flextrack::detail
