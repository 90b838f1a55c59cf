// Full-order Simbody reference model (see full_order.hpp for what it is and is not).
//
// Notation: z = Simbody coordinates of one body (nodal: z = q; modal: q = Phi z), q = absolute
// FE displacements, sigma = rail coordinate of a wheel = s + d_k, e = unit rail direction.
// Rail kinematics S(sigma): full_order_rail.cpp. Contact equation per held wheel translation
// (Eq. 1): q_w - S(sigma) u_ab - p(sigma) = 0, p = (sigma -
// sigma_w0) e, sigma_w0 the rail coordinate of the wheel node's reference position.

#include "simbody/full_order.hpp"
#include "simbody/full_order_rail.hpp"
#include "harness/cpu_time.hpp"

#include <cstdio>
#include <cstdlib>
#include <Eigen/Dense>
#include <Eigen/SparseCore>
// Debian's libSimTKcommon 3.7 is built without NDEBUG, and StateImpl.h / CacheEntryInfo change
// their layout with NDEBUG (debug-only version members): including Simbody with NDEBUG defined
// (a Release build) crashes in realizeTopology. Eigen above keeps NDEBUG (its asserts are
// expanded when its headers are read); Simbody's inline code must see the library's layout.
#ifdef NDEBUG
#undef NDEBUG
#endif
#include <Simbody.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace flextrack::validation {
namespace {

using detail::Mat3x12;
using detail::RailGeometry;
using detail::WheelKin;
using detail::buildRail;
using detail::railKinematics;


[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("runFullOrder: " + what); }

// ---- coordinates of one body -------------------------------------------------------------

struct BodyCoords {
  bool modal = false;
  int n = 0;                      // physical DOFs = coordinates (full order)
  Eigen::VectorXd mass;           // slider mass per coordinate
  Eigen::MatrixXd Phi;            // modal: n x n, Phi^T M Phi = I
  Eigen::VectorXd lambda;         // modal: eigenvalues omega^2
  Eigen::SparseMatrix<double> K;  // coordinate-space stiffness
  Eigen::SparseMatrix<double> D;  // coordinate-space damping
  Eigen::VectorXd F;              // coordinate-space constant load
  Eigen::SparseMatrix<double> Mphys;  // physical M (for z = Phi^T M q)
  std::vector<SimTK::MobilizedBodyIndex> mobod;  // per coordinate
  std::vector<int> q_index, u_index;             // Simbody indices per coordinate

  // Physical value q_j from coordinate values z.
  double phys(int j, const Eigen::VectorXd& z) const { return modal ? Phi.row(j).dot(z) : z[j]; }
  Eigen::VectorXd toCoordinates(const Eigen::VectorXd& q) const {
    if (!modal) return q;
    return Phi.transpose() * (Mphys * q);
  }
};

bool isDiagonal(const Eigen::SparseMatrix<double>& A) {
  for (int k = 0; k < A.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, k); it; ++it)
      if (it.row() != it.col() && it.value() != 0.0) return false;
  return true;
}

Eigen::VectorXd gravityVector(const FeModel& m, const Eigen::Vector3d& g) {
  // The FE input's own rigid-translation load when it has one (FeModel::rigid_load: the mass
  // matrix of the UNSUPPORTED model times a unit translation, restricted to the free DOFs; for a
  // consistent mass it is the work-equivalent load of the distributed weight). M r over the
  // free DOFs alone would leave out what the consistent mass couples into the supported DOFs'
  // neighbours. Without it: F = M r, r = g on every translational DOF (rotations: 0).
  if (m.rigid_load.rows() == m.numDofs()) return m.rigid_load * g;
  Eigen::VectorXd r = Eigen::VectorXd::Zero(m.numDofs());
  for (int node = 0; node < m.numNodes(); ++node)
    for (int c = 0; c < 3; ++c)
      if (m.dof(node, c) >= 0) r[m.dof(node, c)] = g[c];
  return m.M * r;
}

BodyCoords buildCoords(const FeModel& m, FullOrderCoordinates choice, const FullOrderDamping& damp,
                       const Eigen::Vector3d& g, const Eigen::VectorXd& extra_load,
                       const std::string& who) {
  BodyCoords b;
  b.n = m.numDofs();
  if (b.n == 0) fail(who + " has no DOFs");
  if (m.K.rows() != b.n || m.K.cols() != b.n || m.M.cols() != b.n)
    fail(who + ": M is " + std::to_string(m.M.rows()) + "x" + std::to_string(m.M.cols()) +
         ", K is " + std::to_string(m.K.rows()) + "x" + std::to_string(m.K.cols()));
  if (extra_load.size() != 0 && extra_load.size() != b.n)
    fail(who + " load has length " + std::to_string(extra_load.size()) + ", expected " +
         std::to_string(b.n));
  const bool diag = isDiagonal(m.M);
  if (choice == FullOrderCoordinates::Nodal && !diag)
    fail(who + ": nodal coordinates need a diagonal (lumped) M; use Modal for a consistent M");
  b.modal = choice == FullOrderCoordinates::Modal || (choice == FullOrderCoordinates::Auto && !diag);
  b.Mphys = m.M;
  Eigen::VectorXd F = gravityVector(m, g);
  if (extra_load.size() != 0) F += extra_load;

  if (!b.modal) {
    b.mass = Eigen::VectorXd(m.M.diagonal());
    for (int i = 0; i < b.n; ++i)
      if (!(b.mass[i] > 0))
        fail(who + ": DOF " + std::to_string(i) + " has mass " + std::to_string(b.mass[i]) +
             " (every slider needs a positive mass; Simbody gives NaN otherwise)");
    b.K = m.K;
    b.F = F;
  } else {
    const Eigen::MatrixXd Md(m.M), Kd(m.K);
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kd, Md);
    if (es.info() != Eigen::Success) fail(who + ": generalized eigenproblem (K, M) failed (M not SPD?)");
    b.Phi = es.eigenvectors();
    b.lambda = es.eigenvalues();
    b.mass = Eigen::VectorXd::Ones(b.n);
    b.K.resize(b.n, b.n);
    std::vector<Eigen::Triplet<double>> tr;
    for (int i = 0; i < b.n; ++i) tr.emplace_back(i, i, b.lambda[i]);
    b.K.setFromTriplets(tr.begin(), tr.end());
    b.F = b.Phi.transpose() * F;
  }

  // Damping in coordinates.
  b.D.resize(b.n, b.n);
  using K = FullOrderDamping::Kind;
  switch (damp.kind) {
    case K::None: break;
    case K::Rayleigh: {
      Eigen::SparseMatrix<double> Mc(b.n, b.n);
      if (b.modal) Mc.setIdentity(); else Mc = m.M;
      b.D = damp.alpha * Mc + damp.beta * b.K;
      break;
    }
    case K::Modal: {
      // Modal coordinates: D = diag(2 zeta omega). Nodal: D = M Phi diag(2 zeta omega) Phi^T M.
      Eigen::VectorXd Phi_diag;
      Eigen::MatrixXd Phi;
      Eigen::VectorXd lam;
      if (b.modal) { Phi = b.Phi; lam = b.lambda; }
      else {
        Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(m.K), Eigen::MatrixXd(m.M));
        Phi = es.eigenvectors(); lam = es.eigenvalues();
      }
      Eigen::VectorXd c(b.n);
      for (int i = 0; i < b.n; ++i) c[i] = 2 * damp.zeta * std::sqrt(std::max(lam[i], 0.0));
      if (b.modal) {
        std::vector<Eigen::Triplet<double>> tr;
        for (int i = 0; i < b.n; ++i) tr.emplace_back(i, i, c[i]);
        b.D.setFromTriplets(tr.begin(), tr.end());
      } else {
        const Eigen::MatrixXd MPhi = Eigen::MatrixXd(m.M) * Phi;
        const Eigen::MatrixXd Dd = MPhi * c.asDiagonal() * MPhi.transpose();
        b.D = Dd.sparseView();
      }
      break;
    }
    case K::Explicit: {
      if (!m.D) fail(who + ": damping kind Explicit but the FeModel has no D");
      if (b.modal) {
        const Eigen::MatrixXd Dd = b.Phi.transpose() * Eigen::MatrixXd(*m.D) * b.Phi;
        b.D = Dd.sparseView();
      } else {
        b.D = *m.D;
      }
      break;
    }
  }
  b.K.makeCompressed();
  b.D.makeCompressed();
  return b;
}

struct Shared {
  int dim = 2;
  int n_wheels = 0;
  BodyCoords b1, b2;
  std::vector<RailGeometry> rails;
  std::vector<std::array<int, 3>> wheel_dofs;  // vehicle physical DOFs of the wheel translations
  // The constraint equations: one per constrained translation (wheel, global component), in
  // wheel order; row_of[3 k + c] is the equation of component c of wheel k, -1 if left free.
  struct Row { int wheel, comp; };
  std::vector<Row> rows;
  std::vector<int> row_of;
  Eigen::Matrix<int, Eigen::Dynamic, 6> dof1;  // structure DOF map
  std::function<double(double)> s, s_dot, s_ddot;
  // Per constrained mobilizer of the contact constraint (filled after realizeModel): its index
  // in the constraint's constrained-q arrays and its global q and u indices. Every mobilizer is
  // a Slider (one q, one u). The Custom::Implementation accessors (getOneQ, addInOneQForce, ...)
  // look these up through the state cache on every call, which made a 126-coordinate model
  // spend 40 % of its time in dynamic_cast and cache lookups.
  std::vector<SimTK::ConstrainedQIndex> cm_cq;
  std::vector<SimTK::QIndex> cm_q;
  std::vector<SimTK::UIndex> cm_u;

  WheelKin kin(int k, double t) const {
    return railKinematics(rails[k], dof1, s(t) + rails[k].offset, s_dot(t), s_ddot(t));
  }
};

// ---- Simbody force: F - K z - D z-dot in each body's coordinates ---------------------------

class FeForces : public SimTK::Force::Custom::Implementation {
 public:
  explicit FeForces(const Shared* sh) : sh_(sh) {}
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>&,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const override {
    add(sh_->b1, state, mobilityForces, z1_, u1_, f1_);
    add(sh_->b2, state, mobilityForces, z2_, u2_, f2_);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override {
    return energy(sh_->b1, state, z1_) + energy(sh_->b2, state, z2_);
  }

 private:
  static void gather(const BodyCoords& b, const SimTK::Vector& v, const std::vector<int>& idx, Eigen::VectorXd& out) {
    out.resize(b.n);
    for (int i = 0; i < b.n; ++i) out[i] = v[idx[i]];
  }
  static void add(const BodyCoords& b, const SimTK::State& st, SimTK::Vector& mf,
                  Eigen::VectorXd& z, Eigen::VectorXd& u, Eigen::VectorXd& f) {
    gather(b, st.getQ(), b.q_index, z);
    gather(b, st.getU(), b.u_index, u);
    f = b.F;
    f.noalias() -= b.K * z;
    f.noalias() -= b.D * u;
    for (int i = 0; i < b.n; ++i) mf[b.u_index[i]] += f[i];
  }
  static double energy(const BodyCoords& b, const SimTK::State& st, Eigen::VectorXd& z) {
    gather(b, st.getQ(), b.q_index, z);
    return 0.5 * z.dot(b.K * z) - b.F.dot(z);
  }
  const Shared* sh_;
  mutable Eigen::VectorXd z1_, u1_, f1_, z2_, u2_, f2_;
};

// ---- Simbody constraint: q_w - S(sigma) u_ab - p(sigma) = 0 per wheel, Eq. (1) ---------------

class ContactConstraint : public SimTK::Constraint::Custom::Implementation {
 public:
  ContactConstraint(SimTK::SimbodyMatterSubsystem& matter, const Shared* sh)
      : Implementation(matter, static_cast<int>(sh->rows.size()), 0, 0), sh_(sh) {
    // Constrained coordinates: nodal -> the DOFs of the rail nodes (and wheel DOFs); modal ->
    // every coordinate of the body (each physical DOF is a combination of all of them). Each
    // mobilizer is added exactly once; cm1_/cm2_ map coordinate -> constrained mobilizer.
    cm1_.assign(sh->b1.n, -1);
    cm2_.assign(sh->b2.n, -1);
    std::vector<char> need1(sh->b1.n, 0), need2(sh->b2.n, 0);
    if (sh->b1.modal) std::fill(need1.begin(), need1.end(), 1);
    else
      for (const RailGeometry& g : sh->rails)
        for (int node : g.nodes)
          for (int c = 0; c < 6; ++c)
            if (sh->dof1(node, c) >= 0) need1[sh->dof1(node, c)] = 1;
    if (sh->b2.modal) std::fill(need2.begin(), need2.end(), 1);
    else
      for (const Shared::Row& r : sh->rows) need2[sh->wheel_dofs[r.wheel][r.comp]] = 1;
    for (int i = 0; i < sh->b1.n; ++i)
      if (need1[i]) cm1_[i] = addConstrainedMobilizer(matter.getMobilizedBody(sh->b1.mobod[i]));
    for (int i = 0; i < sh->b2.n; ++i)
      if (need2[i]) cm2_[i] = addConstrainedMobilizer(matter.getMobilizedBody(sh->b2.mobod[i]));
  }
  Implementation* clone() const override { return new ContactConstraint(*this); }

  void calcPositionErrors(const SimTK::State& state, const SimTK::Array_<SimTK::Transform, SimTK::ConstrainedBodyIndex>&,
                          const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& cq,
                          SimTK::Array_<SimTK::Real>& perr) const override {
    auto getq = [&](int cm) { return cq[sh_->cm_cq[cm]]; };
    gatherAll(getq, z1_, z2_);
    for (int k = 0; k < sh_->n_wheels; ++k) {
      const WheelKin w = sh_->kin(k, state.getTime());
      Eigen::Matrix<double, 12, 1> uab; nodal(w, z1_, uab);
      const Eigen::Vector3d r = w.S * uab + w.p;
      forRows(k, [&](int j, int c) { perr[j] = sh_->b2.phys(sh_->wheel_dofs[k][c], z2_) - r[c]; });
    }
  }
  void calcPositionDotErrors(const SimTK::State& state, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
                             const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& cqd,
                             SimTK::Array_<SimTK::Real>& pverr) const override {
    const SimTK::Vector& q = state.getQ();
    auto getq = [&](int cm) { return q[sh_->cm_q[cm]]; };
    auto getqd = [&](int cm) { return cqd[sh_->cm_cq[cm]]; };
    gatherAll(getq, z1_, z2_);
    gatherAll(getqd, zd1_, zd2_);
    for (int k = 0; k < sh_->n_wheels; ++k) {
      const WheelKin w = sh_->kin(k, state.getTime());
      Eigen::Matrix<double, 12, 1> uab, uabd; nodal(w, z1_, uab); nodal(w, zd1_, uabd);
      // d/dt (S u + p) = S u-dot + s-dot (S' u + e)
      const Eigen::Vector3d r = w.S * uabd + w.sdot * (w.S1 * uab + w.e);
      forRows(k, [&](int j, int c) { pverr[j] = sh_->b2.phys(sh_->wheel_dofs[k][c], zd2_) - r[c]; });
    }
  }
  void calcPositionDotDotErrors(const SimTK::State& state, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
                                const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& cqdd,
                                SimTK::Array_<SimTK::Real>& paerr) const override {
    const SimTK::Vector& q = state.getQ();
    const SimTK::Vector& u = state.getU();  // Slider: q-dot = u
    auto getq = [&](int cm) { return q[sh_->cm_q[cm]]; };
    auto getqd = [&](int cm) { return u[sh_->cm_u[cm]]; };
    auto getqdd = [&](int cm) { return cqdd[sh_->cm_cq[cm]]; };
    gatherAll(getq, z1_, z2_);
    gatherAll(getqd, zd1_, zd2_);
    gatherAll(getqdd, zdd1_, zdd2_);
    for (int k = 0; k < sh_->n_wheels; ++k) {
      const WheelKin w = sh_->kin(k, state.getTime());
      Eigen::Matrix<double, 12, 1> uab, uabd, uabdd;
      nodal(w, z1_, uab); nodal(w, zd1_, uabd); nodal(w, zdd1_, uabdd);
      // d2/dt2 (S u + p) = S u-ddot + 2 s-dot S' u-dot + (s-dot^2 S'' + s-ddot S') u + s-ddot e
      const Eigen::Vector3d r = w.S * uabdd + 2 * w.sdot * (w.S1 * uabd) +
                                (w.sdot * w.sdot * w.S2 + w.sddot * w.S1) * uab + w.sddot * w.e;
      forRows(k, [&](int j, int c) { paerr[j] = sh_->b2.phys(sh_->wheel_dofs[k][c], zdd2_) - r[c]; });
    }
  }
  void addInPositionConstraintForces(const SimTK::State& state, const SimTK::Array_<SimTK::Real>& mult,
                                     SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
                                     SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qForces) const override {
    // q-forces = (d perr / d z)^T lambda (Simbody applies minus these).
    for (int k = 0; k < sh_->n_wheels; ++k) {
      const WheelKin w = sh_->kin(k, state.getTime());
      forRows(k, [&](int row, int c) {
        const double lam = mult[row];
        addPhys(sh_->b2, cm2_, sh_->wheel_dofs[k][c], lam, state, qForces);
        if (!w.on) return;
        for (int j = 0; j < 12; ++j)
          if (w.dofs[j] >= 0 && w.S(c, j) != 0.0) addPhys(sh_->b1, cm1_, w.dofs[j], -lam * w.S(c, j), state, qForces);
      });
    }
  }

 private:
  // f(equation, component) for each constrained component of wheel k.
  template <class F>
  void forRows(int k, F f) const {
    for (int c = 0; c < sh_->dim; ++c)
      if (const int j = sh_->row_of[3 * k + c]; j >= 0) f(j, c);
  }
  // Fill the coordinate vectors of both bodies (constrained ones only; others are 0 and
  // never read: nodal rows touch rail/wheel DOFs only).
  template <class Get>
  void gatherAll(Get get, Eigen::VectorXd& z1, Eigen::VectorXd& z2) const {
    z1.setZero(sh_->b1.n);
    z2.setZero(sh_->b2.n);
    for (int i = 0; i < sh_->b1.n; ++i) if (cm1_[i] >= 0) z1[i] = get(cm1_[i]);
    for (int i = 0; i < sh_->b2.n; ++i) if (cm2_[i] >= 0) z2[i] = get(cm2_[i]);
  }
  void nodal(const WheelKin& w, const Eigen::VectorXd& z1, Eigen::Matrix<double, 12, 1>& u) const {
    for (int j = 0; j < 12; ++j) u[j] = w.dofs[j] >= 0 ? sh_->b1.phys(w.dofs[j], z1) : 0.0;
  }
  // Add f * d q_j / d z to the q-forces of the coordinates of physical DOF j.
  void addPhys(const BodyCoords& b, const std::vector<int>& cm, int j, double f, const SimTK::State& state,
               SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qForces) const {
    if (!b.modal) {
      qForces[sh_->cm_cq[cm[j]]] += f;
      return;
    }
    for (int i = 0; i < b.n; ++i) qForces[sh_->cm_cq[cm[i]]] += f * b.Phi(j, i);
  }
  const Shared* sh_;
  std::vector<int> cm1_, cm2_;
  mutable Eigen::VectorXd z1_, z2_, zd1_, zd2_, zdd1_, zdd2_;
};

// ---- the assembled Simbody model ------------------------------------------------------------

struct Model {
  Shared sh;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::Constraint::Custom contact;
  SimTK::State state;

  explicit Model(const FullOrderScene& sc) {
    validate(sc);
    sh.dim = sc.structure.dim;
    sh.n_wheels = static_cast<int>(sc.wheel_nodes.size());
    sh.dof1 = sc.structure.dof;
    sh.s = sc.s; sh.s_dot = sc.s_dot; sh.s_ddot = sc.s_ddot;
    sh.b1 = buildCoords(sc.structure, sc.structure_coordinates, sc.structure_damping, sc.gravity, sc.structure_load, "structure");
    sh.b2 = buildCoords(sc.vehicle, sc.vehicle_coordinates, sc.vehicle_damping, sc.gravity, sc.vehicle_load, "vehicle");
    for (int k = 0; k < sh.n_wheels; ++k) {
      const int node = sc.wheel_nodes[k];
      std::array<int, 3> wd{-1, -1, -1};
      for (int c = 0; c < sh.dim; ++c) {
        wd[c] = sc.vehicle.dof(node, c);
        if (wd[c] < 0) fail("wheel_nodes[" + std::to_string(k) + "] = " + std::to_string(node) + " has no translational DOF " + std::to_string(c));
      }
      sh.wheel_dofs.push_back(wd);
      for (int c = 0; c < 3; ++c) {
        const bool held = c < sh.dim && (sc.wheel_constrained.empty() || sc.wheel_constrained[k][c]);
        sh.row_of.push_back(held ? static_cast<int>(sh.rows.size()) : -1);
        if (held) sh.rows.push_back({k, c});
      }
      sh.rails.push_back(buildRail(sc.structure, sc.rails[k], sc.vehicle.nodes.row(node).transpose(), k));
    }
    // One slider on Ground per coordinate: q = z, q-dot = u.
    auto addSliders = [&](BodyCoords& b) {
      for (int i = 0; i < b.n; ++i) {
        SimTK::Body::Rigid body(SimTK::MassProperties(b.mass[i], SimTK::Vec3(0), SimTK::UnitInertia(1)));
        SimTK::MobilizedBody::Slider sl(matter.Ground(), SimTK::Transform(), body, SimTK::Transform());
        b.mobod.push_back(sl.getMobilizedBodyIndex());
      }
    };
    addSliders(sh.b1);
    addSliders(sh.b2);
    SimTK::Force::Custom(forces, new FeForces(&sh));
    contact = SimTK::Constraint::Custom(new ContactConstraint(matter, &sh));
    system.realizeTopology();
    state = system.getDefaultState();
    system.realizeModel(state);
    auto indices = [&](BodyCoords& b) {
      for (int i = 0; i < b.n; ++i) {
        const SimTK::MobilizedBody& mb = matter.getMobilizedBody(b.mobod[i]);
        b.q_index.push_back(mb.getFirstQIndex(state));
        b.u_index.push_back(mb.getFirstUIndex(state));
      }
    };
    indices(sh.b1);
    indices(sh.b2);
    system.realize(state, SimTK::Stage::Instance);  // constrained-q indices are Instance-stage data
    const int ncm = contact.getNumConstrainedMobilizers();
    for (int cm = 0; cm < ncm; ++cm) {
      const SimTK::ConstrainedMobilizerIndex c(cm);
      if (contact.getNumConstrainedQ(state, c) != 1 || contact.getNumConstrainedU(state, c) != 1)
        fail("contact constraint: mobilizer " + std::to_string(cm) + " is not a one-coordinate slider");
      sh.cm_cq.push_back(contact.getConstrainedQIndex(state, c, SimTK::MobilizerQIndex(0)));
      sh.cm_q.push_back(contact.getQIndexOfConstrainedQ(state, sh.cm_cq.back()));
      sh.cm_u.push_back(contact.getUIndexOfConstrainedU(state, contact.getConstrainedUIndex(state, c, SimTK::MobilizerUIndex(0))));
    }
  }

  static void validate(const FullOrderScene& sc) {
    if (sc.structure.dim != 2 && sc.structure.dim != 3) fail("structure.dim must be 2 or 3");
    if (sc.vehicle.dim != sc.structure.dim) fail("vehicle.dim differs from structure.dim");
    if (sc.wheel_nodes.empty()) fail("no wheel_nodes");
    if (sc.rails.size() != sc.wheel_nodes.size())
      fail("rails has " + std::to_string(sc.rails.size()) + " entries, wheel_nodes " + std::to_string(sc.wheel_nodes.size()));
    if (!sc.s || !sc.s_dot || !sc.s_ddot) fail("motion s, s_dot, s_ddot must all be set");
    if (!sc.wheel_constrained.empty() && sc.wheel_constrained.size() != sc.wheel_nodes.size())
      fail("wheel_constrained has " + std::to_string(sc.wheel_constrained.size()) + " entries, wheel_nodes " +
           std::to_string(sc.wheel_nodes.size()) + " (give one per wheel, or none: all held)");
    for (size_t k = 0; k < sc.wheel_nodes.size(); ++k)
      if (sc.wheel_nodes[k] < 0 || sc.wheel_nodes[k] >= sc.vehicle.numNodes())
        fail("wheel_nodes[" + std::to_string(k) + "] = " + std::to_string(sc.wheel_nodes[k]) + " is not a vehicle node");
    const int n1 = sc.structure.numDofs(), n2 = sc.vehicle.numDofs();
    auto chk = [&](const Eigen::VectorXd& v, int n, const char* name) {
      if (v.size() != 0 && v.size() != n) fail(std::string(name) + " has length " + std::to_string(v.size()) + ", expected " + std::to_string(n));
    };
    chk(sc.structure_q0, n1, "structure_q0");
    chk(sc.structure_u0, n1, "structure_u0");
    chk(sc.vehicle_q0, n2, "vehicle_q0");
  }

  int nu() const { return sh.b1.n + sh.b2.n; }

  // Coordinates z of both bodies from the state.
  void getZ(const SimTK::State& st, Eigen::VectorXd& z1, Eigen::VectorXd& z2, bool velocity) const {
    const SimTK::Vector& v = velocity ? st.getU() : st.getQ();
    z1.resize(sh.b1.n); z2.resize(sh.b2.n);
    for (int i = 0; i < sh.b1.n; ++i) z1[i] = v[velocity ? sh.b1.u_index[i] : sh.b1.q_index[i]];
    for (int i = 0; i < sh.b2.n; ++i) z2[i] = v[velocity ? sh.b2.u_index[i] : sh.b2.q_index[i]];
  }

  // Initial state at t0: structure from q0/u0, vehicle = rigid travel of wheel 0 (+ given
  // deformation), wheel DOFs from Eq. (1) and its time derivative.
  void setInitial(const FullOrderScene& sc, double t0) {
    state.setTime(t0);
    const int n1 = sh.b1.n, n2 = sh.b2.n;
    const Eigen::VectorXd q1 = sc.structure_q0.size() ? sc.structure_q0 : Eigen::VectorXd::Zero(n1);
    const Eigen::VectorXd u1 = sc.structure_u0.size() ? sc.structure_u0 : Eigen::VectorXd::Zero(n1);
    Eigen::VectorXd q2 = sc.vehicle_q0.size() ? sc.vehicle_q0 : Eigen::VectorXd::Zero(n2);
    Eigen::VectorXd u2 = Eigen::VectorXd::Zero(n2);
    const WheelKin w0 = sh.kin(0, t0);
    for (int node = 0; node < sc.vehicle.numNodes(); ++node)
      for (int c = 0; c < sh.dim; ++c)
        if (int j = sc.vehicle.dof(node, c); j >= 0) { q2[j] += w0.p[c]; u2[j] += w0.sdot * w0.e[c]; }
    for (int k = 0; k < sh.n_wheels; ++k) {
      const WheelKin w = sh.kin(k, t0);
      Eigen::Matrix<double, 12, 1> uab = Eigen::Matrix<double, 12, 1>::Zero(), uabd = uab;
      for (int j = 0; j < 12; ++j) if (w.dofs[j] >= 0) { uab[j] = q1[w.dofs[j]]; uabd[j] = u1[w.dofs[j]]; }
      const Eigen::Vector3d r = w.S * uab + w.p;
      const Eigen::Vector3d rd = w.S * uabd + w.sdot * (w.S1 * uab + w.e);
      for (int c = 0; c < sh.dim; ++c)
        if (sh.row_of[3 * k + c] >= 0) { q2[sh.wheel_dofs[k][c]] = r[c]; u2[sh.wheel_dofs[k][c]] = rd[c]; }
    }
    const Eigen::VectorXd z1 = sh.b1.toCoordinates(q1), zd1 = sh.b1.toCoordinates(u1);
    const Eigen::VectorXd z2 = sh.b2.toCoordinates(q2), zd2 = sh.b2.toCoordinates(u2);
    for (int i = 0; i < n1; ++i) { state.updQ()[sh.b1.q_index[i]] = z1[i]; state.updU()[sh.b1.u_index[i]] = zd1[i]; }
    for (int i = 0; i < n2; ++i) { state.updQ()[sh.b2.q_index[i]] = z2[i]; state.updU()[sh.b2.u_index[i]] = zd2[i]; }
  }

  // Velocity-constraint Jacobian A (m x nu, coordinate order [z1, z2]) and c: velocity error
  // = A z-dot + c.
  void velocityConstraint(const SimTK::State& st, Eigen::MatrixXd& A, Eigen::VectorXd& c) const {
    const int m = static_cast<int>(sh.rows.size()), n1 = sh.b1.n;
    A.setZero(m, nu()); c.setZero(m);
    Eigen::VectorXd z1, z2; getZ(st, z1, z2, false);
    for (int k = 0; k < sh.n_wheels; ++k) {
      const WheelKin w = sh.kin(k, st.getTime());
      Eigen::Matrix<double, 12, 1> uab = Eigen::Matrix<double, 12, 1>::Zero();
      for (int j = 0; j < 12; ++j) if (w.dofs[j] >= 0) uab[j] = sh.b1.phys(w.dofs[j], z1);
      const Eigen::Vector3d cc = -w.sdot * (w.S1 * uab + w.e);
      for (int ci = 0; ci < sh.dim; ++ci) {
        const int row = sh.row_of[3 * k + ci];
        if (row < 0) continue;
        c[row] = cc[ci];
        const int jw = sh.wheel_dofs[k][ci];
        if (sh.b2.modal) A.row(row).segment(n1, sh.b2.n) += sh.b2.Phi.row(jw); else A(row, n1 + jw) += 1;
        for (int j = 0; j < 12; ++j) {
          if (w.dofs[j] < 0 || w.S(ci, j) == 0.0) continue;
          if (sh.b1.modal) A.row(row).head(n1) -= w.S(ci, j) * sh.b1.Phi.row(w.dofs[j]);
          else A(row, w.dofs[j]) -= w.S(ci, j);
        }
      }
    }
  }
};

std::unique_ptr<SimTK::Integrator> makeIntegrator(const std::string& name, const SimTK::MultibodySystem& sys) {
  if (name == "rkm") return std::make_unique<SimTK::RungeKuttaMersonIntegrator>(sys);
  if (name == "rkf") return std::make_unique<SimTK::RungeKuttaFeldbergIntegrator>(sys);
  if (name == "rk3") return std::make_unique<SimTK::RungeKutta3Integrator>(sys);
  if (name == "rk2") return std::make_unique<SimTK::RungeKutta2Integrator>(sys);
  if (name == "cpodes") return std::make_unique<SimTK::CPodesIntegrator>(sys, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
  if (name == "verlet") return std::make_unique<SimTK::VerletIntegrator>(sys);
  if (name == "see2") return std::make_unique<SimTK::SemiExplicitEuler2Integrator>(sys);
  fail("unknown integrator '" + name + "' (expected rkm, rkf, rk3, rk2, cpodes, verlet or see2)");
}

// A segment boundary: the old segment ends at t_lo, the new one starts at t_hi (t_hi - t_lo is
// a few ulp; on the far side of the crossed rail node).
struct Boundary {
  double t_lo, t_hi;
  int wheel = -1, rail_node = -1;  // -1: a motion breakpoint
};

std::vector<Boundary> findBoundaries(const Shared& sh, const FullOrderScene& sc, const FullOrderOptions& o, double t0, double t1) {
  std::vector<Boundary> out;
  // Sampling grid for the sign changes of s(t) + d_k - sigma_i (s is smooth; a node crossed
  // and re-crossed between two samples 1/4000 of the run apart would be missed).
  const int ns = 4000;
  std::vector<double> ts(ns + 1);
  for (int i = 0; i <= ns; ++i) ts[i] = t0 + (t1 - t0) * i / ns;
  for (int k = 0; k < sh.n_wheels; ++k) {
    const RailGeometry& g = sh.rails[k];
    const int nn = static_cast<int>(g.sigma.size());
    for (int i = 0; i < nn; ++i) {
      const bool end_node = i == 0 || i == nn - 1;
      if (!end_node && !o.restart_at_rail_nodes) continue;
      auto side = [&](double t) {
        const double gval = sh.s(t) + g.offset - g.sigma[i];
        return gval > 0 || (gval == 0 && sh.s_dot(t) >= 0);
      };
      bool prev = side(ts[0]);
      for (int j = 1; j <= ns; ++j) {
        const bool cur = side(ts[j]);
        if (cur != prev) {
          double lo = ts[j - 1], hi = ts[j];
          for (int it = 0; it < 200 && hi - lo > 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(hi)); ++it) {
            const double mid = 0.5 * (lo + hi);
            if (side(mid) == prev) lo = mid; else hi = mid;
          }
          out.push_back({lo, hi, k, i});
        }
        prev = cur;
      }
    }
  }
  for (double tb : sc.motion_breakpoints)
    if (tb > t0 && tb < t1) out.push_back({tb, tb, -1, -1});
  std::sort(out.begin(), out.end(), [](const Boundary& a, const Boundary& b) { return a.t_lo < b.t_lo; });
  return out;
}

double maxAbs(const SimTK::Vector& v) {
  double m = 0;
  for (int i = 0; i < v.size(); ++i) m = std::max(m, std::abs(v[i]));
  return m;
}

void checkRunOptions(const FullOrderScene& scene, const FullOrderOptions& options) {
  if (options.output_times.empty()) fail("options.output_times is empty");
  for (size_t i = 0; i < options.output_times.size(); ++i)
    if (options.output_times[i] < options.t0 || (i > 0 && options.output_times[i] <= options.output_times[i - 1]))
      fail("options.output_times must be increasing and >= t0 (entry " + std::to_string(i) + ")");
  for (int p : options.probes)
    if (p < 0 || p >= scene.structure.numDofs()) fail("probe " + std::to_string(p) + " is not a structure DOF");
  for (int p : options.vehicle_probes)
    if (p < 0 || p >= scene.vehicle.numDofs()) fail("vehicle probe " + std::to_string(p) + " is not a vehicle DOF");
}

// The sampled outputs of a run, one row per output time recorded so far.
struct Recorder {
  const Model& model;
  const FullOrderOptions& options;
  Eigen::VectorXd times, cerr;
  Eigen::MatrixXd probes, probe_v, vprobes, vprobes_a;
  std::vector<Eigen::MatrixXd> fc;
  int recorded = 0;

  Recorder(const Model& m, const FullOrderOptions& o)
      : model(m), options(o), times(o.output_times.size()), cerr(o.output_times.size()),
        probes(o.output_times.size(), o.probes.size()), probe_v(o.output_times.size(), o.probes.size()),
        vprobes(o.output_times.size(), o.vehicle_probes.size()),
        vprobes_a(o.output_times.size(), o.vehicle_probes.size()),
        fc(m.sh.n_wheels, Eigen::MatrixXd(o.output_times.size(), m.sh.dim)) {}

  void record(const SimTK::State& st) {
    const Shared& sh = model.sh;
    SimTK::State copy = st;
    model.system.realize(copy, SimTK::Stage::Acceleration);
    Eigen::VectorXd z1, z2, zd1, zd2;
    model.getZ(copy, z1, z2, false);
    model.getZ(copy, zd1, zd2, true);
    times[recorded] = copy.getTime();
    for (int p = 0; p < probes.cols(); ++p) {
      probes(recorded, p) = sh.b1.phys(options.probes[p], z1);
      probe_v(recorded, p) = sh.b1.phys(options.probes[p], zd1);
    }
    // The vehicle's accelerations: u-dot of its coordinates (realized above), mapped like z.
    Eigen::VectorXd zdd2(sh.b2.n);
    for (int i = 0; i < sh.b2.n; ++i) zdd2[i] = copy.getUDot()[sh.b2.u_index[i]];
    for (int p = 0; p < vprobes.cols(); ++p) {
      vprobes(recorded, p) = sh.b2.phys(options.vehicle_probes[p], z2);
      vprobes_a(recorded, p) = sh.b2.phys(options.vehicle_probes[p], zdd2);
    }
    // lambda = force on the structure (Simbody applies -A^T lambda: on the wheel -lambda).
    const SimTK::Vector lam = model.contact.getMultipliersAsVector(copy);
    // Off the rails the multiplier is the force on the rigid track: the structure gets 0.
    for (int k = 0; k < sh.n_wheels; ++k) {
      const bool on = sh.kin(k, copy.getTime()).on;
      for (int c = 0; c < sh.dim; ++c) {
        const int j = sh.row_of[3 * k + c];
        fc[k](recorded, c) = on && j >= 0 ? lam[j] : 0.0;
      }
    }
    cerr[recorded] = maxAbs(copy.getQErr());
    ++recorded;
  }

  void copyTo(FullOrderResult& res) const {
    res.times = times.head(recorded);
    res.probes = probes.topRows(recorded);
    res.probe_velocities = probe_v.topRows(recorded);
    res.vehicle_probes = vprobes.topRows(recorded);
    res.vehicle_probe_accelerations = vprobes_a.topRows(recorded);
    res.constraint_error = cerr.head(recorded);
    for (const auto& f : fc) res.contact_forces.push_back(f.topRows(recorded));
  }
};

// Integrates from `state` to t_end with a fresh integrator, recording every output time up to
// t_end (next_out: the first output not recorded yet). Returns the state at t_end.
SimTK::State integrateSegment(Model& model, const FullOrderOptions& options, const SimTK::State& state, double t_end,
                              Recorder& rec, int& next_out, FullOrderResult& res) {
  const int nt = static_cast<int>(options.output_times.size());
  auto integ = makeIntegrator(options.integrator, model.system);
  integ->setAccuracy(options.accuracy);
  integ->setConstraintTolerance(options.constraint_tolerance);
  if (options.max_step > 0) integ->setMaximumStepSize(options.max_step);
  integ->setFinalTime(t_end);
  integ->initialize(state);
  ++res.segments;
  // stepTo may return before reaching the report time (the first call after initialize
  // returns StartOfContinuousInterval without stepping): repeat until it is reached.
  auto advanceTo = [&](double tr) {
    while (integ->getTime() < tr) {
      integ->stepTo(tr, t_end);
      if (std::getenv("FLEXTRACK_SIMBODY_TRACE")) std::fprintf(stderr, "t %.6g steps %d attempts %d fails %d proj %d\n", integ->getTime(), integ->getNumStepsTaken(), integ->getNumStepsAttempted(), integ->getNumErrorTestFailures(), integ->getNumProjectionFailures());
      if (integ->isSimulationOver() && integ->getTime() < tr)
        throw std::runtime_error("integrator stopped early: " +
                                 SimTK::Integrator::getTerminationReasonString(integ->getTerminationReason()));
    }
  };
  while (next_out < nt && options.output_times[next_out] <= t_end) {
    advanceTo(options.output_times[next_out]);
    rec.record(integ->getState());
    ++next_out;
  }
  advanceTo(t_end);
  res.steps += integ->getNumStepsTaken();
  res.realizations += integ->getNumRealizations();
  return integ->getState();
}

// Boundary b: moves `state` to the far side of the crossed node (t_hi) and applies the velocity
// jump, the impulse that makes the velocities satisfy the new constraint.
void applyBoundaryJump(Model& model, const FullOrderOptions& options, const Boundary& b, SimTK::State& state,
                       FullOrderResult& res) {
  const Shared& sh = model.sh;
  state.setTime(b.t_hi);
  model.system.realize(state, SimTK::Stage::Position);
  Eigen::MatrixXd A; Eigen::VectorXd c;
  model.velocityConstraint(state, A, c);
  Eigen::VectorXd z1, z2, zd1, zd2;
  model.getZ(state, z1, z2, false);
  model.getZ(state, zd1, zd2, true);
  Eigen::VectorXd zd(model.nu());
  zd << zd1, zd2;
  const Eigen::VectorXd verr = A * zd + c;
  // Position jump (leaving or entering a rail where it is not where the rigid track is)
  // cannot be fixed by an impulse: report it.
  const double perr = maxAbs(state.getQErr());
  if (b.wheel >= 0 && perr > 100 * options.constraint_tolerance) {
    std::ostringstream m;
    m << "wheel " << b.wheel << " crosses rail node " << b.rail_node << " at t = " << b.t_hi
      << " with a position jump " << perr << " m (a wheel may enter or leave a rail only where the "
      << "rail displacement is zero, e.g. over a support)";
    throw std::runtime_error(m.str());
  }
  Eigen::VectorXd winv(model.nu());
  winv << sh.b1.mass.cwiseInverse(), sh.b2.mass.cwiseInverse();
  if (options.jump == JumpTreatment::KeepStructureVelocity) winv.head(sh.b1.n).setZero();
  const Eigen::MatrixXd AW = A * winv.asDiagonal();
  const Eigen::MatrixXd S = AW * A.transpose();
  const Eigen::VectorXd lam = S.ldlt().solve(verr);  // impulse (A M^-1 A^T)^-1 verr
  zd -= AW.transpose() * lam;                           // u+ = u- - M^-1 A^T lambda
  for (int i = 0; i < sh.b1.n; ++i) state.updU()[sh.b1.u_index[i]] = zd[i];
  for (int i = 0; i < sh.b2.n; ++i) state.updU()[sh.b2.u_index[i]] = zd[sh.b1.n + i];
  if (b.wheel >= 0) res.events.push_back({b.t_hi, b.wheel, b.rail_node, verr.norm(), lam.norm()});
  if (std::getenv("FLEXTRACK_SIMBODY_TRACE")) std::fprintf(stderr, "boundary t %.9g wheel %d node %d perr %g verr %g impulse %g\n", b.t_hi, b.wheel, b.rail_node, perr, verr.norm(), lam.norm());
}

// Integrates segment by segment between the boundaries (the last one at t1), applying each
// boundary's velocity jump. Returns the number of output times recorded.
int integrateSegments(Model& model, const FullOrderOptions& options, const std::vector<Boundary>& bounds, double t0,
                      double t1, SimTK::State& state, Recorder& rec, FullOrderResult& res) {
  const int nt = static_cast<int>(options.output_times.size());
  int next_out = 0;
  // Release the initial state: the constraint is satisfied by construction (setInitial).
  for (size_t seg = 0; seg < bounds.size(); ++seg) {
    const double t_end = bounds[seg].t_lo;
    if (t_end < state.getTime()) continue;
    state = integrateSegment(model, options, state, t_end, rec, next_out, res);
    if (seg + 1 == bounds.size()) break;
    const Boundary& b = bounds[seg];
    // A wheel leaving the rail at the last output time (a run that ends "at exit"): there is
    // nothing to integrate beyond it, and the far side may not be reachable (a free structure
    // whose rail end is displaced from the rigid exit track). The remaining outputs, a few ulp
    // after t_lo, are the state at t_lo: the left limit, as the last step of the reduced run.
    // (1e-9 of the run: the exit time of the scene and the root of s(t) + offset = L found
    // here differ by rounding; the wheel travels 1e-9 of the run in between.)
    if (b.wheel >= 0 && b.t_hi >= t1 - 1e-9 * (t1 - t0)) {
      while (next_out < nt) {
        rec.record(state);
        rec.times[rec.recorded - 1] = options.output_times[next_out];
        ++next_out;
      }
      break;
    }
    applyBoundaryJump(model, options, b, state, res);
  }
  return next_out;
}

}  // namespace

FullOrderResult runFullOrder(const FullOrderScene& scene, const FullOrderOptions& options) {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = processCpuSeconds();
  FullOrderResult res;
  checkRunOptions(scene, options);

  Model model(scene);
  const Shared& sh = model.sh;
  makeIntegrator(options.integrator, model.system);  // validate the name before running
  res.num_bodies = model.matter.getNumBodies() - 1;
  res.num_coordinates = model.state.getNQ();
  res.structure_coordinates = sh.b1.modal ? "modal" : "nodal";
  res.vehicle_coordinates = sh.b2.modal ? "modal" : "nodal";
  Recorder rec(model, options);

  const double t0 = options.t0, t1 = options.output_times.back();
  model.setInitial(scene, t0);
  model.system.realize(model.state, SimTK::Stage::Position);
  res.num_constraints = model.state.getNMultipliers();
  std::vector<Boundary> bounds = findBoundaries(sh, scene, options, t0, t1);
  bounds.push_back({t1, t1, -1, -1});

  SimTK::State state = model.state;
  try {
    const int reached = integrateSegments(model, options, bounds, t0, t1, state, rec, res);
    res.ok = reached == static_cast<int>(options.output_times.size());
    if (!res.ok) res.message = "not all output times were reached";
  } catch (const std::exception& ex) {
    res.ok = false;
    std::ostringstream m;
    m << "Simbody integration (" << options.integrator << ", accuracy " << options.accuracy
      << ", constraint tolerance " << options.constraint_tolerance << ") failed at t = "
      << state.getTime() << ": " << ex.what();
    res.message = m.str();
  }
  rec.copyTo(res);
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  res.cpu_seconds = processCpuSeconds() - cpu0;
  return res;
}

FullOrderStatic solveStaticFullOrder(const FullOrderScene& scene, double t, double tolerance) {
  Model model(scene);
  const Shared& sh = model.sh;
  model.setInitial(scene, t);
  SimTK::State& st = model.state;
  st.updU() = 0;  // static: u = 0 (a parked vehicle: s-dot = 0, no rheonomic velocity terms)
  const int n = model.nu(), m = static_cast<int>(sh.rows.size());
  auto setZ = [&](const Eigen::VectorXd& z) {
    for (int i = 0; i < sh.b1.n; ++i) st.updQ()[sh.b1.q_index[i]] = z[i];
    for (int i = 0; i < sh.b2.n; ++i) st.updQ()[sh.b2.q_index[i]] = z[sh.b1.n + i];
  };
  // Residuals evaluated by Simbody: constrained accelerations udot (zero at equilibrium:
  // M udot = f - A^T lambda with lambda from the acceleration constraint) and position errors.
  auto residual = [&](const Eigen::VectorXd& z, Eigen::VectorXd& udot, Eigen::VectorXd& perr) {
    setZ(z);
    model.system.realize(st, SimTK::Stage::Acceleration);
    udot.resize(n);
    for (int i = 0; i < sh.b1.n; ++i) udot[i] = st.getUDot()[sh.b1.u_index[i]];
    for (int i = 0; i < sh.b2.n; ++i) udot[sh.b1.n + i] = st.getUDot()[sh.b2.u_index[i]];
    perr.resize(m);
    for (int i = 0; i < m; ++i) perr[i] = st.getQErr()[i];
  };
  Eigen::VectorXd z1, z2;
  model.getZ(st, z1, z2, false);
  Eigen::VectorXd z(n);
  z << z1, z2;
  Eigen::VectorXd r, p, r2, p2;
  FullOrderStatic out;
  residual(z, r, p);
  // Newton on [udot(z); perr(z)] = 0 with a finite-difference Jacobian. The model is linear in
  // z at fixed t, so the differences are exact up to rounding for any step; one iteration
  // converges, the others polish the rounding.
  for (int it = 0; it < 4 && r.lpNorm<Eigen::Infinity>() > tolerance; ++it) {
    Eigen::MatrixXd J(n + m, n);
    const double h = 1e-3;
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd zp = z;
      zp[j] += h;
      residual(zp, r2, p2);
      J.col(j).head(n) = (r2 - r) / h;
      J.col(j).tail(m) = (p2 - p) / h;
    }
    Eigen::VectorXd rhs(n + m);
    rhs << -r, -p;
    z += J.colPivHouseholderQr().solve(rhs);
    residual(z, r, p);
    ++out.iterations;
  }
  out.residual_acceleration = r.lpNorm<Eigen::Infinity>();
  model.getZ(st, z1, z2, false);
  out.structure_q = sh.b1.modal ? Eigen::VectorXd(sh.b1.Phi * z1) : z1;
  out.vehicle_q = sh.b2.modal ? Eigen::VectorXd(sh.b2.Phi * z2) : z2;
  const SimTK::Vector lam = model.contact.getMultipliersAsVector(st);
  for (int k = 0; k < sh.n_wheels; ++k) {
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    for (int c = 0; c < sh.dim; ++c)
      if (const int j = sh.row_of[3 * k + c]; j >= 0) f[c] = lam[j];
    out.contact_forces.push_back(f);
  }
  out.constraint_error = maxAbs(st.getQErr());
  out.num_bodies = model.matter.getNumBodies() - 1;
  out.num_coordinates = st.getNQ();
  out.num_constraints = st.getNMultipliers();
  return out;
}

}  // namespace flextrack::validation
