// The per-step evaluation of Eq. (62) (evaluate.hpp, recover.hpp, velocity_jump.hpp): the
// workspace, the contact matrices B(s) and their s-derivatives, the blocks of M0, C, K, the
// right-hand side, the recovery of wheel kinematics, contact forces and energies, and the
// velocity update at a switch point. The invariant model they read is built in
// reduced_model.cpp.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "flextrack/algorithm/evaluate.hpp"
#include "flextrack/algorithm/recover.hpp"
#include "flextrack/algorithm/velocity_jump.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "model/reduced_model_detail.hpp"
#include "linalg/small_dense.hpp"

namespace flextrack {
Workspace::Workspace(const ReducedModel& model) {
  const int n = model.size(), m1 = model.m1(), nc = model.nc();
  M0 = Eigen::MatrixXd::Zero(n, n);
  C = Eigen::MatrixXd::Zero(n, n);
  K = Eigen::MatrixXd::Zero(n, n);
  F = Eigen::VectorXd::Zero(n);
  for (Eigen::MatrixXd* A : {&B, &B_s, &B_ss, &McB, &McBs, &McBss, &DcB, &DcBs, &KcB}) *A = Eigen::MatrixXd::Zero(nc, m1);
  for (Eigen::MatrixXd* A : {&Bt, &B_st, &B_sst}) *A = Eigen::MatrixXd::Zero(m1, nc);
  phi_row = Eigen::VectorXd::Zero(m1);
  rot_Dv = Eigen::MatrixXd::Zero(3, n);
  p = Eigen::VectorXd::Zero(nc);
  stencils.resize(model.contact().numWheels());
  terms = model.modelTerms();
  contact_matrices = !(model.Mcc().isZero(0.0) && model.Kcc().isZero(0.0) && model.Dcc().isZero(0.0) &&
                       model.Mnc().isZero(0.0) && model.Dnc().isZero(0.0));
  if (model.irregular()) {
    const int nw = model.contact().numWheels();
    for (Eigen::VectorXd* v : {&r, &r_s, &r_ss, &r_acc, &r_force}) *v = Eigen::VectorXd::Zero(nc);
    wheel_r_vertical = Eigen::VectorXd::Zero(nw);
    wheel_r_lateral = Eigen::VectorXd::Zero(nw);
    profile_cache.assign(2 * static_cast<std::size_t>(nw), 0);
  }
}

namespace {

// The wheels' profile offsets r, r_s, r_ss at s (one cached lookup per profile and wheel); at a
// kink of a piecewise-linear table, the slope on `side` (the one-sided limit of a switch point).
void evaluateProfile(const ReducedModel& model, Workspace& ws, double s, Side side) {
  const ContactKinematics& ck = model.contact();
  const TrackIrregularity& ti = *model.irregularity();
  const int dim = ck.dim();
  const Eigen::Vector3d& n = model.profileNormal();
  const Eigen::Vector3d& l = model.profileLateral();
  for (int k = 0; k < ck.numWheels(); ++k) {
    const RailIrregularity& ri = ti.rails[ck.wheels()[k].rail];
    const double sigma = ck.sigma(k, s);
    ProfileValue v, h;
    if (ri.vertical) v = ri.vertical->eval(sigma, ws.profile_cache[2 * k], side);
    if (ri.lateral) h = ri.lateral->eval(sigma, ws.profile_cache[2 * k + 1], side);
    ws.wheel_r_vertical(k) = v.r;
    ws.wheel_r_lateral(k) = h.r;
    for (int i = 0; i < dim; ++i) {
      ws.r(k * dim + i) = v.r * n(i) + h.r * l(i);
      ws.r_s(k * dim + i) = v.r_s * n(i) + h.r_s * l(i);
      ws.r_ss(k * dim + i) = v.r_ss * n(i) + h.r_ss * l(i);
    }
  }
}

// Wheel k at s stays strictly off the structure on the stretch of rigid track its stencil (one
// cleared by an earlier call) says: ContactKinematics::stencil would write nothing new (the
// same zone, xi = 0, N zero), so a long train's axles on the approach and exit track cost a
// few comparisons each. The tolerances are stencil()'s (1e-12 of the rail's length).
bool staysOffStructure(const ContactKinematics& ck, int k, double s, const WheelStencil& st) {
  if (st.element != -1 || st.dof[0] != -1) return false;
  const int r = ck.wheels()[k].rail;
  const double L = ck.stations(r).back(), tol = 1e-12 * L, sig = ck.sigma(k, s);
  if (st.zone == TrackZone::Approach) return sig < -tol && !(sig < -ck.rails()[r].approach_length - tol);
  if (st.zone == TrackZone::Exit) return sig > L + tol && !(sig > L + ck.rails()[r].exit_length + tol);
  return false;
}

}  // namespace

void evaluateContact(const ReducedModel& model, Workspace& ws, double s, Side side) {
  const ContactKinematics& ck = model.contact();
  const int dim = ck.dim();
  const Eigen::Index m1 = model.m1();
  const Eigen::MatrixXd& phi1b = model.phi1b();
  // Built transposed (m1 x n_c: a wheel row of B is a contiguous column), then copied into B.
  // Each entry is the same sum over the stencil slots c in the same order as B.row(r) +=
  // N(i, c) phi_1b.row(row); a slot with N(i, c) == 0 is skipped, which leaves the sum's bits
  // unchanged (adding +-0 to an entry that starts at +0 never changes it, phi_1b is finite).
  // Only the rows of the wheels on the structure are non-zero (G = 0 on the rigid approach and
  // exit track): a wheel's rows are cleared where its stencil (the last call's) was on the
  // structure and filled where it is now, so that a long train costs its axles on the
  // structure, not all of them (ws.stencils and B start together: off the structure, zero).
  double* row = ws.phi_row.data();
  for (int k = 0; k < ck.numWheels(); ++k) {
    WheelStencil& st = ws.stencils[k];
    if (st.zone == TrackZone::Structure)
      for (int i = 0; i < dim; ++i) {
        const Eigen::Index r = k * dim + i;
        for (Eigen::MatrixXd* A : {&ws.Bt, &ws.B_st, &ws.B_sst}) A->col(r).setZero();
        for (Eigen::MatrixXd* A : {&ws.B, &ws.B_s, &ws.B_ss}) A->row(r).setZero();
      }
    if (staysOffStructure(ck, k, s, st)) continue;
    ck.stencil(k, s, side, st);
    if (st.zone != TrackZone::Structure) continue;  // rigid approach/exit track: G = 0
    for (int c = 0; c < 12; ++c) {
      if (st.dof[c] < 0) continue;
      ws.phi_row = phi1b.row(model.phi1bRow(st.dof[c])).transpose();  // one strided gather per slot
      for (int i = 0; i < dim; ++i) {
        // B = G phi_1b, row by row: each wheel row touches the two nodes of its element.
        const Eigen::Index r = k * dim + i;
        const double n = st.N(i, c), n_s = st.N_s(i, c), n_ss = st.N_ss(i, c);
        if (n != 0.0) {
          double* b = ws.Bt.data() + r * m1;
          for (Eigen::Index j = 0; j < m1; ++j) b[j] += n * row[j];
        }
        if (n_s != 0.0) {
          double* b = ws.B_st.data() + r * m1;
          for (Eigen::Index j = 0; j < m1; ++j) b[j] += n_s * row[j];
        }
        if (n_ss != 0.0) {
          double* b = ws.B_sst.data() + r * m1;
          for (Eigen::Index j = 0; j < m1; ++j) b[j] += n_ss * row[j];
        }
      }
    }
  }
  for (int k = 0; k < ck.numWheels(); ++k)
    if (ws.stencils[k].zone == TrackZone::Structure)
      for (int i = 0; i < dim; ++i) {
        const Eigen::Index r = k * dim + i;
        ws.B.row(r) = ws.Bt.col(r).transpose();
        ws.B_s.row(r) = ws.B_st.col(r).transpose();
        ws.B_ss.row(r) = ws.B_sst.col(r).transpose();
      }
  ws.p = s * model.pdir();
  if (model.irregular()) {
    evaluateProfile(model, ws, s, side);
    ws.p += ws.r;
  }
  ws.s = s;
}

namespace {

// The m1 x m1 and m2 x m1 blocks of Eq. (62). The products go through small_dense.hpp, which
// forms the same sums in the same order as the Eigen products they replace (the same bits).
void evaluateBlocks(const ReducedModel& model, Workspace& ws, double s_dot, double s_ddot) {
  using detail::addAtB;
  using detail::addPB;
  using detail::setAtB;
  using detail::setPB;
  const int m1 = model.m1(), m2 = model.m2();
  const TermSet& on = ws.terms;
  const Eigen::MatrixXd& B = ws.B;
  const Eigen::MatrixXd& Bt = ws.Bt;
  setPB(model.Mcc(), B, ws.McB);
  setPB(model.Kcc(), B, ws.KcB);
  // B phi_r is a rigid field at the wheels, which a free vehicle's Kcc annihilates (TermSet::
  // k0_rigid): its columns of Kcc B, and the rows of B^T Kcc B, are zero but for round-off of
  // eps |Kcc| per unit of a rigid coordinate that grows with the run. Dropped.
  const int nr = on.k0_rigid ? 0 : model.structureModes().rigid;
  if (nr > 0) ws.KcB.leftCols(nr).setZero();
  const bool moving = s_dot != 0.0;
  const bool accel = s_ddot != 0.0;
  if ((on.motion_damping || on.k_beta) && (moving || accel)) setPB(model.Mcc(), ws.B_s, ws.McBs);
  if (on.k_gamma && moving) setPB(model.Mcc(), ws.B_ss, ws.McBss);

  auto M11 = ws.M0.topLeftCorner(m1, m1);
  auto C11 = ws.C.topLeftCorner(m1, m1);
  auto K11 = ws.K.topLeftCorner(m1, m1);
  // M0, Eq. (51): [I + B^T Mcc B, B^T Mnc^T; Mnc B, I].
  setAtB(B, Bt, ws.McB, M11);
  M11.diagonal().array() += 1.0;
  // K0, Eq. (54): [Lambda_1 + B^T Kcc B, 0; 0, Lambda_2] (Knc = 0 by Eq. 25).
  setAtB(B, Bt, ws.KcB, K11);
  if (nr > 0) K11.topRows(nr).setZero();
  K11.diagonal() += model.structureModes().lambda;
  // D0, Eq. (52) and its general form with body-2 damping on the contact DOFs.
  if (on.structure_damping) C11 = model.D1(); else C11.setZero();
  if (on.vehicle_contact_damping) {
    setPB(model.Dcc(), B, ws.DcB);
    addAtB(1.0, B, Bt, ws.DcB, C11);
  }
  if (on.motion_damping && moving) addAtB(2.0 * s_dot, B, Bt, ws.McBs, C11);  // 2 s' D_alpha, Eq. (53)
  if (on.k_beta && accel) addAtB(s_ddot, B, Bt, ws.McBs, K11);                // s'' K_beta, Eq. (56)
  if (on.k_gamma && moving) addAtB(s_dot * s_dot, B, Bt, ws.McBss, K11);      // s'^2 K_gamma, Eq. (57)
  if (on.k_alpha && moving) {                                                      // s' K_alpha, Eq. (47)
    setPB(model.Dcc(), ws.B_s, ws.DcBs);
    addAtB(s_dot, B, Bt, ws.DcBs, K11);
  }
  if (m2 == 0) return;
  const Eigen::MatrixXd& Mnc = model.Mnc();
  auto M12 = ws.M0.topRightCorner(m1, m2);
  auto M21 = ws.M0.bottomLeftCorner(m2, m1);
  setPB(Mnc, B, M21);
  M12 = M21.transpose();
  ws.M0.bottomRightCorner(m2, m2).setIdentity();
  auto K21 = ws.K.bottomLeftCorner(m2, m1);
  auto C21 = ws.C.bottomLeftCorner(m2, m1);
  auto C12 = ws.C.topRightCorner(m1, m2);
  ws.K.topRightCorner(m1, m2).setZero();
  ws.K.bottomRightCorner(m2, m2).setZero();
  ws.K.bottomRightCorner(m2, m2).diagonal() = model.vehicleReduction().lambda2;
  K21.setZero();
  C21.setZero();
  C12.setZero();
  if (on.vehicle_damping) {
    ws.C.bottomRightCorner(m2, m2) = model.Dnn();
    if (on.vehicle_contact_damping) {
      setPB(model.Dnc(), B, C21);
      C12 = C21.transpose();
    }
  } else {
    ws.C.bottomRightCorner(m2, m2).setZero();
  }
  if (on.motion_damping && moving) addPB(2.0 * s_dot, Mnc, ws.B_s, C21);
  if (on.k_beta && accel) addPB(s_ddot, Mnc, ws.B_s, K21);
  if (on.k_gamma && moving) addPB(s_dot * s_dot, Mnc, ws.B_ss, K21);
  if (on.k_alpha && moving) addPB(s_dot, model.Dnc(), ws.B_s, K21);
}

}  // namespace

namespace {

// The rail profile's share of the right-hand side of Eq. (62): p = s e + r, so the K~ terms
// of Eqs. (58)-(60) gain -[B^T; 0] Kcc r - s' [B^T Dcc; Dnc] r_s - (s'' r_s + s'^2 r_ss)-terms
// [B^T Mcc; Mnc] (docs/theory.md, "Track irregularity"). n_c-sized work only.
void evaluateProfileForces(const ReducedModel& model, Workspace& ws, double s_dot, double s_ddot) {
  const int m1 = model.m1(), m2 = model.m2();
  const TermSet& on = ws.terms;
  const bool moving = s_dot != 0.0, accel = s_ddot != 0.0;
  // The profile's share of the wheel acceleration at rest structure: s'' r_s + s'^2 r_ss.
  const double a = on.k_beta_tilde && accel ? s_ddot : 0.0;
  const double b = on.k_gamma_tilde && moving ? s_dot * s_dot : 0.0;
  ws.r_acc = a * ws.r_s + b * ws.r_ss;
  Eigen::VectorXd& w = ws.r_force;
  w.noalias() = model.Mcc() * ws.r_acc;
  if (on.k0_tilde_r) w.noalias() += model.Kcc() * ws.r;                      // K~0 r, Eq. (58)
  const bool damp = on.k_alpha_tilde && moving;
  if (damp) w.noalias() += s_dot * (model.Dcc() * ws.r_s);                   // s' K~_alpha r_s, Eq. (59)
  ws.F.head(m1).noalias() -= ws.B.transpose() * w;
  if (m2 == 0) return;
  ws.F.tail(m2).noalias() -= model.Mnc() * ws.r_acc;                          // Eq. (60), row 2
  if (damp) ws.F.tail(m2).noalias() -= s_dot * (model.Dnc() * ws.r_s);
}

/// A free structure: the traction's work on the turn of the vehicle's position with the
/// structure's rigid rotation, s'' K_rot and V_D (free_rotation.hpp), added to K and F.
void addFreeRotation(const ReducedModel& model, Workspace& ws, double s, double s_ddot) {
  if (!ws.terms.free_rotation || s_ddot == 0.0) return;
  const FreeRotation& fr = model.freeRotation();
  fr.displacementRows(ws.B, s, ws.rot_Dv);
  const Eigen::Vector3d D0 = model.irregular() ? Eigen::Vector3d(fr.Rc * ws.r) : Eigen::Vector3d::Zero();
  fr.addStiffness(ws.rot_Dv, D0, s, s_ddot, ws.K, ws.F);
}

}  // namespace

void evaluate(const ReducedModel& model, Workspace& ws, double s, double s_dot, double s_ddot, double t,
              Side side) {
  evaluateContact(model, ws, s, side);
  ws.s_dot = s_dot;
  ws.s_ddot = s_ddot;
  evaluateBlocks(model, ws, s_dot, s_ddot);
  ws.matrix_version = -1;
  detail::evaluateLoad(model, ws, s, s_dot, s_ddot, t);
  addFreeRotation(model, ws, s, s_ddot);
}

void evaluateReusing(const ReducedModel& model, Workspace& ws, double s, double s_dot, double s_ddot, double t,
                     Side side) {
  evaluateContact(model, ws, s, side);
  ws.s_dot = s_dot;
  ws.s_ddot = s_ddot;
  long version = 0;
  if (ws.contact_matrices) {
    version = 1;
    for (const WheelStencil& st : ws.stencils)
      if (st.zone == TrackZone::Structure) version = -1;  // B != 0: M0, C, K of this s only
  }
  if (ws.terms.free_rotation) version = -1;  // K holds s'' K_rot of this s (addFreeRotation)
  if (version < 0 || version != ws.matrix_version) evaluateBlocks(model, ws, s_dot, s_ddot);
  ws.matrix_version = version;
  detail::evaluateLoad(model, ws, s, s_dot, s_ddot, t);
  addFreeRotation(model, ws, s, s_ddot);
}

void detail::evaluateLoad(const ReducedModel& model, Workspace& ws, double s, double s_dot, double s_ddot, double t) {
  const int m1 = model.m1(), m2 = model.m2();
  const TermSet& on = ws.terms;
  const Eigen::MatrixXd& B = ws.B;
  const bool accel = s_ddot != 0.0;
  auto F1 = ws.F.head(m1);
  // F_e = T^T Fbar_e, Eq. (40): [f1 + B^T f2c; f2n].
  F1 = model.f1();
  F1.noalias() += B.transpose() * model.f2c();
  if (on.k0_tilde) F1.noalias() -= s * (B.transpose() * model.KccP());                 // K~0 p, Eq. (58)
  if (on.k_beta_tilde && accel) F1.noalias() -= s_ddot * (B.transpose() * model.MccP());  // K~_beta p_s, Eq. (60)
  // The nodal loads: the constant ones as one summed column (a train's axle weights: one
  // product with B^T, not one per axle), then each load with a time function.
  const Eigen::MatrixXd& P = model.loadProjections();
  const Eigen::VectorXd& P0 = model.constantLoadProjection();
  const bool constant_loads = on.time_loads && model.shapedLoads().size() < model.spec().loads.size();
  if (constant_loads) {
    F1 += P0.head(m1);
    F1.noalias() += B.transpose() * P0.segment(m1, model.nc());
  }
  if (on.time_loads) {
    for (int j : model.shapedLoads()) {
      const double f = model.spec().loads[j].shape(t);
      F1.noalias() += f * P.col(j).head(m1);
      F1.noalias() += f * (B.transpose() * P.col(j).segment(m1, model.nc()));
    }
  }
  if (m2 > 0) {
    auto F2 = ws.F.tail(m2);
    F2 = model.f2n();
    if (on.k_beta_tilde && accel) F2.noalias() -= s_ddot * model.MncP();
    if (constant_loads) F2 += P0.tail(m2);
    if (on.time_loads)
      for (int j : model.shapedLoads()) F2.noalias() += model.spec().loads[j].shape(t) * P.col(j).tail(m2);
  }
  if (on.irregularity) evaluateProfileForces(model, ws, s_dot, s_ddot);
}

Recovered::Recovered(const ReducedModel& model) {
  const int nc = model.nc();
  q2b = Eigen::VectorXd::Zero(nc);
  q2b_dot = Eigen::VectorXd::Zero(nc);
  q2b_rel_dot = Eigen::VectorXd::Zero(nc);
  q2b_strain = Eigen::VectorXd::Zero(nc);
  q2b_ddot = Eigen::VectorXd::Zero(nc);
  contact_force = Eigen::VectorXd::Zero(nc);
  work = Eigen::VectorXd::Zero(nc);
  tmp_c = Eigen::VectorXd::Zero(nc);
  tmp_1 = Eigen::VectorXd::Zero(model.m1());
  tmp_2 = Eigen::VectorXd::Zero(model.m2());
  rot_force = Eigen::VectorXd::Zero(model.size());
  rot_Dv = Eigen::MatrixXd::Zero(3, model.size());
}

namespace {

// Wheel kinematics from Eq. (63) and its time derivatives (cf. Eqs. 35-36): out.q2b (without
// the travel s p_s, which recover adds last), out.work = G_s q_1b (+ r_s), q2b', q2b'' and the
// velocity relative to the rigid travel.
void recoverWheels(const ReducedModel& model, const Workspace& ws, const Eigen::VectorXd& eta,
                   const Eigen::VectorXd& eta_dot, const Eigen::VectorXd& eta_ddot, Recovered& out) {
  const int m1 = model.m1();
  const auto e1 = eta.head(m1), e1d = eta_dot.head(m1), e1dd = eta_ddot.head(m1);
  const double sd = ws.s_dot, sdd = ws.s_ddot;
  const Eigen::VectorXd& pdir = model.pdir();
  // The products with B, B_s, B_ss over the rows of the wheels on the structure only (the
  // other rows are zero, evaluateContact): y = alpha y0 + beta (A x) row by row, the sum over
  // the modes in their order (as Eigen's column-major product forms it).
  const ContactKinematics& ck = model.contact();
  const int dim = ck.dim();
  const Eigen::Index m1i = m1;
  auto rows = [&](Eigen::VectorXd& y, bool add, double beta, const Eigen::MatrixXd& A, const auto& x) {
    if (!add) y.setZero();
    for (int k = 0; k < ck.numWheels(); ++k) {
      if (ws.stencils[k].zone != TrackZone::Structure) continue;
      for (int i = 0; i < dim; ++i) {
        const Eigen::Index r = k * dim + i;
        double acc = 0;
        for (Eigen::Index j = 0; j < m1i; ++j) acc += A(r, j) * x(j);
        y(r) = add ? y(r) + beta * acc : acc;
      }
    }
  };
  rows(out.q2b, false, 1.0, ws.B, e1);    // elastic part; p = s p_s added below
  rows(out.work, false, 1.0, ws.B_s, e1); // G_s q_1b
  if (model.irregular()) {                // p = s e + r: q2b gains r, the slope term G_s q_1b + p_s gains r_s
    out.q2b += ws.r;
    out.work += ws.r_s;
  }
  rows(out.q2b_dot, false, 1.0, ws.B, e1d);
  out.q2b_dot += sd * (out.work + pdir);
  rows(out.q2b_ddot, false, 1.0, ws.B, e1dd);
  rows(out.q2b_ddot, true, 2 * sd, ws.B_s, e1d);
  out.q2b_ddot += sdd * (out.work + pdir);
  rows(out.q2b_ddot, true, sd * sd, ws.B_ss, e1);
  if (model.irregular()) out.q2b_ddot += (sd * sd) * ws.r_ss;
  // Relative to the rigid travel s' p_s: what body-2 damping acts on.
  out.q2b_rel_dot = out.q2b_dot - sd * pdir;
}

// Contact force from the body-2 equation (9) with E_2 of (11), projected on phi~_2
// (phi~_2^T E_2 = -I):  F_c = phi~2^T (F_2e - M_2 q2'' - D_2 q2' - K_2 q2), into
// out.contact_force. @return the power of the time-varying nodal loads at t [W].
double recoverContactForce(const ReducedModel& model, const Workspace& ws, const Eigen::VectorXd& eta_dot,
                           const Eigen::VectorXd& eta_ddot, double t, Recovered& out) {
  const int m1 = model.m1(), m2 = model.m2(), nc = model.nc();
  const auto e1d = eta_dot.head(m1);
  const auto e2d = eta_dot.tail(m2), e2dd = eta_ddot.tail(m2);
  Eigen::VectorXd& Fc = out.contact_force;
  Fc = model.f2c();
  // Moving forces (no contact blocks, Workspace::contact_matrices): the products are zero, and
  // leaving them out changes no bit of the sums (x - 0 = x).
  if (ws.contact_matrices) {
    Fc.noalias() -= model.Mcc() * out.q2b_ddot;
    Fc.noalias() -= model.Kcc() * out.q2b_strain;
  }
  if (ws.terms.k0_tilde) Fc -= ws.s * model.KccP();
  if (m2 > 0) Fc.noalias() -= model.Mnc().transpose() * e2dd;
  if (ws.terms.vehicle_damping) {
    Fc.noalias() -= model.Dcc() * out.q2b_rel_dot;
    if (m2 > 0) Fc.noalias() -= model.Dnc().transpose() * e2d;
  }
  double load_power = 0;
  if (ws.terms.time_loads) {
    // The constant loads as their summed column (evaluateLoad), then each load with a time function.
    const Eigen::MatrixXd& P = model.loadProjections();
    auto add = [&](double f, const auto& col) {
      Fc += f * col.segment(m1, nc);
      load_power += f * (col.head(m1).dot(e1d) + col.segment(m1, nc).dot(out.q2b_dot) + col.tail(m2).dot(e2d));
    };
    if (model.shapedLoads().size() < model.spec().loads.size()) add(1.0, model.constantLoadProjection());
    for (int j : model.shapedLoads()) add(model.spec().loads[j].shape(t), P.col(j));
  }
  return load_power;
}

// Energies: body 1 in modal coordinates (phi_1^T M_1 phi_1 = I), body 2 in (eta_2, q_2b), into
// out.kinetic, potential, vibration and damping_power (q2b without the travel s p_s).
// @return p~^T D2 v_rel: the drive's power on the vehicle's dampers is s' times it.
double recoverEnergies(const ReducedModel& model, const Workspace& ws, const Eigen::VectorXd& eta,
                       const Eigen::VectorXd& eta_dot, Recovered& out) {
  const int m1 = model.m1(), m2 = model.m2();
  const auto e1 = eta.head(m1), e1d = eta_dot.head(m1);
  const auto e2 = eta.tail(m2), e2d = eta_dot.tail(m2);
  const double s = ws.s;
  const Eigen::VectorXd& pdir = model.pdir();
  // Products go through the preallocated scratch vectors (a dot with a product expression
  // would allocate a temporary).
  const Eigen::VectorXd& lam1 = model.structureModes().lambda;
  // Without contact blocks (moving forces) the body-2 terms are zero: tc stays 0.
  Eigen::VectorXd& tc = out.tmp_c;
  const bool body2 = ws.contact_matrices;
  if (body2) tc.noalias() = model.Mcc() * out.q2b_dot; else tc.setZero();
  double kin = 0.5 * e1d.squaredNorm() + 0.5 * out.q2b_dot.dot(tc);
  const Eigen::VectorXd& vr = out.q2b_rel_dot;
  if (body2) tc.noalias() = model.Mcc() * vr;
  double kin_rel = 0.5 * e1d.squaredNorm() + 0.5 * vr.dot(tc);  // kinetic energy relative to the travel
  double strain = 0.5 * e1.dot(lam1.cwiseProduct(e1));
  double pot = strain - model.f1().dot(e1);
  // 1/2 q2b^T Kcc q2b with q2b = B eta_1 + s p_s: the vehicle's elastic energy. When a rigid
  // translation along the track strains nothing (no K~0 p: Kcc p_s is round-off, and the model
  // drops it from the contact force and Eq. (62)), only the deformation relative to the rigid
  // travel, u = q2b - s p_s, strains the vehicle: 1/2 u^T Kcc u, exactly 0 for a vehicle
  // carried rigidly, where the expanded sum would keep s^2 p_s^T Kcc p_s / 2 ~ s^2 eps k.
  // On a free structure with a free vehicle (TermSet::k0_rigid off) the structure's rigid motion
  // is taken out of q2b the same way: q2b_strain.
  if (body2) tc.noalias() = model.Kcc() * out.q2b_strain;
  double strain2 = 0.5 * out.q2b_strain.dot(tc);
  if (ws.terms.k0_tilde) strain2 += s * out.q2b.dot(model.KccP()) + 0.5 * s * s * pdir.dot(model.KccP());
  strain += strain2;
  pot += strain2;
  pot -= model.f2c().dot(out.q2b) + s * model.f2c().dot(pdir);
  // Dissipation v_rel^T D v_rel (structure: its own velocities; vehicle: relative to the
  // travel), and the power the drive spends on the vehicle's dampers through the travelling
  // frame they push on, s' p~^T D2 v_rel = s' (DccP . v_rel + DncP . eta2').
  out.tmp_1.noalias() = model.D1() * e1d;
  if (body2) tc.noalias() = model.Dcc() * vr;
  double pdamp = e1d.dot(out.tmp_1) + vr.dot(tc);
  double p_frame = model.DccP().dot(vr);
  if (m2 > 0) {
    Eigen::VectorXd& t2 = out.tmp_2;
    t2.noalias() = model.Mnc() * out.q2b_dot;
    kin += 0.5 * e2d.squaredNorm() + e2d.dot(t2);
    t2.noalias() = model.Mnc() * vr;
    kin_rel += 0.5 * e2d.squaredNorm() + e2d.dot(t2);
    const double strain_n = 0.5 * e2.dot(model.vehicleReduction().lambda2.cwiseProduct(e2));
    strain += strain_n;
    pot += strain_n - model.f2n().dot(e2);
    t2.noalias() = model.Dnc() * vr;
    pdamp += 2 * e2d.dot(t2);
    t2.noalias() = model.Dnn() * e2d;
    pdamp += e2d.dot(t2);
    p_frame += model.DncP().dot(e2d);
  }
  out.kinetic = kin;
  out.potential = pot;
  out.vibration = kin_rel + strain;
  out.damping_power = pdamp;
  return p_frame;
}

}  // namespace

void recover(const ReducedModel& model, const Workspace& ws, const Eigen::VectorXd& eta,
             const Eigen::VectorXd& eta_dot, const Eigen::VectorXd& eta_ddot, double t, Recovered& out) {
  const double s = ws.s, sd = ws.s_dot;
  const Eigen::VectorXd& pdir = model.pdir();
  recoverWheels(model, ws, eta, eta_dot, eta_ddot, out);
  out.q2b_strain = out.q2b;
  if (!ws.terms.k0_rigid) {
    const int nr = model.structureModes().rigid;
    out.q2b_strain.noalias() -= ws.B.leftCols(nr) * eta.head(nr);
  }
  out.load_power = recoverContactForce(model, ws, eta_dot, eta_ddot, t, out);
  const double p_frame = recoverEnergies(model, ws, eta, eta_dot, out);
  // Power of the eliminated constraint forces (the drive): F_c^T (G q1' - q2b') = -s' F_c^T
  // (G_s q_1b + p_s), and the drive's share of the vehicle's damper forces.
  out.drive_power = -sd * out.contact_force.dot(out.work + pdir) - sd * p_frame;
  // The drive's force on a free structure's rotation (free_rotation.hpp) is a constraint force
  // too: its power belongs to the drive's.
  out.rot_force.setZero();
  if (ws.terms.free_rotation && ws.s_ddot != 0.0) {
    const FreeRotation& fr = model.freeRotation();
    fr.displacementRows(ws.B, s, out.rot_Dv);
    const Eigen::Vector3d D0 = model.irregular() ? Eigen::Vector3d(fr.Rc * ws.r) : Eigen::Vector3d::Zero();
    fr.force(out.rot_Dv, D0, s, ws.s_ddot, eta, out.rot_force);
    out.drive_power += eta_dot.dot(out.rot_force);
  }
  out.q2b += s * pdir;
}

void recoverContact(const ReducedModel& model, const Workspace& ws, const Eigen::VectorXd& eta,
                    const Eigen::VectorXd& eta_dot, const Eigen::VectorXd& eta_ddot, double t, Recovered& out) {
  recoverWheels(model, ws, eta, eta_dot, eta_ddot, out);
  out.load_power = recoverContactForce(model, ws, eta_dot, eta_ddot, t, out);
  out.q2b += ws.s * model.pdir();
}

double velocityJump(const ReducedModel& model, const Workspace& before, const Workspace& after, double s_dot,
                    const Eigen::VectorXd& eta, Eigen::VectorXd& eta_dot) {
  // Without contact blocks (moving forces: Mcc = 0 and Mnc = 0, Workspace::contact_matrices)
  // the right-hand side below is zero, so d_eta' = 0 and nothing is dissipated: the update
  // leaves eta' as it is (adding the zero solution changes no value).
  if (!after.contact_matrices) return 0.0;
  const int m1 = model.m1(), m2 = model.m2();
  const Eigen::MatrixXd dBs = after.B_s - before.B_s;
  // The slope term of the wheel velocity, B_s eta1 + p_s, jumps by dB_s eta1 + dr_s: at an
  // element boundary or a rail end by dB_s, at a kink of a piecewise-linear profile by dr_s.
  Eigen::VectorXd dBe = dBs * eta.head(m1);
  if (model.irregular()) dBe += after.r_s - before.r_s;
  if (dBe.cwiseAbs().maxCoeff() == 0.0 || s_dot == 0.0) return 0.0;
  // M0 (eta'+ - eta'-) = -s' T^T Mbar (T_s+ eta + p_s+ - T_s- eta - p_s-), with
  // T^T Mbar [dT_s eta + dp_s] = [B^T Mcc dBe; Mnc dBe].
  Eigen::VectorXd rhs(m1 + m2);
  rhs.head(m1) = -s_dot * (after.B.transpose() * (model.Mcc() * dBe));
  if (m2 > 0) rhs.tail(m2) = -s_dot * (model.Mnc() * dBe);
  const Eigen::VectorXd d_eta_dot = after.M0.ldlt().solve(rhs);
  eta_dot += d_eta_dot;
  // Dissipated energy 1/2 |dv|^2_Mbar, dv = T d_eta' + s' dBe: with T^T Mbar dv = 0 (the
  // update's condition) |dv|^2 = s' dv^T Mbar dBe = s'^2 dBe^T Mcc dBe - d_eta'^T M0 d_eta'.
  const double loss = 0.5 * (s_dot * s_dot * dBe.dot(model.Mcc() * dBe) - d_eta_dot.dot(after.M0 * d_eta_dot));
  return std::max(0.0, loss);  // >= 0 up to round-off
}

}  // namespace flextrack
