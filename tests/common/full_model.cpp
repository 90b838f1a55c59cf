#include "common/full_model.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "common/core_fixtures.hpp"
#include "common/fixtures.hpp"
#include "flextrack/algorithm/evaluate.hpp"
#include "flextrack/algorithm/recover.hpp"

namespace flextrack::testing {

std::vector<int> chain(const FeModel& m, const std::vector<int>& nodes) {
  std::vector<int> out;
  for (size_t i = 0; i + 1 < nodes.size(); ++i)
    for (int e = 0; e < static_cast<int>(m.elements.size()); ++e) {
      const Element& el = m.elements[e];
      if ((el.a == nodes[i] && el.b == nodes[i + 1]) || (el.b == nodes[i] && el.a == nodes[i + 1])) out.push_back(e);
    }
  return out;
}

ModelSpec fullModelScene(int dim) {
  ModelSpec spec;
  if (dim == 2) {
    spec.structure = makeBeam(2, 6.0, 6, testBeamSection(), MassKind::Consistent, BeamEnds::PinnedPinned);
    Rail r;
    r.elements = chain(spec.structure, {0, 1, 2, 3, 4, 5, 6});
    r.approach_length = r.exit_length = 3;
    spec.rails = {r};
    Eigen::MatrixX3d w(2, 3);
    w << 1.3, 0, 0, 2.9, 0, 0;
    spec.vehicle = springVehicle(2, w, Eigen::Vector3d(2.0, 0.8, 0), 4e5, 20, 300);
    spec.wheels = {Wheel{0, 0}, Wheel{1, 0}};
    spec.gravity = Eigen::Vector3d(0, -9.81, 0);
  } else {
    BeamSection lon = testBeamSection();
    lon.A = 2e-3;
    lon.Iz = lon.Iy = 2e-6;
    lon.J = 4e-6;
    BeamSection web = lon;
    web.A = 1e-3;
    spec.structure = makeBoxTruss(3, 1.0, 1.0, lon, web, MassKind::Consistent);
    const int nb = 4;
    Rail r0, r1;
    r0.elements = chain(spec.structure, {0, 1, 2, 3});
    r1.elements = chain(spec.structure, {nb, nb + 1, nb + 2, nb + 3});
    r0.approach_length = r0.exit_length = r1.approach_length = r1.exit_length = 3;
    spec.rails = {r0, r1};
    Eigen::MatrixX3d w(3, 3);
    w << 0.4, 0, 0, 1.7, 0, 0, 1.1, 1.0, 0;
    spec.vehicle = springVehicle(3, w, Eigen::Vector3d(1.0, 0.5, 0.9), 4e5, 5, 60);
    spec.wheels = {Wheel{0, 0}, Wheel{1, 0}, Wheel{2, 1}};
    spec.gravity = Eigen::Vector3d(0.3, -1.0, -9.81);  // any load vector, Eq. (40)
  }
  return spec;
}

FullModel buildFull(const ModelSpec& spec, const ContactKinematics& ck, double s, Side side) {
  FullModel f;
  const FeModel& s1 = spec.structure;
  const FeModel& s2 = spec.vehicle;
  f.n1 = s1.numDofs();
  f.n2 = s2.numDofs();
  const int n = f.n1 + f.n2, dim = s1.dim;
  auto dense = [](const Eigen::SparseMatrix<double>& A) { return Eigen::MatrixXd(A); };
  f.Mb = Eigen::MatrixXd::Zero(n, n);
  f.Kb = f.Mb;
  f.Db = f.Mb;
  f.Mb.topLeftCorner(f.n1, f.n1) = dense(s1.M);
  f.Mb.bottomRightCorner(f.n2, f.n2) = dense(s2.M);
  f.Kb.topLeftCorner(f.n1, f.n1) = dense(s1.K);
  f.Kb.bottomRightCorner(f.n2, f.n2) = dense(s2.K);
  // Rigid-body fields of body 1 from its nodes and DOF map: translations e_j and rotations
  // about the axes through the origin, u = a x X, theta = a (planar: x, y, rotation about z).
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(f.n1, dim == 2 ? 3 : 6);
  for (int node = 0; node < s1.numNodes(); ++node) {
    const Eigen::Vector3d X = s1.nodes.row(node).transpose();
    for (int j = 0; j < (dim == 2 ? 3 : 6); ++j) {
      Eigen::Vector3d t = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
      if (dim == 2) (j < 2 ? t(j) : a(2)) = 1; else (j < 3 ? t(j) : a(j - 3)) = 1;
      const Eigen::Vector3d u = t + a.cross(X);
      for (int c = 0; c < 6; ++c)
        if (s1.dof(node, c) >= 0) R(s1.dof(node, c), j) = c < 3 ? u(c) : a(c - 3);
    }
  }
  Eigen::MatrixXd M1 = dense(s1.M), K1 = dense(s1.K);
  // Keep only the fields K annihilates (a supported structure has none): K R = 0.
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(K1 * R, Eigen::ComputeFullV);
  const double kr = K1.cwiseAbs().maxCoeff() * R.cwiseAbs().maxCoeff();
  std::vector<int> null_cols;
  for (int j = 0; j < R.cols(); ++j)
    if (svd.singularValues()(j) <= 1e-9 * kr) null_cols.push_back(j);
  Eigen::MatrixXd Rn(f.n1, null_cols.size());
  for (size_t j = 0; j < null_cols.size(); ++j) Rn.col(j) = R * svd.matrixV().col(null_cols[j]);
  Eigen::MatrixXd M1_flex = M1;
  if (Rn.cols() > 0) M1_flex -= M1 * Rn * (Rn.transpose() * M1 * Rn).ldlt().solve(Rn.transpose() * M1);
  f.Db.topLeftCorner(f.n1, f.n1) = spec.structure_damping.alpha * M1_flex + spec.structure_damping.beta * K1;
  // A vehicle damping matrix (a rail vehicle's dampers) as given, else Rayleigh (zero for none).
  if (spec.vehicle_damping.kind == DampingSpec::Kind::Matrix && s2.D)
    f.Db.bottomRightCorner(f.n2, f.n2) = dense(*s2.D);
  else
    f.Db.bottomRightCorner(f.n2, f.n2) =
        spec.vehicle_damping.alpha * dense(s2.M) + spec.vehicle_damping.beta * dense(s2.K);
  f.Fb = Eigen::VectorXd::Zero(n);
  f.Fb.head(f.n1) = gravityLoad(s1, spec.gravity);
  f.Fb.tail(f.n2) = gravityLoad(s2, spec.gravity);
  std::vector<char> isb(f.n2, 0);
  for (size_t k = 0; k < spec.wheels.size(); ++k)
    for (int c = 0; c < dim; ++c) {
      const Wheel& w = spec.wheels[k];
      if (!w.constrained[c]) continue;  // a wheel free along c: that DOF is internal
      f.b.push_back(s2.dof(w.node, c));
      f.row.push_back(static_cast<int>(k) * dim + c);
      isb[s2.dof(w.node, c)] = 1;
    }
  for (int d = 0; d < f.n2; ++d)
    if (!isb[d]) f.i.push_back(d);
  Eigen::MatrixXd G, Gs, Gss;
  bool offset = false;
  for (const Rail& r : spec.rails) offset = offset || !r.offset.isZero(0.0);
  if (offset)  // G, G_s, G_ss with the contact offset, independently of the library's offset code
    testing::denseGOffsetReference(s1, s2, spec.rails, spec.wheels, s, side, G, Gs, Gss);
  else
    testing::denseG(ck, f.n1, s, side, G, Gs, Gss);
  const int nq = f.n1 + static_cast<int>(f.i.size());
  f.T = Eigen::MatrixXd::Zero(n, nq);
  f.Ts = f.T;
  f.Tss = f.T;
  f.T.topLeftCorner(f.n1, f.n1).setIdentity();
  for (size_t r = 0; r < f.i.size(); ++r) f.T(f.n1 + f.i[r], f.n1 + r) = 1;
  f.pb = Eigen::VectorXd::Zero(n);
  f.pbs = f.pb;
  f.rb = f.pb;  // the rigid travel of body 2: every node translates along the track
  for (int node = 0; node < s2.numNodes(); ++node)
    for (int c = 0; c < dim; ++c)
      if (s2.dof(node, c) >= 0) f.rb(f.n1 + s2.dof(node, c)) = ck.direction()(c);
  for (size_t c = 0; c < f.b.size(); ++c) {
    f.T.row(f.n1 + f.b[c]).head(f.n1) = G.row(f.row[c]);
    f.Ts.row(f.n1 + f.b[c]).head(f.n1) = Gs.row(f.row[c]);
    f.Tss.row(f.n1 + f.b[c]).head(f.n1) = Gss.row(f.row[c]);
    const double e = ck.direction()(f.row[c] % dim);
    f.pb(f.n1 + f.b[c]) = s * e;
    f.pbs(f.n1 + f.b[c]) = e;
  }
  // A rail profile (docs/theory.md, "Track irregularity"): wheel k's contact point is lifted by
  // r_v(sigma_k) along the track normal n (-g made perpendicular to the travel e; planar: the
  // in-plane normal) and moved by r_l(sigma_k) along e x n, sigma_k = s + d_k: pbar gains r,
  // pbar_s gains r', and pbar_ss = r''.
  f.pbss = Eigen::VectorXd::Zero(n);
  if (spec.irregularity) {
    const Eigen::Vector3d e = ck.direction();
    Eigen::Vector3d nn = dim == 2 ? Eigen::Vector3d(-e.y(), e.x(), 0) : Eigen::Vector3d(-spec.gravity + spec.gravity.dot(e) * e);
    nn.normalize();
    const Eigen::Vector3d l = e.cross(nn);
    for (int k = 0; k < ck.numWheels(); ++k) {
      const RailIrregularity& ri = spec.irregularity->rails[spec.wheels[k].rail];
      const double sigma = ck.sigma(k, s);
      ProfileValue v, h;
      if (ri.vertical) v = ri.vertical->eval(sigma);
      if (ri.lateral) h = ri.lateral->eval(sigma);
      for (size_t j = 0; j < f.b.size(); ++j) {
        if (f.row[j] / dim != k) continue;
        const int c = f.row[j] % dim, row = f.n1 + f.b[j];
        f.pb(row) += v.r * nn(c) + h.r * l(c);
        f.pbs(row) += v.r_s * nn(c) + h.r_s * l(c);
        f.pbss(row) += v.r_ss * nn(c) + h.r_ss * l(c);
      }
    }
  }
  return f;
}

// Accelerations and contact forces of the reduced model in the state (eta, eta') after
// evaluate(model, ws, s, sd, sdd) against the full constrained model (buildFull) in the same
// physical state. Returns the worst relative differences {accelerations, forces}.
Comparison compareWithFull(const ModelSpec& spec, const ReducedModel& model, Workspace& ws, double s, double sd,
                           double sdd, std::mt19937& rng) {
  std::normal_distribution<double> nd;
  Recovered rec(model);
  const ContactKinematics& ck = model.contact();
  evaluate(model, ws, s, sd, sdd, 0.0, Side::kAhead);
  const int n = model.size();
  Eigen::VectorXd eta(n), eta_d(n);
  for (int k = 0; k < n; ++k) {
    eta(k) = 1e-3 * nd(rng);
    eta_d(k) = 1e-2 * nd(rng);
  }
  const Eigen::VectorXd eta_dd = ws.M0.ldlt().solve(ws.F - ws.C * eta_d - ws.K * eta);
  recover(model, ws, eta, eta_d, eta_dd, 0.0, rec);
  // The same physical state in the full coordinates q = [q1; q2i].
  const FullModel f = buildFull(spec, ck, s, Side::kAhead);
  const VehicleReduction& red = model.vehicleReduction();
  const Eigen::MatrixXd& phi1 = model.structureModes().phi;
  const int m1 = model.m1(), m2 = model.m2(), ni = static_cast<int>(f.i.size());
  Eigen::VectorXd q(f.n1 + ni), qd(f.n1 + ni);
  q.head(f.n1) = phi1 * eta.head(m1);
  qd.head(f.n1) = phi1 * eta_d.head(m1);
  q.tail(ni) = red.phi2ii * eta.tail(m2) + red.phi2ib * rec.q2b;
  qd.tail(ni) = red.phi2ii * eta_d.tail(m2) + red.phi2ib * rec.q2b_dot;
  const Eigen::VectorXd qb = f.T * q + f.pb;
  const Eigen::VectorXd qbd = f.T * qd + sd * (f.Ts * q + f.pbs);
  const Eigen::MatrixXd Mq = f.T.transpose() * f.Mb * f.T;
  const Eigen::VectorXd known = sd * 2 * f.Ts * qd + sdd * (f.Ts * q + f.pbs) + sd * sd * (f.Tss * q + f.pbss);
  const Eigen::VectorXd rhs = f.T.transpose() * (f.Fb - f.Kb * qb - f.Db * (qbd - sd * f.rb) - f.Mb * known);
  const Eigen::VectorXd qdd = Mq.ldlt().solve(rhs);
  // Reduced accelerations mapped to physical ones.
  Eigen::VectorXd qdd_red(f.n1 + ni);
  qdd_red.head(f.n1) = phi1 * eta_dd.head(m1);
  qdd_red.tail(ni) = red.phi2ii * eta_dd.tail(m2) + red.phi2ib * rec.q2b_ddot;
  const double scale = qdd.cwiseAbs().maxCoeff();
  if (!(scale > 0)) return {INFINITY, INFINITY, INFINITY};  // no state to compare
  // Contact forces: Lagrange multipliers of the full model from the b rows of Eq. (9).
  Eigen::VectorXd qbdd = f.T * qdd + known;
  const Eigen::VectorXd r2 = (f.Mb * qbdd + f.Db * (qbd - sd * f.rb) + f.Kb * qb - f.Fb).tail(f.n2);
  Eigen::VectorXd Fc(f.b.size()), Fc_red(f.b.size());
  for (size_t c = 0; c < f.b.size(); ++c) {
    Fc(c) = -r2(f.b[c]);
    Fc_red(c) = rec.contact_force(f.row[c]);
  }
  double free_force = 0;
  for (int c = 0; c < model.nc(); ++c)
    if (!ck.constrainedDof(c)) free_force = std::max(free_force, std::abs(rec.contact_force(c)));
  const double fscale = Fc.cwiseAbs().maxCoeff();
  return {(qdd_red - qdd).cwiseAbs().maxCoeff() / scale, (Fc_red - Fc).cwiseAbs().maxCoeff() / fscale, free_force};
}


}  // namespace flextrack::testing
