#include "simulation/run_observers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include "common/text_detail.hpp"

namespace flextrack::detail {
namespace {

}  // namespace

// ---- probes and wheel forces

ProbeColumns::ProbeColumns(const ReducedModel& model, const RunSpec& run)
    : model_(model), wheel_forces_(run.wheel_forces) {
  rows_ = probeRows(model, run, names_);
  const int nw = model.contact().numWheels();
  if (wheel_forces_)
    for (int k = 0; k < nw; ++k)
      for (int c = 0; c < model.dim(); ++c) names_.push_back("F_w" + std::to_string(k) + "_" + kAxisNames[c] + " [N]");
  if (wheel_forces_)  // 1: wheel k on the structure (F_wk is on it), 0: on the rigid track
    for (int k = 0; k < nw; ++k) names_.push_back("on_w" + std::to_string(k) + " [-]");
  // Each wheel's normal force, the sign convention of the summary's lift-off and of a sweep's
  // "min wheel normal force" named in the column (the F_w columns are global components).
  if (wheel_forces_) normal_ = contactNormal(model);
  if (normal_.squaredNorm() > 0)
    for (int k = 0; k < nw; ++k) names_.push_back(normalForceColumn(k));
  // Track irregularity: the profile under each wheel, r_wK (vertical) and r_lat_wK (lateral).
  if (const TrackIrregularity* ti = model.irregularity()) {
    profile_vertical_ = true;
    for (const RailIrregularity& r : ti->rails) profile_lateral_ = profile_lateral_ || static_cast<bool>(r.lateral);
    for (int k = 0; k < nw; ++k) names_.push_back("r_w" + std::to_string(k) + " [m]");
    if (profile_lateral_)
      for (int k = 0; k < nw; ++k) names_.push_back("r_lat_w" + std::to_string(k) + " [m]");
  }
  q2b_el_ = Eigen::VectorXd::Zero(model.nc());
  std::vector<std::string> section_names;
  std::vector<Section> sections = probeSections(model.contact(), model.spec().structure, run.probes, &section_names);
  if (!sections.empty()) {
    sections_ = std::make_unique<SectionForces>(model, std::move(sections), section_names, run.stiffness);
    section_values_ = Eigen::VectorXd::Zero(sections_->size());
  }
  wheel_state_ = sections_ || wheel_forces_ || normal_.squaredNorm() > 0 || profile_vertical_;
  for (const ProbeRows& r : rows_) wheel_state_ = wheel_state_ || !r.rc.isZero(0.0) || r.r1_s.size() > 0;
}

void ProbeColumns::addColumns(const ReducedModel&, const RunSpec&, std::vector<std::string>& columns) {
  columns.insert(columns.end(), names_.begin(), names_.end());
}

void ProbeColumns::fill(const RunState& x, Eigen::Ref<Eigen::VectorXd> own) {
  const int m1 = model_.m1(), m2 = model_.m2(), nc = model_.nc();
  int c = 0;
  if (wheel_state_) q2b_el_ = x.rec.q2b - x.ws.s * model_.pdir();  // else rc = 0: no share
  if (sections_) sections_->evaluate(x.ws, x.rec, x.eta_dot, x.eta_ddot, x.t, section_values_);
  int section = 0;
  for (const ProbeRows& r : rows_) {
    switch (r.quantity) {
      case Probe::Quantity::BendingMoment:
      case Probe::Quantity::ShearForce:
      case Probe::Quantity::Reaction:
        own(c++) = section_values_(section++);
        break;
      // Without wheel state every rc is zero and r1_s empty: the rows of eta alone.
      case Probe::Quantity::Displacement:  // the vehicle's relative to the rigid travel
        own(c++) = !wheel_state_ ? r.r1.dot(x.eta.head(m1)) + r.rn.dot(x.eta.tail(m2))
                                 : r.r1.dot(x.eta.head(m1)) + r.rc.dot(q2b_el_) + r.rn.dot(x.eta.tail(m2)) +
                                       (r.r1_s.size() > 0 ? x.ws.s * r.r1_s.dot(x.eta.head(m1)) : 0.0);
        break;
      case Probe::Quantity::Velocity:  // absolute: q_2b' includes s' p_s
        own(c++) = !wheel_state_ ? r.r1.dot(x.eta_dot.head(m1)) + r.rn.dot(x.eta_dot.tail(m2))
                                 : r.r1.dot(x.eta_dot.head(m1)) + r.rc.dot(x.rec.q2b_dot) + r.rn.dot(x.eta_dot.tail(m2));
        break;
      case Probe::Quantity::Acceleration:  // absolute: q_2b'' includes s'' p_s
        own(c++) = !wheel_state_
                       ? r.r1.dot(x.eta_ddot.head(m1)) + r.rn.dot(x.eta_ddot.tail(m2))
                       : r.r1.dot(x.eta_ddot.head(m1)) + r.rc.dot(x.rec.q2b_ddot) + r.rn.dot(x.eta_ddot.tail(m2));
        break;
    }
  }
  const int nw = model_.contact().numWheels();
  if (wheel_forces_) {
    for (int k = 0; k < nc; ++k) own(c++) = x.rec.contact_force(k);
    for (int k = 0; k < nw; ++k) own(c++) = x.ws.stencils[k].zone == TrackZone::Structure ? 1.0 : 0.0;
  }
  if (normal_.squaredNorm() > 0) {
    const int dim = model_.dim();
    for (int k = 0; k < nw; ++k) {
      double N = 0;  // F_c is the force of the vehicle on the rail: > 0 along n in compression
      for (int a = 0; a < dim; ++a) N += x.rec.contact_force(k * dim + a) * normal_(a);
      own(c++) = N;
    }
  }
  if (profile_vertical_)
    for (int k = 0; k < nw; ++k) own(c++) = x.ws.wheel_r_vertical(k);
  if (profile_lateral_)
    for (int k = 0; k < nw; ++k) own(c++) = x.ws.wheel_r_lateral(k);
}

// ---- momentum

MomentumObserver::MomentumObserver(const ReducedModel& model) : mom_(model) {
  n_lin_ = mom_.numLinear();
  n_ang_ = mom_.numAngular();
  L0_ = Eigen::VectorXd::Zero(n_ang_);
  L_torque_ = L_jump_ = tau_prev_ = tau_now_ = L_before_ = L_after_ = L0_;
  gross_impulse_ = gross_jump_ = dL_max_ = gross_prev_ = gross_now_ = L_now_ = L0_;
}

void MomentumObserver::addColumns(const ReducedModel&, const RunSpec&, std::vector<std::string>& columns) {
  for (const std::string& c : mom_.linearNames()) columns.push_back(c);
  for (const std::string& c : mom_.angularNames()) columns.push_back(c);
  for (const std::string& c : mom_.angularNames()) columns.push_back(c.substr(0, c.find(' ')) + "_residual [N m s]");
}

void MomentumObserver::start(const RunState& x) {
  mom_.angular(x.ws, x.rec, x.eta, x.eta_dot, L0_);
  t_prev_ = x.t;
  restart(x);
}

bool MomentumObserver::advance(const RunState& x) {  // trapezoidal rule on the torques over (t_prev, t]
  const double h = x.t - t_prev_;
  t_prev_ = x.t;
  mom_.torque(x.ws, x.rec, x.eta, x.eta_dot, x.t, tau_now_, &gross_now_);
  L_torque_ += 0.5 * h * (tau_prev_ + tau_now_);
  gross_impulse_ += 0.5 * h * (gross_prev_ + gross_now_);
  tau_prev_ = tau_now_;
  gross_prev_ = gross_now_;
  // The balance at every step, not only at the output rows.
  mom_.angular(x.ws, x.rec, x.eta, x.eta_dot, L_now_);
  for (int k = 0; k < n_ang_; ++k) {
    residual_max_ = std::max(residual_max_, std::abs(L_now_(k) - L0_(k) - L_torque_(k) - L_jump_(k)));
    dL_max_(k) = std::max(dL_max_(k), std::abs(L_now_(k) - L0_(k)));
    L_max_ = std::max(L_max_, std::abs(L_now_(k)));
  }
  return true;
}

// The torque after an event (s'' or the contact changed): the start of the next interval.
void MomentumObserver::restart(const RunState& x) {
  mom_.torque(x.ws, x.rec, x.eta, x.eta_dot, x.t, tau_prev_, &gross_prev_);
}

void MomentumObserver::beforeSwitch(const RunState& x) { mom_.angular(x.ws, x.rec, x.eta, x.eta_dot, L_before_); }

// After the switch point (and its velocity update): a wheel entering or leaving the structure
// takes an impulse from the fixed track, booked as a jump of L.
void MomentumObserver::afterSwitch(const RunState& x, const SwitchEvent& e) {
  mom_.angular(x.ws, x.rec, x.eta, x.eta_dot, L_after_);
  if (e.enters_or_leaves) {
    L_jump_ += L_after_ - L_before_;
    gross_jump_ += (L_after_ - L_before_).cwiseAbs();
  }
  restart(x);
}

void MomentumObserver::fill(const RunState& x, Eigen::Ref<Eigen::VectorXd> own) {
  mom_.linear(x.rec, x.eta_dot, own.segment(0, n_lin_));
  mom_.angular(x.ws, x.rec, x.eta, x.eta_dot, own.segment(n_lin_, n_ang_));
  own.segment(n_lin_ + n_ang_, n_ang_) = own.segment(n_lin_, n_ang_) - L0_ - L_torque_ - L_jump_;
}

void MomentumObserver::finish(RunResult& result) {
  result.momentum_residual_max = residual_max_;
  result.momentum_scale = (gross_impulse_ + gross_jump_ + dL_max_).maxCoeff();
  // L is a sum of dot products over at most m1 + m2 + n_c terms, each off by n eps of its
  // magnitude (as the energy's round-off, energy_balance.cpp): 1e3 eps max |L|.
  result.momentum_roundoff = 1e3 * std::numeric_limits<double>::epsilon() * std::max(L_max_, L0_.cwiseAbs().maxCoeff());
}

// ---- energy

EnergyObserver::EnergyObserver(const ReducedModel& model, const RunSpec& run, bool fixed)
    : energy_(model, *run.motion, run.t_start, run.t_end, fixed), columns_(run.energy) {}

void EnergyObserver::addColumns(const ReducedModel&, const RunSpec&, std::vector<std::string>& columns) {
  if (!columns_) return;
  columns.push_back("E [J]");
  columns.push_back("W_drive [J]");
  columns.push_back("W_jumps [J]");
  columns.push_back("E_residual [J]");
}

void EnergyObserver::start(const RunState& x) { energy_.start(x.t, x.rec); }

bool EnergyObserver::advance(const RunState& x) {
  energy_.accumulate(x.t, x.rec);
  return true;
}

void EnergyObserver::restart(const RunState& x) { energy_.restart(x.rec); }

void EnergyObserver::afterSwitch(const RunState& x, const SwitchEvent& e) {
  if (!e.velocity_update) return;
  energy_.jump(e.kinetic_before, e.kinetic_after, e.dissipated);
  energy_.restart(x.rec);
}

void EnergyObserver::fill(const RunState& x, Eigen::Ref<Eigen::VectorXd> own) {
  residual_ = energy_.residual(x.rec);
  if (!columns_) return;
  own(0) = x.rec.kinetic + x.rec.potential;
  own(1) = energy_.driveWork();
  own(2) = energy_.jumpWork();
  own(3) = residual_;
}

bool EnergyObserver::record(const RunState& x, const Eigen::VectorXd&) {
  if (!std::isfinite(residual_)) return false;
  return energy_.check(x.t, x.steps, x.rec);
}

void EnergyObserver::finish(RunResult& result) { energy_.finish(result); }

}  // namespace flextrack::detail
