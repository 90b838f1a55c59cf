#include "simulation/momentum.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "flextrack/fe/rigid_body.hpp"
#include "flextrack/algorithm/recover.hpp"
#include "common/text_detail.hpp"

namespace flextrack::detail {
namespace {

}  // namespace

MomentumBalance::MomentumBalance(const ReducedModel& model) : model_(model) {
  const FeModel& s2 = model.spec().vehicle;
  // phi_1^T M_1 r of the rigid fields, precomputed by the model (phi_1 may be pruned to rows).
  const Eigen::MatrixXd& P1r = model.phi1MRigid();
  const VehicleReduction& red = model.vehicleReduction();
  const ContactKinematics& ck = model.contact();
  const int dim = model.dim(), nc = model.nc(), m1 = model.m1(), nw = ck.numWheels();
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();

  for (int c = 0; c < dim; ++c) {
    const Eigen::Vector3d t = Eigen::Vector3d::Unit(c);
    const Eigen::VectorXd M2r = s2.M * rigidBodyField(s2, t, zero);
    lin_.push_back(LinearRows{P1r.col(c), red.phiTilde2.transpose() * M2r, red.phi2n.transpose() * M2r});
  }

  if (dim == 2) axis_ = {2};
  else axis_ = {0, 1, 2};
  const Eigen::MatrixXd& P = model.loadProjections();
  const Eigen::VectorXd& lam1 = model.structureModes().lambda;
  for (int ax : axis_) {
    const Eigen::Vector3d a = Eigen::Vector3d::Unit(ax);
    const Eigen::Vector3d h3 = ck.direction().cross(a);
    AngularRows r;
    r.l1 = P1r.col(3 + ax);  // phi_1^T M_1 (rotation about the origin)
    r.lam_l1 = lam1.cwiseProduct(r.l1);
    r.d1_l1 = model.D1().transpose() * r.l1;
    r.r0.resize(nc);
    r.h.resize(nc);
    for (int w = 0; w < nw; ++w) {
      const Eigen::Vector3d X = s2.nodes.row(ck.wheels()[w].node).transpose();
      r.r0.segment(w * dim, dim) = a.cross(X).head(dim);
      r.h.segment(w * dim, dim) = h3.head(dim);
    }
    r.Mr0 = model.Mcc() * r.r0;
    r.Mh = model.Mcc() * r.h;
    r.Kr0 = model.Kcc() * r.r0;
    r.Kh = model.Kcc() * r.h;
    if (!model.modelTerms().k0_rigid) {  // rigid fields: zero for a free vehicle (TermSet::k0_rigid), as in evaluate
      r.Kr0.setZero();
      r.Kh.setZero();
    }
    r.Dr0 = model.Dcc() * r.r0;
    r.Dh = model.Dcc() * r.h;
    r.Nr0 = model.Mnc() * r.r0;
    r.Nh = model.Mnc() * r.h;
    r.Er0 = model.Dnc() * r.r0;
    r.Eh = model.Dnc() * r.h;
    r.g1 = r.l1.dot(model.f1());
    r.gr0 = r.r0.dot(model.f2c());
    r.gh = r.h.dot(model.f2c());
    // (No loads: P has no columns and no storage; a block of it would offset a null pointer.)
    r.load1 = r.loadr0 = r.loadh = Eigen::VectorXd::Zero(P.cols());
    if (P.cols() > 0) {
      r.load1 = P.topRows(m1).transpose() * r.l1;
      r.loadr0 = P.middleRows(m1, nc).transpose() * r.r0;
      r.loadh = P.middleRows(m1, nc).transpose() * r.h;
    }
    ang_.push_back(std::move(r));
  }
  Bl_ = Eigen::VectorXd::Zero(nc);
  rs_ = Eigen::VectorXd::Zero(nc);
}

std::vector<std::string> MomentumBalance::linearNames() const {
  std::vector<std::string> n;
  for (int c = 0; c < numLinear(); ++c) n.push_back(std::string("P_") + kAxisNames[c] + " [N s]");
  return n;
}

std::vector<std::string> MomentumBalance::angularNames() const {
  std::vector<std::string> n;
  for (int ax : axis_) n.push_back(std::string("L_") + kAxisNames[ax] + " [N m s]");
  return n;
}

void MomentumBalance::linear(const Recovered& rec, const Eigen::VectorXd& eta_dot, Eigen::Ref<Eigen::VectorXd> P) const {
  const int m1 = model_.m1(), m2 = model_.m2();
  for (int c = 0; c < numLinear(); ++c) {
    const LinearRows& r = lin_[c];
    P(c) = r.r1.dot(eta_dot.head(m1)) + r.rc.dot(rec.q2b_dot) + r.rn.dot(eta_dot.tail(m2));
  }
}

void MomentumBalance::angular(const Workspace& ws, const Recovered& rec, const Eigen::VectorXd& eta,
                              const Eigen::VectorXd& eta_dot, Eigen::Ref<Eigen::VectorXd> L) const {
  const int m1 = model_.m1(), m2 = model_.m2();
  const double s = ws.s, sd = ws.s_dot;
  const auto e1d = eta_dot.head(m1), e2 = eta.tail(m2), e2d = eta_dot.tail(m2);
  for (int k = 0; k < numAngular(); ++k) {
    const AngularRows& r = ang_[k];
    // rec.q2b is the full wheel displacement (travel s p_s included), as the formula needs.
    L(k) = r.l1.dot(e1d) + (r.Mr0 - s * r.Mh).dot(rec.q2b_dot) + sd * r.Mh.dot(rec.q2b);
    if (m2 > 0) L(k) += (r.Nr0 - s * r.Nh).dot(e2d) + sd * r.Nh.dot(e2);
  }
}

void MomentumBalance::torque(const Workspace& ws, const Recovered& rec, const Eigen::VectorXd& eta,
                             const Eigen::VectorXd& eta_dot, double t, Eigen::Ref<Eigen::VectorXd> tau,
                             Eigen::VectorXd* gross) const {
  const int m1 = model_.m1(), m2 = model_.m2();
  const double s = ws.s, sdd = ws.s_ddot;
  const TermSet& on = ws.terms;
  const auto e1 = eta.head(m1), e1d = eta_dot.head(m1), e2 = eta.tail(m2), e2d = eta_dot.tail(m2);
  const Eigen::VectorXd& pdir = model_.pdir();
  for (int k = 0; k < numAngular(); ++k) {
    const AngularRows& r = ang_[k];
    rs_ = r.r0 - s * r.h;  // R_2b(s)
    // Structure: gravity, damping, elastic (zero for a free body: Lambda = 0 on the rigid modes;
    // on a supported one the support reactions).
    double T = 0, G = 0;
    auto add = [&T, &G](double x) {
      T += x;
      G += std::abs(x);
    };
    add(r.g1);
    add(-r.d1_l1.dot(e1d));
    add(-r.lam_l1.dot(e1));
    // Vehicle: gravity, elastic (K~0: the same split of q_2b as recover() makes), damping.
    add(r.gr0 - s * r.gh);
    add(-(r.Kr0 - s * r.Kh).dot(rec.q2b - s * pdir));
    if (on.k0_tilde) add(-s * rs_.dot(model_.KccP()));
    if (on.vehicle_damping) {
      add(-(r.Dr0 - s * r.Dh).dot(rec.q2b_rel_dot));  // damping acts on the velocity relative to the travel
      if (m2 > 0) add(-(r.Er0 - s * r.Eh).dot(e2d));
    }
    if (on.time_loads) {
      for (int j = 0; j < r.load1.size(); ++j) {
        const NodalLoad& load = model_.spec().loads[j];
        add((load.shape ? load.shape(t) : 1.0) * (r.load1(j) + r.loadr0(j) - s * r.loadh(j)));
      }
    }
    // Contact forces: on the structure at the rail point, on the vehicle at the wheel (one
    // term: on the structure the pair cancels, its parts are no scale of the balance).
    Bl_.noalias() = ws.B * r.l1;
    add((Bl_ - rs_).dot(rec.contact_force));
    // Drive: moment of the along-track traction about the displaced vehicle.
    if (sdd != 0.0) {
      add(sdd * r.Mh.dot(rec.q2b));
      if (m2 > 0) add(sdd * r.Nh.dot(e2));
    }
    // Drive on a free structure's rotation: l_1 . Q_1 (free_rotation.hpp).
    if (on.free_rotation && sdd != 0.0) add(r.l1.dot(rec.rot_force.head(m1)));
    tau(k) = T;
    if (gross) (*gross)(k) = G;
  }
}

}  // namespace flextrack::detail
