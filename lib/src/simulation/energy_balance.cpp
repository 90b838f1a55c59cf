#include "simulation/energy_balance.hpp"
#include "flextrack/algorithm/recover.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace flextrack::detail {

EnergyBalance::EnergyBalance(const ReducedModel& model, const MotionProfile& motion, double t_start, double t_end,
                             bool fixed)
    : motion_(motion), fixed_(fixed) {
  m_travel_ = model.pdir().dot(model.MccP());
  sd0_ = motion.sDot(t_start);
  double vmax = 0;
  std::vector<double> ts = motion.breakpoints(t_start, t_end);
  for (int i = 0; i <= 200; ++i) ts.push_back(t_start + (t_end - t_start) * i / 200);
  for (double t : ts) vmax = std::max(vmax, std::abs(motion.sDot(t)));
  E_floor_ = 0.5 * m_travel_ * vmax * vmax;
  // A moving force carries no mass (ModelSpec::moving_force): the travel's kinetic energy is no
  // scale then, but the strain energy the loads on the wheels can put into the structure is.
  // It is at most 1/2 F^2 max_d sum_j phi_1(d, j)^2 / lambda_j, F the sum of |load| over the
  // wheels' DOFs and d over the rail DOFs (the largest static deflection per unit load, from the
  // kept flexible modes). The first steps of a load entering the structure integrate its power
  // with an error of the order of the energy itself (the trapezoidal rule on a power rising from
  // 0): below this scale a residual means no growth.
  const Eigen::MatrixXd& phib = model.phi1b();
  const Eigen::VectorXd& lam = model.structureModes().lambda;
  double flex = 0;
  for (Eigen::Index d = 0; d < phib.rows(); ++d) {
    double f = 0;
    for (Eigen::Index j = 0; j < phib.cols() && j < lam.size(); ++j)
      if (lam[j] > 0) f += phib(d, j) * phib(d, j) / lam[j];
    flex = std::max(flex, f);
  }
  double F = model.f2c().cwiseAbs().sum();  // the vehicle's gravity, and its nodal loads (a moving force's weights)
  for (const NodalLoad& l : model.spec().loads)
    if (l.body == NodalLoad::Body::Vehicle) F += std::abs(l.value);
  E_floor_ = std::max(E_floor_, 0.5 * F * F * flex);
}

void EnergyBalance::start(double t0, const Recovered& rec) {
  E0_ = rec.kinetic + rec.potential;
  t_prev_ = t0;
  restart(rec);
}

void EnergyBalance::restart(const Recovered& rec) {
  P_prev_ = rec.drive_power;
  Pl_prev_ = rec.load_power;
  Pd_prev_ = rec.damping_power;
}

void EnergyBalance::accumulate(double t, const Recovered& rec) {
  const double h = t - t_prev_;
  t_prev_ = t;
  W_drive_ += 0.5 * h * (P_prev_ + rec.drive_power);
  W_load_ += 0.5 * h * (Pl_prev_ + rec.load_power);
  W_damp_ += 0.5 * h * (Pd_prev_ + rec.damping_power);
  restart(rec);
}

void EnergyBalance::addWork(double t, double drive, double load, double damp) {
  t_prev_ = t;
  W_drive_ += drive;
  W_load_ += load;
  W_damp_ += damp;
}

void EnergyBalance::jump(double kinetic_before, double kinetic_after, double dissipated) {
  W_jump_ += kinetic_after - kinetic_before;
  dissipated_ += dissipated;
  ke_max_ = std::max({ke_max_, kinetic_before, kinetic_after});
}

double EnergyBalance::residual(const Recovered& rec) const {
  const double E = rec.kinetic + rec.potential;
  return (E - E0_) - (W_drive_ + W_load_ - W_damp_ + W_jump_);
}

bool EnergyBalance::check(double t, long steps, const Recovered& rec) {
  const double E = rec.kinetic + rec.potential;
  const double r = std::abs(residual(rec));
  E_growth_ = std::max({E_growth_, std::abs(E - E0_), std::abs(W_drive_), std::abs(W_damp_), rec.kinetic});
  vibration_max_ = std::max(vibration_max_, rec.vibration);
  // The drive's work beyond the change of the travel's kinetic energy: what it exchanges with
  // the vibration (and gravity), the travel itself left out.
  const double sd = motion_.sDot(t);
  const double W_exchanged = W_drive_ - 0.5 * m_travel_ * (sd * sd - sd0_ * sd0_);
  scale_ = std::max({scale_, rec.vibration, std::abs(W_damp_), std::abs(W_load_), std::abs(W_jump_),
                     std::abs(W_exchanged)});
  // The balance is checked whether or not its columns are written: a run with "energy": false
  // must not be trusted more than one with them.
  residual_max_ = std::max(residual_max_, r);
  // Growth bound (generalized-alpha and Newmark): the powers are integrated every step, so an
  // energy balance off by more than half the energy scale means the solution is growing (an
  // unstable step) - stop instead of writing numbers that look right.
  // Below the round-off of E itself no residual means growth: a vehicle parked in static
  // equilibrium has E - E0 and every work term at round-off, and so the bound above (made of
  // them, and of 1/2 m v_max^2 = 0). E and E0 are sums of the dot products of Recovered over at
  // most n = m1 + m2 + n_c terms, each off by at most n eps of its terms' magnitude, which at
  // static equilibrium is about 3 |E| (strain = half the work of the weights); with n up to a
  // few hundred that is below 1e3 eps max(|E|, |E0|, the vibration energy).
  E_round_ = std::max({E_round_, std::abs(E), std::abs(E0_), rec.vibration});
  constexpr double kRoundoff = 1e3 * std::numeric_limits<double>::epsilon();
  if (fixed_ && r > std::max(0.5 * std::max(E_growth_, E_floor_), kRoundoff * E_round_)) {
    std::ostringstream os;
    os << "energy balance violated at t = " << t << " s (step " << steps << "): residual " << r
       << " J against an energy scale of " << E_growth_
       << " J; the integration is unstable or the step is too large for the modes kept";
    growth_message_ = os.str();
    return false;
  }
  return true;
}

void EnergyBalance::finish(RunResult& res) const {
  res.energy_scale = scale_;
  res.vibration_energy_max = vibration_max_;
  res.energy_balance_max = scale_ > 0 ? residual_max_ / scale_ : residual_max_;
  res.work_jumps = W_jump_;
  res.jump_dissipation = dissipated_;
  // A balance that does not close: the consistent model closes it to second order in the step,
  // 1e-6 to 2e-4 of its scale at the reference scenes' steps, and a dropped term of Eq. (62)
  // leaves 5e-2 at any step (docs/theory.md, "Energy balance"); 1e-2 lies between.
  if (res.energy_balance_max > kEnergyBalanceWarning) {
    std::ostringstream os;
    os << "the energy balance closes only to " << res.energy_balance_max << " of its scale (" << scale_
       << " J; E_residual in history.csv): the step does not resolve the modes the run excites (generalized-alpha "
          "then dissipates them), or the model misses a term; halve integrator.dt: a consistent model's residual "
          "falls 4 times";
    res.notes.push_back(os.str());
  }
  // The work of the velocity updates against the vibration, stated when it matters: more than
  // 1e-3 of the peak vibration energy (the energy balance itself is closed to ~1e-6 of it at the
  // scenes' steps, so such a share is the update's, not round-off or truncation), and above the
  // round-off of the kinetic energy (an axially soft beam has next to no vibration energy to
  // compare with). The run's own note counts the updates and their losses; this one is only for
  // updates at element boundaries or profile kinks, where the jump of G_s is an artefact of the
  // axial interpolation (the updates where wheels enter or leave are the physics of the model).
  const double share = std::max(std::abs(W_jump_), dissipated_);
  if (res.velocity_jumps == 0 || !(share > 1e-3 * vibration_max_) || !(share > kJumpEnergyShare * ke_max_)) return;
  const auto inner = std::count_if(res.velocity_jump_events.begin(), res.velocity_jump_events.end(),
                                   [](const VelocityJumpEvent& e) { return e.wheel < 0; });
  if (inner == 0) return;
  std::ostringstream os;
  os << "the velocity updates changed the kinetic energy by W_jumps = " << W_jump_ << " J, "
     << 100 * share / vibration_max_ << " % of the peak vibration energy, and " << inner
     << " of them are at element boundaries or profile kinks (at an element boundary the jump of G_s is an "
        "artefact of the axial interpolation) (docs/theory.md, \"Velocity updates\")";
  res.notes.push_back(os.str());
}

}  // namespace flextrack::detail
