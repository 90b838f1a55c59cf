#pragma once
// Lift-off detection: the contact is bilateral, so a wheel whose normal force
// turns tensile is being pulled onto its rail. This observer finds the first such instant on
// the power grid (every step's end) and at the interior stages of collocation steps, reports
// it (RunResult::lift_off, a note) and, with on_lift_off = "stop", ends the run there.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flextrack/simulation/observers.hpp"
#include "flextrack/simulation/simulation.hpp"

namespace flextrack::detail {

/// Whether recover()'s contact force F_c is the same at every state and time of a run on
/// `model`: no contact blocks and no vehicle modes (moving forces, whose F_c is f2c plus the
/// axle weights), no load with a time function.
bool constantContactForce(const ReducedModel& model);

class LiftOffObserver final : public RunObserver {
 public:
  void begin(const ReducedModel& model, const RunSpec& run, const std::vector<std::string>& columns) override;
  void start(const RunState& x) override;
  bool advance(const RunState& x) override;
  void restart(const RunState& x) override { take(x); }
  /// The stages of a collocation step are checked as the steps' ends are.
  bool wantsStages() const override { return found_.checked; }
  bool stage(const RunState& x) override { return advance(x); }
  void afterSwitch(const RunState& x, const SwitchEvent&) override { take(x); }
  std::string stopMessage() const override { return message_; }
  bool readsWheelState() const override { return false; }  // no fill() or record()
  void finish(RunResult& result) override;

 private:
  double normal(const RunState& x, int k) const;
  // The normal forces at x become the previous samples (after an event: the force may jump).
  void take(const RunState& x);
  // Check the forces at x against the previous samples; true on the first lift-off.
  bool check(const RunState& x);

  const MotionProfile* motion_ = nullptr;
  LiftOffPolicy policy_ = LiftOffPolicy::Warn;
  Eigen::Vector3d n_ = Eigen::Vector3d::Zero();
  int dim_ = 2, nw_ = 0;
  // The contact force cannot change during the run (constantContactForce): its check at the
  // start is the whole check.
  bool constant_ = false;
  Eigen::VectorXd N_prev_;  // per wheel, at t_prev_
  double t_prev_ = 0;
  LiftOff found_;
  std::string message_;
};

}  // namespace flextrack::detail
