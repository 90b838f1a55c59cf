// Section forces by the mode-acceleration method (section_forces.hpp; docs/theory.md,
// "Section forces: the mode-acceleration method").

#include "flextrack/algorithm/section_forces.hpp"
#include "flextrack/algorithm/recover.hpp"
#include "algorithm/static_envelope.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flextrack {

namespace {

/// Entries of g below this share of its largest are round-off of K times a rigid field (the
/// rows inside the left part, whose rigid weights cancel): set to zero, so that g reads only
/// the DOFs next to the cut and to the supports.
constexpr double kRoundOff = 1e-12;

/// Position of a rail's beam axis at the rail coordinate sigma [m].
Eigen::Vector3d railPoint(const ContactKinematics& ck, const FeModel& fe, int rail, double sigma) {
  return fe.nodes.row(ck.railNodes(rail).front()).transpose() + sigma * ck.direction();
}

/// Tolerance of the left test (r - X).e <= tol [m]: round-off of the structure's extent along e.
double leftTolerance(const FeModel& fe, const Eigen::Vector3d& e) {
  const Eigen::VectorXd x = fe.nodes * e;
  return 1e-9 * std::max(1.0, x.maxCoeff() - x.minCoeff());
}

/// The length of the rail-0 element that holds the cut's rail coordinate (the one ahead at a
/// station): the tributary length of the nodes next to the cut (SectionWeights::share). 0 for a
/// reaction.
double cutElementLength(const ContactKinematics& ck, const FeModel& fe, const Section& s) {
  if (s.kind == Section::Kind::Reaction || ck.rails().empty()) return 0.0;
  const std::vector<double>& st = ck.stations(0);
  const double sigma = (s.point - railPoint(ck, fe, 0, 0.0)).dot(ck.direction());
  const int n_el = static_cast<int>(st.size()) - 1;
  int j = static_cast<int>(std::upper_bound(st.begin(), st.end(), sigma + 1e-12 * st.back()) - st.begin()) - 1;
  j = std::clamp(j, 0, n_el - 1);
  return st[j + 1] - st[j];
}

}  // namespace

SectionWeights::SectionWeights(const FeModel& fe, const Section& s, const Eigen::Vector3d& e, const std::string& name)
    : fe_(fe), s_(s), e_(e), tol_(leftTolerance(fe, e)) {
  auto fail = [&](const std::string& why) { throw std::invalid_argument(name + ": " + why); };
  if (fe.support_dofs.empty() || fe.support_K.cols() != fe.numDofs())
    fail("section forces need the stiffness rows of the supports: give them as structure.supports (a model whose "
         "matrices come constrained from its FE program has none)");
  if (s.kind == Section::Kind::Reaction) {
    for (std::size_t r = 0; r < fe.support_dofs.size(); ++r)
      if (fe.support_dofs[r][0] == s.node && fe.support_dofs[r][1] == s.component) support_row_ = static_cast<int>(r);
    if (support_row_ < 0)
      fail("node " + std::to_string(s.node) + " has no support fixing component " + std::to_string(s.component));
    return;
  }
  if (s.component < 0 || s.component > 2) fail("the direction of a shear force or bending plane is a translation");
  Eigen::Vector3d d = Eigen::Vector3d::Unit(s.component);
  d -= d.dot(e) * e;
  if (d.norm() < 0.5) fail("the shear force and the bending plane need a direction across the rail, not along it");
  d_ = d.normalized();
  a_ = e.cross(d_);
}

bool SectionWeights::left(const Eigen::Vector3d& r) const { return (r - s_.point).dot(e_) <= tol_; }

double SectionWeights::operator()(int node, int c) const { return share(node, 0.0) * rigid(node, c); }

double SectionWeights::atPoint(const Eigen::Vector3d& p, const Eigen::Vector3d& F) const {
  if (s_.kind == Section::Kind::Reaction || !left(p)) return 0.0;
  return s_.kind == Section::Kind::ShearForce ? d_.dot(F) : -a_.cross(p - s_.point).dot(F);
}

double SectionWeights::share(int node, double h) const {
  if (s_.kind == Section::Kind::Reaction) return 1.0;
  const double x = (fe_.nodes.row(node).transpose() - s_.point).dot(e_);
  if (h <= 0) return x <= tol_ ? 1.0 : 0.0;
  return std::clamp(0.5 - x / h, 0.0, 1.0);  // the share of the node's tributary length h left of the cut
}

double SectionWeights::rigid(int node, int c) const {
  if (s_.kind == Section::Kind::Reaction) return node == s_.node && c == s_.component ? 1.0 : 0.0;
  const Eigen::Vector3d r = fe_.nodes.row(node).transpose() - s_.point;
  if (s_.kind == Section::Kind::ShearForce) return c < 3 ? d_(c) : 0.0;
  return c < 3 ? -a_.cross(r)(c) : -a_(c - 3);  // minus the rotation about a through X
}

Eigen::VectorXd SectionWeights::functional(double h) const {
  const int n1 = fe_.numDofs();
  Eigen::VectorXd w_free = Eigen::VectorXd::Zero(n1);
  if (s_.kind != Section::Kind::Reaction)
    for (int k = 0; k < fe_.numNodes(); ++k)
      for (int c = 0; c < 6; ++c)
        if (fe_.dof(k, c) >= 0) w_free(fe_.dof(k, c)) = share(k, h) * rigid(k, c);
  Eigen::VectorXd w_fixed(fe_.support_dofs.size());
  for (std::size_t r = 0; r < fe_.support_dofs.size(); ++r) {
    const int node = fe_.support_dofs[r][0];
    w_fixed(r) = share(node, h) * rigid(node, fe_.support_dofs[r][1]);
  }
  Eigen::VectorXd g = fe_.K * w_free + fe_.support_K.transpose() * w_fixed;  // sum over L of w . (K_full u)
  const double gmax = g.size() > 0 ? g.cwiseAbs().maxCoeff() : 0.0;
  for (int d = 0; d < n1; ++d)
    if (std::abs(g(d)) <= kRoundOff * gmax) g(d) = 0;
  return g;
}

Section railSection(const ContactKinematics& ck, const FeModel& structure, Section::Kind kind, int rail, double sigma,
                    int component) {
  if (rail < 0 || rail >= static_cast<int>(ck.rails().size()))
    throw std::invalid_argument("railSection: rail " + std::to_string(rail) + " does not exist");
  const double L = ck.stations(rail).back();
  if (!(sigma >= 0 && sigma <= L))
    throw std::invalid_argument("railSection: sigma = " + std::to_string(sigma) + " m is off the rail (0.." +
                                std::to_string(L) + " m)");
  Section s;
  s.kind = kind;
  s.point = railPoint(ck, structure, rail, sigma);
  s.component = component;
  return s;
}

Section railSection(const ReducedModel& model, Section::Kind kind, int rail, double sigma, int component) {
  return railSection(model.contact(), model.spec().structure, kind, rail, sigma, component);
}

SectionForces::SectionForces(const ReducedModel& model, std::vector<Section> sections,
                             const std::vector<std::string>& names, std::shared_ptr<const StaticStiffness> stiffness)
    : model_(model), sections_(std::move(sections)), stiffness_(std::move(stiffness)) {
  const ContactKinematics& ck = model.contact();
  e_ = ck.direction();
  for (const NodalLoad& l : model.spec().loads)
    if (l.body == NodalLoad::Body::Structure) shapes_.push_back(l.shape);
  if (!stiffness_) stiffness_ = std::make_shared<const StaticStiffness>(model);
  sec_.resize(sections_.size());
  for (std::size_t i = 0; i < sections_.size(); ++i)
    build(sec_[i], sections_[i], i < names.size() ? names[i] : "section " + std::to_string(i), *stiffness_);
}

void SectionForces::build(PerSection& p, const Section& s, const std::string& name, const StaticStiffness& K) {
  const ModelSpec& spec = model_.spec();
  const FeModel& fe = spec.structure;
  const ContactKinematics& ck = model_.contact();
  const int n1 = fe.numDofs();
  auto fail = [&](const std::string& why) { throw std::invalid_argument(name + ": " + why); };
  if (spec.structure_given) fail("section forces need the structure's stiffness matrix (modal input has none)");
  if (model_.structureModes().rigid > 0) fail("section forces need a supported structure (this one has rigid-body modes)");
  if (!K.reason().empty()) fail("section forces need a static solution: " + K.reason());
  p.weights = std::make_unique<SectionWeights>(fe, s, e_, name);
  const SectionWeights& weight = *p.weights;
  const Eigen::VectorXd g = weight.functional(0.0);
  Eigen::VectorXd z = g;
  K.solveInPlace(z);
  // Kept modes: b = phi^T g_dyn from the rows of phi_1 where g_dyn is not zero; g_dyn counts the
  // inertia of the nodes next to the cut by their share of tributary length on its left.
  const Eigen::VectorXd g_dyn = weight.functional(cutElementLength(ck, fe, s));
  const Modes& modes = model_.structureModes();
  const int m1 = model_.m1();
  p.b = Eigen::VectorXd::Zero(m1);
  for (int d = 0; d < n1; ++d) {
    if (g_dyn(d) == 0) continue;
    try {
      p.b += g_dyn(d) * model_.phi1Row(d).transpose();
    } catch (const std::out_of_range&) {
      fail("the kept modes' rows next to the section were pruned (ModelSpec::prune_phi1)");
    }
  }
  p.c = Eigen::VectorXd::Zero(m1);
  for (int j = modes.firstFlexible(); j < m1; ++j)
    if (modes.lambda(j) > 0) p.c(j) = p.b(j) / modes.lambda(j);
  p.cD = model_.D1().transpose() * p.c;
  p.z_b = Eigen::VectorXd::Zero(model_.phi1b().rows());
  for (int d = 0; d < n1; ++d)
    if (model_.phi1bRow(d) >= 0) p.z_b(model_.phi1bRow(d)) = z(d);
  if (spec.structure_gravity && spec.gravity.norm() > 0) {
    p.q_self = z.dot(gravityLoad(fe, spec.gravity));
    const int r = weight.supportRow();
    if (r >= 0 && fe.support_rigid_load.rows() > r) p.q_self -= fe.support_rigid_load.row(r).dot(spec.gravity.transpose());
  }
  std::vector<double> ql;
  for (const NodalLoad& l : spec.loads) {
    if (l.body != NodalLoad::Body::Structure) continue;
    const int d = fe.dof(l.node, l.component);
    double q = d >= 0 ? z(d) * l.value : 0.0;
    if (s.kind == Section::Kind::Reaction && l.node == s.node && l.component == s.component) q -= l.value;
    ql.push_back(q);
  }
  p.q_loads = Eigen::Map<const Eigen::VectorXd>(ql.data(), static_cast<Eigen::Index>(ql.size()));
  // The elements whose point loads need the local statics, and the weights of their nodal shares.
  const int nr = static_cast<int>(ck.rails().size());
  p.w_el.assign(nr, {});
  p.local.assign(nr, {});
  for (int r = 0; r < nr; ++r) {
    const std::vector<int>& nodes = ck.railNodes(r);
    const int ne = static_cast<int>(nodes.size()) - 1;
    p.w_el[r].assign(ne, Eigen::Matrix<double, 12, 1>::Zero());
    p.local[r].assign(ne, 0);
    for (int el = 0; el < ne; ++el) {
      const int na = nodes[el], nb = nodes[el + 1];
      bool local = false;
      if (s.kind == Section::Kind::Reaction) {
        local = na == s.node || nb == s.node;
      } else {
        local = weight.left(fe.nodes.row(na).transpose()) != weight.left(fe.nodes.row(nb).transpose());  // the cut crosses it
      }
      if (!local) continue;
      p.local[r][el] = 1;
      for (int c = 0; c < 12; ++c) p.w_el[r][el](c) = weight(c < 6 ? na : nb, c % 6);
    }
  }
}

double SectionForces::wheelQuasiStatic(const PerSection& p, const WheelStencil& st, const Eigen::Vector3d& F) const {
  double q = 0;
  for (int c = 0; c < 12; ++c)
    if (st.dof[c] >= 0) q += p.z_b(model_.phi1bRow(st.dof[c])) * st.N.col(c).dot(F);
  return q;
}

double SectionForces::wheelLocal(const PerSection& p, const Section& s, int k, const WheelStencil& st,
                                 const Eigen::Vector3d& F) {
  const ContactKinematics& ck = model_.contact();
  const int rail = ck.wheels()[k].rail;
  if (st.element < 0 || !p.local[rail][st.element]) return 0.0;
  ck.elementStencil(rail, st.element, st.xi, full_);
  double q = -p.w_el[rail][st.element].dot(full_.N.transpose() * F);  // the nodal shares taken back
  if (s.kind == Section::Kind::Reaction) return q;
  const FeModel& fe = model_.spec().structure;
  const std::vector<int>& nodes = ck.railNodes(rail);
  const Eigen::Vector3d ra = fe.nodes.row(nodes[st.element]).transpose(), rb = fe.nodes.row(nodes[st.element + 1]).transpose();
  return q + p.weights->atPoint(ra + st.xi * (rb - ra) + ck.rails()[rail].offset, F);  // the load at its contact point
}

Eigen::Vector3d SectionForces::wheelForce(const Recovered& rec, int k) const {
  const int dim = model_.dim();
  Eigen::Vector3d F = Eigen::Vector3d::Zero();
  F.head(dim) = rec.contact_force.segment(k * dim, dim);
  return F;
}

double SectionForces::loadsAt(const PerSection& p, double t) const {
  double q = p.q_self;
  for (Eigen::Index j = 0; j < p.q_loads.size(); ++j) q += p.q_loads(j) * (shapes_[j] ? shapes_[j](t) : 1.0);
  return q;
}

void SectionForces::evaluate(const Workspace& ws, const Recovered& rec, const Eigen::VectorXd& eta_dot,
                             const Eigen::VectorXd& eta_ddot, double t, Eigen::Ref<Eigen::VectorXd> out) {
  const int m1 = model_.m1(), nw = model_.contact().numWheels();
  for (int i = 0; i < size(); ++i) {
    const PerSection& p = sec_[i];
    // u = K^-1 f - phi Lambda^-1 (eta'' + D1 eta'): the quasi-static part and the kept modes' inertia and damping.
    double q = loadsAt(p, t) - p.c.dot(eta_ddot.head(m1)) - p.cD.dot(eta_dot.head(m1));
    for (int k = 0; k < nw; ++k) {
      const WheelStencil& st = ws.stencils[k];
      if (st.zone != TrackZone::Structure) continue;
      const Eigen::Vector3d F = wheelForce(rec, k);
      q += wheelQuasiStatic(p, st, F) + wheelLocal(p, sections_[i], k, st, F);
    }
    out(i) = q;
  }
}

void SectionForces::evaluateModal(const Workspace& ws, const Recovered& rec, const Eigen::VectorXd& eta,
                                  Eigen::Ref<Eigen::VectorXd> out) {
  const int m1 = model_.m1(), nw = model_.contact().numWheels();
  for (int i = 0; i < size(); ++i) {
    double q = sec_[i].b.dot(eta.head(m1));
    for (int k = 0; k < nw; ++k)
      if (ws.stencils[k].zone == TrackZone::Structure) q += wheelLocal(sec_[i], sections_[i], k, ws.stencils[k], wheelForce(rec, k));
    out(i) = q;
  }
}

double SectionForces::staticVehicleAt(int i, const std::vector<double>& weights, double s) {
  const ContactKinematics& ck = model_.contact();
  const Eigen::Vector3d dg = model_.spec().gravity.normalized();
  double q = 0;
  for (int k = 0; k < ck.numWheels(); ++k) {
    ck.railPointStencil(ck.wheels()[k].rail, ck.sigma(k, s), Side::kAhead, tmp_);
    if (tmp_.zone != TrackZone::Structure) continue;
    const Eigen::Vector3d F = weights[k] * dg;
    q += wheelQuasiStatic(sec_[i], tmp_, F) + wheelLocal(sec_[i], sections_[i], k, tmp_, F);
  }
  return q;
}

std::vector<double> SectionForces::cutCrossings(int i) const {
  std::vector<double> s;
  if (sections_[i].kind == Section::Kind::Reaction) return s;
  const ContactKinematics& ck = model_.contact();
  for (int k = 0; k < ck.numWheels(); ++k)  // s where wheel k's rail coordinate is the cut's
    s.push_back((sections_[i].point - railPoint(ck, model_.spec().structure, ck.wheels()[k].rail, 0.0)).dot(e_) -
                ck.offset(k));
  return s;
}

SectionStatics sectionStatics(SectionForces& forces, int i, const std::vector<double>& weights) {
  SectionStatics out;
  out.self_weight = forces.staticSelfWeight(i);
  detail::staticEnvelope(detail::stationCrossings(forces.model().contact(), forces.cutCrossings(i)),
                         [&](double s) { return forces.staticVehicleAt(i, weights, s); }, out.envelope, out.envelope_s);
  return out;
}

double sectionAmplification(double column_max, double column_min, const SectionStatics& st) {
  if (st.envelope == 0) return 0;
  return std::max(std::abs(column_max - st.self_weight), std::abs(column_min - st.self_weight)) / std::abs(st.envelope);
}

}  // namespace flextrack
