// The arrow-structured solve of Eq. (62) (arrow_solve.hpp; docs/theory.md, "Structured
// solve of the step"): the same terms as evaluateBlocks (evaluate.cpp) kept as the rows of
// the wheels on the structure, the vehicle's constant block factorized once per coefficient
// set, and a Schur complement on the structure's m1 modes.

#include "algorithm/arrow_solve.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "flextrack/algorithm/evaluate.hpp"
#include "flextrack/algorithm/low_rank.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "model/reduced_model_detail.hpp"

namespace flextrack::detail {

void evaluateRows(const ReducedModel& model, Workspace& ws, double s, double s_dot, double s_ddot, double t, Side side) {
  evaluateContact(model, ws, s, side);
  ws.s_dot = s_dot;
  ws.s_ddot = s_ddot;
  ws.matrix_version = -1;
  evaluateLoad(model, ws, s, s_dot, s_ddot, t);
}

bool ArrowSolver::covers(const ReducedModel& model, const TermSet& terms) {
  return hasLowRankForm(model, terms) && !terms.free_rotation;
}

ArrowSolver::ArrowSolver(const ReducedModel& model, const TermSet& terms)
    : model_(model), m1_(model.m1()), m2_(model.m2()), nc_(model.nc()) {
  nr_ = terms.k0_rigid ? 0 : model.structureModes().rigid;
  k_.sd = terms.structure_damping;
  k_.vcd = terms.vehicle_contact_damping;
  k_.vd = terms.vehicle_damping;
  k_.vdc = terms.vehicle_damping && terms.vehicle_contact_damping;
  rows_.assign(static_cast<std::size_t>(nc_), 0);
  for (Eigen::MatrixXd* A : {&Bj_, &Bsj_, &Bssj_, &G_, &Xd_}) A->setZero(nc_, m1_);
  for (Eigen::MatrixXd* A : {&Mcc_, &Dcc_, &Kcc_}) A->setZero(nc_, nc_);
  for (Eigen::MatrixXd* A : {&Mnc_, &Dnc_}) A->setZero(m2_, nc_);
  for (Eigen::VectorXd* x : {&ua_, &uv_, &uvs_, &ud_, &uds_, &udss_, &w_, &wk_, &z_, &zd_}) x->setZero(nc_);
  t1_.setZero(m1_);
  dBs_.setZero(nc_, m1_);
  for (Eigen::VectorXd* x : {&dBe_, &mdbe_}) x->setZero(nc_);
  for (Eigen::VectorXd* x : {&jrhs_, &jd_, &jmd_}) x->setZero(m1_ + m2_);
  r1_.setZero(m1_);
  y2_.setZero(m2_);
  for (Slot& s : slots_) {
    s.lu = Eigen::PartialPivLU<Eigen::MatrixXd>(m1_);
    s.sigma.setZero(m1_, m1_);
    s.Xm.setZero(nc_, m1_);
    s.Xn.setZero(nc_, m1_);
    s.B.setZero(nc_, m1_);
    for (Eigen::MatrixXd* A : {&s.HmJ, &s.HdJ}) A->setZero(nc_, nc_);
    s.PtJ.setZero(nc_, m2_);
    for (Eigen::MatrixXd* A : {&s.ZmJ, &s.ZdJ}) A->setZero(m2_, nc_);
    s.veh.lu = Eigen::PartialPivLU<Eigen::MatrixXd>(m2_);
    s.veh.S22.setZero(m2_, m2_);
    for (Eigen::MatrixXd* A : {&s.veh.Zm, &s.veh.Zd}) A->setZero(m2_, nc_);
    s.veh.Pt.setZero(nc_, m2_);
    for (Eigen::MatrixXd* A : {&s.veh.Hm, &s.veh.Hd}) A->setZero(nc_, nc_);
  }
}

void ArrowSolver::bind(const Workspace& ws) {
  const TermSet& on = ws.terms;
  const bool moving = ws.s_dot != 0.0, accel = ws.s_ddot != 0.0;
  k_.md = on.motion_damping && moving ? 2.0 * ws.s_dot : 0.0;  // 2 s' D_alpha, Eq. (53)
  k_.kb = on.k_beta && accel ? ws.s_ddot : 0.0;                 // s'' K_beta, Eq. (56)
  k_.kg = on.k_gamma && moving ? ws.s_dot * ws.s_dot : 0.0;     // s'^2 K_gamma, Eq. (57)
  k_.ka = on.k_alpha && moving ? ws.s_dot : 0.0;                // s' K_alpha, Eq. (47)
  const int dim = model_.contact().dim();
  nj_ = 0;
  for (int k = 0; k < model_.contact().numWheels(); ++k)
    if (ws.stencils[k].zone == TrackZone::Structure)
      for (int i = 0; i < dim; ++i) rows_[nj_++] = k * dim + i;
  for (int p = 0; p < nj_; ++p) {
    const int r = rows_[p];
    Bj_.row(p) = ws.B.row(r);
    Bsj_.row(p) = ws.B_s.row(r);
    Bssj_.row(p) = ws.B_ss.row(r);
    for (int q = 0; q < nj_; ++q) {
      Mcc_(p, q) = model_.Mcc()(r, rows_[q]);
      Dcc_(p, q) = model_.Dcc()(r, rows_[q]);
      Kcc_(p, q) = model_.Kcc()(r, rows_[q]);
    }
    if (m2_ > 0) {
      Mnc_.col(p) = model_.Mnc().col(r);
      Dnc_.col(p) = model_.Dnc().col(r);
    }
  }
}

void ArrowSolver::multiply(double cm, const Eigen::VectorXd& a, double cc, const Eigen::VectorXd& v, double ck,
                           const Eigen::VectorXd& d, Eigen::VectorXd& y) {
  const int n = nj_;
  const auto a1 = a.head(m1_), v1 = v.head(m1_), d1 = d.head(m1_);
  const Eigen::Ref<const Eigen::MatrixXd> B = Bj_.topRows(n), Bs = Bsj_.topRows(n), Bss = Bssj_.topRows(n);
  const Eigen::Ref<const Eigen::MatrixXd> Mcc = Mcc_.topLeftCorner(n, n), Dcc = Dcc_.topLeftCorner(n, n);
  auto ua = ua_.head(n), uv = uv_.head(n), uvs = uvs_.head(n), ud = ud_.head(n), uds = uds_.head(n),
       udss = udss_.head(n), w = w_.head(n), wk = wk_.head(n);
  // The wheels' rows of the state: B a_1, B v_1, B_s v_1, B d_1 (rigid modes left out, Kcc),
  // B_s d_1, B_ss d_1.
  ua.noalias() = B * a1;
  uv.noalias() = B * v1;
  uvs.noalias() = Bs * v1;
  uds.noalias() = Bs * d1;
  udss.noalias() = Bss * d1;
  ud.noalias() = B.rightCols(m1_ - nr_) * d1.tail(m1_ - nr_);
  // Contact-row forces of the first block row: w for B^T w, wk for the rigid-masked Kcc part.
  z_.head(n) = cm * ua + ck * (k_.kb * uds + k_.kg * udss);  // Mcc (cm B a + s'' B_s d + s'^2 B_ss d)
  z_.head(n) += (cc * k_.md) * uvs;                           // + 2 s' Mcc B_s v
  w.noalias() = Mcc * z_.head(n);
  if (k_.vcd || k_.ka != 0.0) {  // Dcc (B v + s' B_s d): C's Dcc B where the run has it, K's s' Dcc B_s
    zd_.head(n) = (k_.vcd ? cc : 0.0) * uv + (ck * k_.ka) * uds;
    w.noalias() += Dcc * zd_.head(n);
  }
  if (m2_ > 0) {
    const Eigen::Ref<const Eigen::MatrixXd> Mnc = Mnc_.leftCols(n), Dnc = Dnc_.leftCols(n);
    w.noalias() += cm * (Mnc.transpose() * a.tail(m2_));                // B^T Mnc^T a_2, Eq. (51)
    if (k_.vdc) w.noalias() += cc * (Dnc.transpose() * v.tail(m2_));    // B^T Dnc^T v_2
    auto y2 = y.tail(m2_);
    y2 = cm * a.tail(m2_) + ck * model_.vehicleReduction().lambda2.cwiseProduct(d.tail(m2_));
    if (k_.vd) y2.noalias() += cc * (model_.Dnn() * v.tail(m2_));
    y2.noalias() += Mnc * z_.head(n);                                   // Mnc (cm B a + ...) + 2 s' Mnc B_s v
    zd_.head(n) = (k_.vdc ? cc : 0.0) * uv + (ck * k_.ka) * uds;
    y2.noalias() += Dnc * zd_.head(n);                                  // Dnc (B v + s' B_s d)
  }
  wk.noalias() = ck * (Kcc_.topLeftCorner(n, n) * ud);
  auto y1 = y.head(m1_);
  y1 = cm * a1 + ck * model_.structureModes().lambda.cwiseProduct(d1);
  if (k_.sd) y1 += cc * model_.D1().diagonal().cwiseProduct(v1);
  y1.noalias() += B.transpose() * w;
  t1_.noalias() = B.transpose() * wk;
  t1_.head(nr_).setZero();  // B^T Kcc B without the rigid modes' rows and columns (evaluateBlocks)
  y1 += t1_;
}

void ArrowSolver::factorVehicle(Vehicle& v, double cm, double a, double b) {
  v.valid = true;
  v.cm = cm;
  v.a = a;
  v.b = b;
  v.ok = true;
  if (m2_ == 0) return;
  // S22 = cm I + a Dnn + b Lambda_2 and P^T = cm Mnc + a Dnc (the Dnc coupling where C has it).
  if (k_.vd) v.S22 = a * model_.Dnn(); else v.S22.setZero();
  v.S22.diagonal().array() += cm;
  v.S22.diagonal() += b * model_.vehicleReduction().lambda2;
  v.lu.compute(v.S22);
  v.Pt = cm * model_.Mnc().transpose();
  if (k_.vdc) v.Pt += a * model_.Dnc().transpose();
  v.Zm = v.lu.solve(model_.Mnc());  // S22^-1 Mnc
  v.Zd = v.lu.solve(model_.Dnc());  // S22^-1 Dnc
  v.Hm.noalias() = v.Pt * v.Zm;     // P S22^-1 Mnc
  v.Hd.noalias() = v.Pt * v.Zd;     // P S22^-1 Dnc
  v.ok = v.S22.allFinite() && v.Hm.allFinite() && v.Hd.allFinite() && v.lu.rcond() > std::numeric_limits<double>::epsilon();
}

bool ArrowSolver::factor(int slot, double cm, double a, double b) {
  Slot& s = slots_[slot];
  if (!s.veh.valid || s.veh.cm != cm || s.veh.a != a || s.veh.b != b) factorVehicle(s.veh, cm, a, b);
  const int n = nj_;
  auto Xm = s.Xm.topRows(n), Xn = s.Xn.topRows(n), G = G_.topRows(n);
  const Eigen::Ref<const Eigen::MatrixXd> B = Bj_.topRows(n), Bs = Bsj_.topRows(n), Bss = Bssj_.topRows(n);
  // The wheels' row combinations of S (arrow_solve.hpp): X_m for Mcc and Mnc, X_d for Dcc, X_n for Dnc.
  Xm = cm * B + (a * k_.md + b * k_.kb) * Bs + (b * k_.kg) * Bss;
  Xn = (k_.vdc ? a : 0.0) * B + (b * k_.ka) * Bs;
  G.noalias() = Mcc_.topLeftCorner(n, n) * Xm;
  if (k_.vcd || k_.ka != 0.0) {
    auto Xd = Xd_.topRows(n);
    Xd = (k_.vcd ? a : 0.0) * B + (b * k_.ka) * Bs;
    G.noalias() += Dcc_.topLeftCorner(n, n) * Xd;
  }
  if (m2_ > 0) {
    // The vehicle's constants at the rows J: (H_m)_JJ, (H_d)_JJ, P_J, (S22^-1 Mnc)_{:,J}, (S22^-1 Dnc)_{:,J}.
    for (int q = 0; q < n; ++q) {
      const int c = rows_[q];
      for (int p = 0; p < n; ++p) {
        s.HmJ(p, q) = s.veh.Hm(rows_[p], c);
        s.HdJ(p, q) = s.veh.Hd(rows_[p], c);
      }
      s.PtJ.row(q) = s.veh.Pt.row(c);
      s.ZmJ.col(q) = s.veh.Zm.col(c);
      s.ZdJ.col(q) = s.veh.Zd.col(c);
    }
    G.noalias() -= s.HmJ.topLeftCorner(n, n) * Xm;  // the vehicle's Schur complement
    G.noalias() -= s.HdJ.topLeftCorner(n, n) * Xn;
  }
  s.sigma.setZero();
  s.sigma.diagonal().array() += cm;
  s.sigma.diagonal() += b * model_.structureModes().lambda;
  if (k_.sd) s.sigma.diagonal() += a * model_.D1().diagonal();
  s.sigma.noalias() += B.transpose() * G;
  // b B^T Kcc B without the rigid modes' rows and columns (evaluateBlocks).
  G.noalias() = b * (Kcc_.topLeftCorner(n, n) * B);
  G.leftCols(nr_).setZero();
  s.sigma.bottomRows(m1_ - nr_).noalias() += B.rightCols(m1_ - nr_).transpose() * G;
  s.lu.compute(s.sigma);
  s.nj = n;
  s.B.topRows(n) = B;
  s.ok = s.veh.ok && s.sigma.allFinite() && std::abs(s.lu.determinant()) > 0.0 && std::isfinite(s.lu.determinant());
  return s.ok;
}

void ArrowSolver::solve(int slot, const Eigen::VectorXd& rhs, Eigen::VectorXd& x) {
  Slot& s = slots_[slot];
  if (!s.ok) {
    x.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  // The slot's own rows: a factor kept for a matrix version solves with the B it was made
  // with (a moving force's B changes with s under constant matrices, where S12 = S21 = 0).
  const int n = s.nj;
  const Eigen::Ref<const Eigen::MatrixXd> B = s.B.topRows(n);
  r1_ = rhs.head(m1_);
  if (m2_ > 0) {
    y2_ = s.veh.lu.solve(rhs.tail(m2_));                          // y_2 = S22^-1 r_2
    z_.head(n).noalias() = s.PtJ.topRows(n) * y2_;              // (P y_2)_J
    r1_.noalias() -= B.transpose() * z_.head(n);                 // r_1 - S12 S22^-1 r_2
  }
  x.head(m1_) = s.lu.solve(r1_);                                 // x_1 = Sigma^-1 (...)
  if (m2_ == 0) return;
  auto x2 = x.tail(m2_);
  x2 = y2_;                                                      // x_2 = y_2 - S22^-1 S21 x_1
  z_.head(n).noalias() = s.Xm.topRows(n) * x.head(m1_);
  x2.noalias() -= s.ZmJ.leftCols(n) * z_.head(n);
  z_.head(n).noalias() = s.Xn.topRows(n) * x.head(m1_);
  x2.noalias() -= s.ZdJ.leftCols(n) * z_.head(n);
}

}  // namespace flextrack::detail

namespace flextrack::detail {

// velocity_jump.hpp's update, M0 (eta'+ - eta'-) = -s' [B^T Mcc dBe; Mnc dBe], solved with the
// structured M0 (cm = 1, a = b = 0: S22 = I, Sigma = I + B_J^T (Mcc - Mnc^T Mnc)_JJ B_J).
double ArrowSolver::velocityJump(const Workspace& before, const Workspace& after, double s_dot,
                                 const Eigen::VectorXd& eta, Eigen::VectorXd& eta_dot) {
  if (!after.contact_matrices) return 0.0;  // as velocityJump: the right-hand side is zero
  dBs_ = after.B_s - before.B_s;
  dBe_.noalias() = dBs_ * eta.head(m1_);
  if (model_.irregular()) dBe_ += after.r_s - before.r_s;
  if (dBe_.cwiseAbs().maxCoeff() == 0.0 || s_dot == 0.0) return 0.0;
  mdbe_.noalias() = model_.Mcc() * dBe_;
  jrhs_.head(m1_).noalias() = -s_dot * (after.B.transpose() * mdbe_);
  if (m2_ > 0) jrhs_.tail(m2_).noalias() = -s_dot * (model_.Mnc() * dBe_);
  bind(after);
  if (!factor(0, 1.0, 0.0, 0.0)) {
    eta_dot.setConstant(std::numeric_limits<double>::quiet_NaN());
    return 0.0;
  }
  solve(0, jrhs_, jd_);
  eta_dot += jd_;
  multiply(1.0, jd_, 0.0, jd_, 0.0, jd_, jmd_);  // M0 d_eta'
  const double loss = 0.5 * (s_dot * s_dot * dBe_.dot(mdbe_) - jd_.dot(jmd_));
  return std::max(0.0, loss);  // >= 0 up to round-off
}

}  // namespace flextrack::detail
