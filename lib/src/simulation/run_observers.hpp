#pragma once
// The observers that make the columns of simulate()'s output rows (observers.hpp): probes and
// wheel forces, the momentum balance, the energy balance (which also stops a fixed-step run
// whose balance shows growth). simulate() puts them first in every run, in this order, so
// that the columns read t, tau, s, probes, wheel forces, momentum, energy.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "flextrack/algorithm/section_forces.hpp"
#include "simulation/energy_balance.hpp"
#include "flextrack/simulation/observers.hpp"
#include "simulation/momentum.hpp"
#include "simulation/run_setup.hpp"

namespace flextrack::detail {

/// Probe values (fixed linear functionals of the state, run_setup.hpp; section forces by mode
/// acceleration, section_forces.hpp) and, with
/// run.wheel_forces, the contact force of each wheel per axis and its zone (on_wK); with a
/// track irregularity the profile under each wheel (r_wK, and r_lat_wK with a lateral one).
class ProbeColumns final : public RunObserver {
 public:
  /// @throws std::invalid_argument naming output.probes[j] (probeRows).
  ProbeColumns(const ReducedModel& model, const RunSpec& run);
  void addColumns(const ReducedModel& model, const RunSpec& run, std::vector<std::string>& columns) override;
  void fill(const RunState& x, Eigen::Ref<Eigen::VectorXd> own) override;
  /// False when every column is a functional of eta_1 alone (structure displacements,
  /// velocities, accelerations; no section force, wheel force or profile column).
  bool readsWheelState() const override { return wheel_state_; }

 private:
  const ReducedModel& model_;
  std::vector<std::string> names_;
  std::vector<ProbeRows> rows_;
  bool wheel_forces_;
  // The contact normal n of contactNormal(): with it each wheel's normal force N_wK = F_c . n
  // (> 0 in compression) is a column; zero without gravity (no normal, no such column).
  Eigen::Vector3d normal_ = Eigen::Vector3d::Zero();
  std::unique_ptr<SectionForces> sections_;  // the section-force probes, in probe order (or null)
  Eigen::VectorXd section_values_;
  bool profile_vertical_ = false, profile_lateral_ = false;  // track irregularity columns
  Eigen::VectorXd q2b_el_;  // n_c: wheel displacements relative to the rigid travel
  bool wheel_state_ = true;  // some column reads x.ws or x.rec (readsWheelState)
};

/// Linear and angular momentum of both bodies and the angular-momentum balance
/// L - L0 - integral of dL/dt - jumps at the rail ends (momentum.hpp).
class MomentumObserver final : public RunObserver {
 public:
  explicit MomentumObserver(const ReducedModel& model);
  void addColumns(const ReducedModel& model, const RunSpec& run, std::vector<std::string>& columns) override;
  void start(const RunState& x) override;
  bool advance(const RunState& x) override;
  void restart(const RunState& x) override;
  void beforeSwitch(const RunState& x) override;
  void afterSwitch(const RunState& x, const SwitchEvent& e) override;
  void fill(const RunState& x, Eigen::Ref<Eigen::VectorXd> own) override;
  /// RunResult::momentum_residual_max, momentum_scale, momentum_roundoff.
  void finish(RunResult& result) override;

 private:
  MomentumBalance mom_;
  int n_lin_, n_ang_;
  // L0, the integral of dL/dt (trapezoidal, on the power grid), the jumps where a wheel enters
  // or leaves the structure (the fixed track's impulse), the torque at the last sample.
  Eigen::VectorXd L0_, L_torque_, L_jump_, tau_prev_, tau_now_, L_before_, L_after_;
  // The balance's scale per axis: the integral of the torque terms' magnitudes, the jumps'
  // magnitudes, max |L - L0|; the gross torque at the last sample; L at the step.
  Eigen::VectorXd gross_impulse_, gross_jump_, dL_max_, gross_prev_, gross_now_, L_now_;
  double t_prev_ = 0, residual_max_ = 0, L_max_ = 0;
};

/// The energy balance (energy_balance.hpp) on the power grid; with run.energy its columns
/// E, W_drive, W_jumps, E_residual. Checked at every output row whether or not the columns are
/// written: a fixed-step run whose residual grows past half the energy scale is stopped.
class EnergyObserver final : public RunObserver {
 public:
  EnergyObserver(const ReducedModel& model, const RunSpec& run, bool fixed);
  void addColumns(const ReducedModel& model, const RunSpec& run, std::vector<std::string>& columns) override;
  void start(const RunState& x) override;
  bool advance(const RunState& x) override;
  void restart(const RunState& x) override;
  void afterSwitch(const RunState& x, const SwitchEvent& e) override;
  void fill(const RunState& x, Eigen::Ref<Eigen::VectorXd> own) override;
  bool record(const RunState& x, const Eigen::VectorXd& row) override;
  std::string stopMessage() const override { return energy_.growthMessage(); }
  /// It reads rec's energies, which the event-driven moving-force walk fills at every row.
  bool readsWheelState() const override { return false; }
  /// Works over (t_prev, t] from a quadrature of the walk (EnergyBalance::addWork); the
  /// event-driven walk calls no advance().
  void addWork(double t, double drive, double load, double damp) { energy_.addWork(t, drive, load, damp); }
  void finish(RunResult& result) override;

 private:
  EnergyBalance energy_;
  bool columns_;
  double residual_ = 0;
};

}  // namespace flextrack::detail
