// ReducedSystem's StructuredSolve (stepper.hpp): Eq. (62) at s(t) solved in its arrow
// structure (algorithm/arrow_solve.hpp; docs/theory.md, "Structured solve of the step"),
// without the n x n matrices of evaluate().

#include <limits>
#include <string>

#include "flextrack/algorithm/evaluate.hpp"
#include "model/reduced_model_detail.hpp"
#include "simulation/stepper.hpp"

namespace flextrack::detail {

class ReducedSystem::Structured final : public StructuredSolve {
 public:
  Structured(ReducedSystem& sys, const TermSet& terms) : sys_(sys), solver_(sys.model_, terms) {}

  // The wheels' rows B, B_s, B_ss and F at s(t) (evaluateContact, evaluateLoad), not the blocks
  // of M0, C, K: the workspace's matrix version is set to -1 (not those of this s), which
  // evaluateReusing recomputes. The observers that read the workspace (Stepper::sample via
  // evaluatedAt) need B and F only.
  long evaluate(double t, Eigen::Ref<Eigen::VectorXd> F) override {
    ReducedSystem& y = sys_;
    const double s = y.motion_.s(t);
    y.held_ = false;
    if (!y.onTrack(t, s)) {
      F.setConstant(std::numeric_limits<double>::quiet_NaN());
      return -1;
    }
    Workspace& ws = y.ws_;
    evaluateRows(y.model_, ws, s, y.motion_.sDot(t), y.sDdot(t), t, y.side);
    F = ws.F;
    solver_.bind(ws);
    y.held_ = t != y.left_limit_at;
    y.held_t_ = t;
    y.held_side_ = y.side;
    // The versions of ReducedSystem::evaluateVersioned: 0 without contact matrices (moving
    // forces), 1 with none of the wheels on the structure (B = 0), else those of this s only.
    if (!ws.contact_matrices) return 0;
    return solver_.rowsOnStructure() == 0 ? 1 : y.next_version_++;
  }
  void multiply(double cm, const Eigen::VectorXd& a, double cc, const Eigen::VectorXd& v, double ck,
                const Eigen::VectorXd& d, Eigen::VectorXd& y) override {
    solver_.multiply(cm, a, cc, v, ck, d, y);
  }
  bool factor(int slot, double cm, double a, double b) override { return solver_.factor(slot, cm, a, b); }
  void solve(int slot, const Eigen::VectorXd& rhs, Eigen::VectorXd& x) override { solver_.solve(slot, rhs, x); }
  std::string describe() const override {
    const ReducedModel& m = sys_.model_;
    std::string text = "arrow-structured solve (Schur complement on the m1 = " + std::to_string(m.m1()) + " modes";
    if (m.m2() > 0) text += ", the vehicle block of m2 = " + std::to_string(m.m2()) + " factorized once per step length";
    return text + ")";
  }

 private:
  ReducedSystem& sys_;
  ArrowSolver solver_;
};

// The structured solve where it covers the model and pays: a dense LU of the n = m1 + m2
// system costs (2/3) n^3 a step, the structured one (2/3) m1^3 for the Schur complement and
// O(m2^2) for the vehicle block (its LU kept); with n_c + m2 <= m1 (a few wheels, no vehicle
// modes: a moving mass) the dense n x n matrices are as small as the modal block and the dense
// path is kept. Without contact blocks (moving forces) the dense matrices are constant and
// factorized once (evaluateVersioned): nothing to gain either.
std::unique_ptr<StructuredSolve> ReducedSystem::makeStructured(ReducedSystem& sys, const TermSet& terms) {
  const ReducedModel& model = sys.model_;
  if (!ArrowSolver::covers(model, terms)) return nullptr;
  if (model.nc() + model.m2() <= model.m1() || !sys.ws_.contact_matrices) return nullptr;
  return std::make_unique<Structured>(sys, terms);
}

}  // namespace flextrack::detail
