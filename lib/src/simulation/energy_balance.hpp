#pragma once
// The energy balance of a run (docs/theory.md, "Energy balance"): the works of the drive, the
// loads and the damping integrated by the trapezoidal rule on the power grid (every step the
// integrator takes), the work of the velocity updates, the residual E - E0 - (W_drive + W_loads - W_damp + W_jumps), its scale
// and the growth stop. simulate() feeds it the recovered state; nothing here allocates per step.

#include <string>

#include "flextrack/track/motion.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "flextrack/algorithm/recover.hpp"

namespace flextrack::detail {

/// A velocity update matters (is counted and noted) when its energy effect, |Delta KE| plus
/// its plastic loss, exceeds this share of the kinetic energy (the travel's included): below
/// it the update is the round-off of its own solve (cond(M0) x 1e-16 ~ 1e-12 on the scenes).
constexpr double kJumpEnergyShare = 1e-9;
/// A run whose energy balance residual exceeds this share of its scale (energy_balance_max) is
/// noted: see EnergyBalance::finish.
constexpr double kEnergyBalanceWarning = 1e-2;

class EnergyBalance {
 public:
  /// `fixed`: generalized-alpha or Newmark, the methods the growth stop applies to (every
  /// method's powers are integrated on its steps).
  EnergyBalance(const ReducedModel& model, const MotionProfile& motion, double t_start, double t_end, bool fixed);

  /// The state at t0: E0 and the powers the first interval starts from.
  void start(double t0, const Recovered& rec);
  /// Trapezoidal rule on the powers over (t_prev, t]; rec is the state at t.
  void accumulate(double t, const Recovered& rec);
  /// After an event (s'' or the contact changed): the powers the next interval starts from.
  void restart(const Recovered& rec);
  /// Works over (t_prev, t] integrated elsewhere (the event-driven moving-force walk's
  /// quadrature on the closed form, moving_force_energy.hpp): added as they are.
  void addWork(double t, double drive, double load, double damp);
  /// A velocity update: the kinetic energy before and after it, and the loss it reports.
  void jump(double kinetic_before, double kinetic_after, double dissipated);

  /// E - E0 - (W_drive + W_loads - W_damp + W_jumps) for the state rec.
  double residual(const Recovered& rec) const;
  /// Book a recorded sample at time t: scales and the largest residual. Returns false (and sets
  /// growthMessage()) when the residual exceeds half the growth scale of a fixed-step run.
  bool check(double t, long steps, const Recovered& rec);

  double driveWork() const { return W_drive_; }
  double jumpWork() const { return W_jump_; }
  const std::string& growthMessage() const { return growth_message_; }

  /// energy_balance_max (relative to energy_scale), energy_scale, vibration_energy_max,
  /// work_jumps, jump_dissipation, and the note on the jumps' work when it matters.
  void finish(RunResult& res) const;

 private:
  const MotionProfile& motion_;
  bool fixed_;
  double m_travel_ = 0;  // the vehicle's mass along the track, p_s^T Mcc p_s
  double sd0_ = 0;       // s' at the start
  // Floor of the growth bound: the travel's kinetic energy 1/2 m v_max^2, so that the onset of
  // a run from rest, where every energy is tiny, is not taken for growth.
  double E_floor_ = 0;
  double E_round_ = 0;  ///< max over the run of |E|, |E0| and the vibration energy (round-off scale)
  double E0_ = 0, W_drive_ = 0, W_load_ = 0, W_damp_ = 0, W_jump_ = 0, dissipated_ = 0;
  double ke_max_ = 0;  // largest kinetic energy at a velocity update [J]
  double P_prev_ = 0, Pd_prev_ = 0, Pl_prev_ = 0, t_prev_ = 0;
  // E_growth_: the growth stop's scale (total energies and works, the travel included, so that
  // it does not fire on the exchange of a large travel energy); scale_: the balance's.
  double E_growth_ = 0, scale_ = 0, vibration_max_ = 0, residual_max_ = 0;
  std::string growth_message_;
};

}  // namespace flextrack::detail
