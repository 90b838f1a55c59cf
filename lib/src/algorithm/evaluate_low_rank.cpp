// Eq. (62) in its diagonal-plus-low-rank form (low_rank.hpp, evaluateLowRank): the same
// terms as evaluateBlocks (evaluate.cpp), kept as the wheels' n_c rows and the vehicle's
// m2 rows instead of being multiplied out into n x n matrices.

#include "flextrack/algorithm/low_rank.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/algorithm/evaluate.hpp"
#include "model/reduced_model_detail.hpp"
#include "linalg/small_dense.hpp"

namespace flextrack {

bool hasLowRankForm(const ReducedModel& model, const TermSet& terms) {
  if (terms.free_rotation) return false;  // s'' K_rot is not among the wheels' rows: the dense form
  if (!terms.structure_damping) return true;
  const Eigen::MatrixXd& D1 = model.D1();
  // Diagonal exactly (modal and Rayleigh damping are built so); a projected damping matrix is not.
  for (Eigen::Index j = 0; j < D1.cols(); ++j)
    for (Eigen::Index i = 0; i < D1.rows(); ++i)
      if (i != j && D1(i, j) != 0.0) return false;
  return true;
}

int lowRankOf(const ReducedModel& model) { return model.nc() + model.m2(); }

void evaluateLowRank(const ReducedModel& model, Workspace& ws, double s, double s_dot, double s_ddot, double t,
                     Side side, LowRankForm& form) {
  using detail::addPB;
  using detail::setPB;
  const int m1 = model.m1(), m2 = model.m2(), nc = model.nc();
  const TermSet& on = ws.terms;
  evaluateContact(model, ws, s, side);
  ws.s_dot = s_dot;
  ws.s_ddot = s_ddot;
  const bool moving = s_dot != 0.0, accel = s_ddot != 0.0;
  const Eigen::MatrixXd& Mcc = model.Mcc();
  // L = [B^T 0; 0 I].
  form.L.topLeftCorner(m1, nc) = ws.Bt;
  if (m2 > 0) form.L.bottomRightCorner(m2, m2).setIdentity();
  // Diagonals: M0 (mass-normalised modes of both bodies), D1 and diag Dnn, Lambda_1 and Lambda_2.
  form.dM.setOnes();
  if (on.structure_damping) form.dC.head(m1) = model.D1().diagonal(); else form.dC.head(m1).setZero();
  form.dK.head(m1) = model.structureModes().lambda;
  // The wheels' rows: M0 gets B^T Mcc B and B^T Mnc^T; C and K as evaluateBlocks.
  auto YMc = form.YM.topLeftCorner(nc, m1);
  auto YCc = form.YC.topLeftCorner(nc, m1);
  auto YKc = form.YK.topLeftCorner(nc, m1);
  setPB(Mcc, ws.B, YMc);
  setPB(model.Kcc(), ws.B, YKc);
  // A free vehicle on a free structure: the rigid modes' columns of Kcc B are round-off
  // (TermSet::k0_rigid, evaluateBlocks); dropped, so no rigid coordinate multiplies them.
  if (!on.k0_rigid) YKc.leftCols(model.structureModes().rigid).setZero();
  if (on.vehicle_contact_damping) setPB(model.Dcc(), ws.B, YCc); else YCc.setZero();
  if (on.motion_damping && moving) addPB(2.0 * s_dot, Mcc, ws.B_s, YCc);   // 2 s' D_alpha, Eq. (53)
  if (on.k_beta && accel) addPB(s_ddot, Mcc, ws.B_s, YKc);                 // s'' K_beta, Eq. (56)
  if (on.k_gamma && moving) addPB(s_dot * s_dot, Mcc, ws.B_ss, YKc);       // s'^2 K_gamma, Eq. (57)
  if (on.k_alpha && moving) addPB(s_dot, model.Dcc(), ws.B_s, YKc);        // s' K_alpha, Eq. (47)
  if (m2 > 0) {
    const Eigen::MatrixXd& Mnc = model.Mnc();
    form.dK.tail(m2) = model.vehicleReduction().lambda2;
    auto YMn = form.YM.bottomLeftCorner(m2, m1);
    auto YCn = form.YC.bottomLeftCorner(m2, m1);
    auto YKn = form.YK.bottomLeftCorner(m2, m1);
    setPB(Mnc, ws.B, YMn);
    form.YM.topRightCorner(nc, m2) = Mnc.transpose();
    form.YM.bottomRightCorner(m2, m2).setZero();
    form.YK.rightCols(m2).setZero();
    if (on.vehicle_damping) {
      form.dC.tail(m2) = model.Dnn().diagonal();
      form.YC.bottomRightCorner(m2, m2) = model.Dnn();
      form.YC.bottomRightCorner(m2, m2).diagonal().setZero();
    } else {
      form.dC.tail(m2).setZero();
      form.YC.bottomRightCorner(m2, m2).setZero();
    }
    if (on.vehicle_damping && on.vehicle_contact_damping) {
      setPB(model.Dnc(), ws.B, YCn);
      form.YC.topRightCorner(nc, m2) = model.Dnc().transpose();
    } else {
      YCn.setZero();
      form.YC.topRightCorner(nc, m2).setZero();
    }
    if (on.motion_damping && moving) addPB(2.0 * s_dot, Mnc, ws.B_s, YCn);
    YKn.setZero();
    if (on.k_beta && accel) addPB(s_ddot, Mnc, ws.B_s, YKn);
    if (on.k_gamma && moving) addPB(s_dot * s_dot, Mnc, ws.B_ss, YKn);
    if (on.k_alpha && moving) addPB(s_dot, model.Dnc(), ws.B_s, YKn);
  }
  detail::evaluateLoad(model, ws, s, s_dot, s_ddot, t);
  form.F = ws.F;
}

}  // namespace flextrack
