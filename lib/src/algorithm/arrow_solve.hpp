#pragma once
/// @file
/// Private header: Eq. (62) as an arrow-structured system, solved without forming its n x n
/// matrices (docs/theory.md, "Structured solve of the step").
///
/// In the modal coordinates of both bodies (eta = [eta_1; eta_2], m1 + m2) the structure's block
/// is diagonal but for the wheels' rows, and the vehicle's block is constant:
///   S = cm M0 + a C + b K = [S11(s)  S12(s); S21(s)  S22],
///   S11 = diag(cm + a D1 + b Lambda_1) + B^T (Mcc X_m + Dcc X_d + b Kcc B),
///   S12 = B^T P,  P = (cm Mnc + a Dnc)^T,   S21 = Mnc X_m + Dnc X_n,
///   S22 = cm I + a Dnn + b Lambda_2                                  (constant along s),
/// with the wheels' row combinations (Eqs. (51)-(57), each term only where evaluate() has it)
///   X_m = cm B + a 2 s' B_s + b (s'' B_s + s'^2 B_ss),  X_d = a B + b s' B_s  (X_n: X_d with
///   the Dnc coupling's switch). Only the rows of the wheels on the structure are non-zero
/// (J, n_J of them; B = 0 on the rigid approach and exit track), so the Schur complement on
/// the modal block,
///   Sigma = S11 - S12 S22^-1 S21 = diag(...) + B_J^T [(Mcc - H_m)_JJ X_m + Dcc_JJ X_d
///           - (H_d)_JJ X_n + b Kcc_JJ B_J],   H_m = P S22^-1 Mnc, H_d = P S22^-1 Dnc,
/// costs O(n_J^2 m1 + n_J m1^2 + m1^3) a step once S22's LU and H_m, H_d (n_c x n_c) are kept
/// for the coefficients (cm, a, b): whatever the length of the train, a step costs the axles
/// on the structure and one m2 solve with S22's LU. Requires the low-rank form's conditions
/// (hasLowRankForm: D1 diagonal) and no free rotation (its s'' K_rot is dense).

#include <Eigen/Core>
#include <Eigen/LU>
#include <vector>

#include "flextrack/model/term_set.hpp"
#include "flextrack/model/workspace.hpp"
#include "flextrack/track/side.hpp"

namespace flextrack {
class ReducedModel;
}

namespace flextrack::detail {

/// evaluateContact and evaluateLoad at (s, s', s'', t) on `side`: the wheels' rows B, B_s, B_ss,
/// s', s'' and F, not the blocks of M0, C, K (ws.matrix_version = -1: not those of this s, so
/// evaluateReusing recomputes them). What the structured solve and the recovery read.
void evaluateRows(const ReducedModel& model, Workspace& ws, double s, double s_dot, double s_ddot, double t, Side side);

class ArrowSolver {
 public:
  /// Number of factorization slots (solve() and factor() name one).
  static constexpr int kSlots = 3;
  /// true when the structured form holds for this model and these terms.
  static bool covers(const ReducedModel& model, const TermSet& terms);
  /// Sizes every buffer (no allocation afterwards). Requires covers(model, terms).
  ArrowSolver(const ReducedModel& model, const TermSet& terms);
  /// Take the wheels' rows of B, B_s, B_ss on the structure and s', s'' from `ws` (after
  /// evaluateContact at s, with ws.s_dot, ws.s_ddot set). The slots' Sigma are stale after it.
  void bind(const Workspace& ws);
  /// y = cm M0 a + cc C v + ck K d at the bound s (n each). O(n_J (m1 + m2) + m2^2).
  void multiply(double cm, const Eigen::VectorXd& a, double cc, const Eigen::VectorXd& v, double ck,
                const Eigen::VectorXd& d, Eigen::VectorXd& y);
  /// Factor S = cm M0 + a C + b K at the bound s into `slot`; false when S22 or Sigma is
  /// singular or not finite (solve() then gives NaN).
  bool factor(int slot, double cm, double a, double b);
  /// x = S^-1 rhs with the factor of `slot` (rhs and x distinct, n).
  void solve(int slot, const Eigen::VectorXd& rhs, Eigen::VectorXd& x);
  /// Wheel rows on the structure at the bound s.
  int rowsOnStructure() const { return nj_; }
  /// velocityJump (flextrack/algorithm/velocity_jump.hpp) with M0 of the structured form at
  /// `after` (bound here; factor slot 0 holds M0 afterwards): the same update and dissipated
  /// energy to round-off, without the n x n M0 and its LDLT.
  double velocityJump(const Workspace& before, const Workspace& after, double s_dot, const Eigen::VectorXd& eta,
                      Eigen::VectorXd& eta_dot);

 private:
  // The constants of one coefficient set (cm, a, b): S22's LU, P^T, S22^-1 Mnc, S22^-1 Dnc, H_m, H_d.
  struct Vehicle {
    bool valid = false, ok = false;
    double cm = 0, a = 0, b = 0;
    Eigen::PartialPivLU<Eigen::MatrixXd> lu;
    Eigen::MatrixXd S22, Pt, Zm, Zd, Hm, Hd;
  };
  struct Slot {
    Vehicle veh;
    bool ok = false;
    Eigen::PartialPivLU<Eigen::MatrixXd> lu;  // Sigma, m1 x m1
    int nj = 0;                               // n_J and B_J at the factor
    Eigen::MatrixXd sigma, Xm, Xn, B;         // Sigma; the n_J x m1 row combinations; B_J
    Eigen::MatrixXd HmJ, HdJ, PtJ, ZmJ, ZdJ;  // the vehicle's constants at the rows J
  };
  void factorVehicle(Vehicle& v, double cm, double a, double b);
  /// The coefficient of each term of Eqs. (51)-(57) at the bound s' and s''.
  struct Coefficients {
    double md = 0, kb = 0, kg = 0, ka = 0;  // 2 s', s'', s'^2, s' where the term is on, else 0
    bool vcd = false, vd = false, vdc = false, sd = false;
  };

  const ReducedModel& model_;
  int m1_, m2_, nc_, nr_;
  Coefficients k_;
  int nj_ = 0;
  std::vector<int> rows_;               // J, the contact rows on the structure
  Eigen::MatrixXd Bj_, Bsj_, Bssj_;     // n_c x m1 capacity, first n_J rows used
  Eigen::MatrixXd Mcc_, Dcc_, Kcc_;     // (.)_JJ, n_c x n_c capacity
  Eigen::MatrixXd Mnc_, Dnc_;           // (.)_{:,J}, m2 x n_c capacity
  Slot slots_[kSlots];
  Eigen::MatrixXd G_, Xd_;                           // n_J x m1 work
  Eigen::MatrixXd dBs_;                              // n_c x m1: the jump of B_s
  Eigen::VectorXd dBe_, mdbe_, jrhs_, jd_, jmd_;     // velocityJump's vectors
  Eigen::VectorXd ua_, uv_, uvs_, ud_, uds_, udss_, w_, wk_, t1_, y2_, r1_, z_, zd_;  // work
};

}  // namespace flextrack::detail
