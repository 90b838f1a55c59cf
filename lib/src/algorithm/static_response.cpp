// Static influence lines at rail-point probes (reciprocity, static_response.hpp), their
// envelope over every vehicle position, and the reduced model's static deflection.

#include "flextrack/algorithm/static_response.hpp"
#include "algorithm/static_envelope.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <tuple>
#include <stdexcept>

namespace flextrack {

namespace {

/// e_P: the load vector of a unit force along the probe's component at its rail point.
Eigen::VectorXd probeLoad(const ReducedModel& model, const Probe& p) {
  WheelStencil st;
  model.contact().railPointStencil(p.rail, p.position, Side::kAhead, st);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(model.spec().structure.numDofs());
  for (int c = 0; c < 12; ++c)
    if (st.dof[c] >= 0) e(st.dof[c]) += st.N(p.component, c);
  return e;
}

}  // namespace

double ProbeStatics::reducedError() const {
  return envelope != 0 ? std::abs(reduced - envelope) / std::abs(envelope) : 0.0;
}

double ProbeStatics::selfWeightTruncation() const {
  return envelope != 0 ? std::abs(self_weight_kept - self_weight) / std::abs(envelope) : 0.0;
}

struct StaticStiffness::Impl {
  explicit Impl(const ReducedModel& m) : model(m) {}
  const ReducedModel& model;
  std::once_flag once;
  std::string reason;
  SparseCholesky chol;  ///< of the full K (supported structure: positive definite)
  Eigen::VectorXd u_self;  ///< K^-1 F_self (empty if the self weight is not applied)
  std::mutex solve_mutex;
  int factorizations = 0;
  // StaticResponse::probe's results on this structure's model, by probe point and wheel
  // weights: the cases of a sweep that share the model (every speed of one train) compute each
  // probe's influence line and its envelope over the vehicle positions once.
  using ProbeKey = std::tuple<int, double, int, std::vector<double>>;  // rail, position, component, weights
  std::map<ProbeKey, ProbeStatics> probes;
  std::mutex probes_mutex;

  void factorize() {
    const ModelSpec& spec = model.spec();
    // Gravity is the vehicle's concern (StaticResponse): the section forces solve without it.
    if (model.structureModes().rigid > 0) {
      reason = "the structure is free (rigid-body modes): it has no static deflection";
    } else if (spec.structure_given) {
      reason = "the structure is given by its modes (modal input): no stiffness matrix for the influence lines";
    }
    if (!reason.empty()) return;
    const Eigen::SparseMatrix<double> lower = spec.structure.K.triangularView<Eigen::Lower>();
    ++factorizations;
    if (!chol.factorize(lower)) {
      reason = "the structure's stiffness could not be factorised (not positive definite: a mechanism?)";
      return;
    }
    if (spec.structure_gravity) {
      u_self = gravityLoad(spec.structure, spec.gravity);
      chol.solveInPlace(u_self);
    }
  }
};

StaticStiffness::StaticStiffness(const ReducedModel& model) : impl_(std::make_unique<Impl>(model)) {}
StaticStiffness::~StaticStiffness() = default;

const std::string& StaticStiffness::reason() const {
  std::call_once(impl_->once, [this] { impl_->factorize(); });
  return impl_->reason;
}

void StaticStiffness::solveInPlace(Eigen::VectorXd& b) const {
  if (!reason().empty()) throw std::logic_error("StaticStiffness::solveInPlace: " + impl_->reason);
  std::lock_guard<std::mutex> lock(impl_->solve_mutex);
  impl_->chol.solveInPlace(b);
}

const Eigen::VectorXd& StaticStiffness::selfWeight() const {
  if (!reason().empty()) throw std::logic_error("StaticStiffness::selfWeight: " + impl_->reason);
  return impl_->u_self;
}

int StaticStiffness::factorizations() const {
  reason();
  return impl_->factorizations;
}

StaticResponse::StaticResponse(const ReducedModel& model, std::vector<double> wheel_weights,
                               std::shared_ptr<const StaticStiffness> stiffness)
    : model_(model), weights_(std::move(wheel_weights)), stiffness_(std::move(stiffness)) {
  // The vehicle's reasons first where the structure's do not come before them (no gravity).
  if (model.spec().gravity.norm() == 0) {
    reason_ = "no gravity: the vehicle has no static weight";
  } else if (weights_.empty() || static_cast<int>(weights_.size()) != model.contact().numWheels()) {
    reason_ = "the wheel loads of this vehicle type are not known statically (point_mass and wheels vehicles only)";
  }
  if (!reason_.empty()) return;
  if (!stiffness_) stiffness_ = std::make_shared<const StaticStiffness>(model);
}

StaticResponse::~StaticResponse() = default;

double StaticResponse::vehicleAt(const Eigen::VectorXd& u, double s) const {
  const ContactKinematics& ck = model_.contact();
  const Eigen::Vector3d d = model_.spec().gravity.normalized();
  WheelStencil st;
  double w = 0;
  for (int k = 0; k < ck.numWheels(); ++k) {
    // A wheel off [0, L] (railPointStencil's tolerance) is on the rigid track: its stencil is
    // not needed, so that a long train costs its axles on the structure.
    const int r = ck.wheels()[k].rail;
    const double L = ck.stations(r).back(), tol = 1e-12 * L, sig = ck.sigma(k, s);
    if (sig < -tol || sig > L + tol) continue;
    ck.railPointStencil(r, sig, Side::kAhead, st);
    if (st.zone != TrackZone::Structure) continue;  // on the rigid track: nothing to the structure
    for (int c = 0; c < 12; ++c)
      if (st.dof[c] >= 0) w += weights_[k] * d.dot(st.N.col(c)) * u(st.dof[c]);
  }
  return w;
}

namespace {

// The reduced model's static deflection under the load e: the flexible kept modes (a
// zero-energy mode carries no static load), u_red = phi Lambda^-1 phi^T e. e and the stencils
// vehicleAt reads live on the rail DOFs, so only phi_1b is needed: c = Lambda^-1 phi_1b^T e_b,
// u_red = phi_1b c on the rail DOFs (zero elsewhere). Sets c (m1) and returns u_red (n1).
Eigen::VectorXd reducedDeflection(const ReducedModel& model, const Eigen::VectorXd& e, Eigen::VectorXd& c) {
  const Modes& m = model.structureModes();
  const Eigen::MatrixXd& phi1b = model.phi1b();
  const int n1 = static_cast<int>(e.size());
  Eigen::VectorXd eb = Eigen::VectorXd::Zero(phi1b.rows());
  for (int d = 0; d < n1; ++d)
    if (e(d) != 0) {
      if (model.phi1bRow(d) < 0) throw std::logic_error("StaticResponse: a rail-point load off the rail DOFs");
      eb(model.phi1bRow(d)) = e(d);  // e is non-zero on rail DOFs only
    }
  c = phi1b.transpose() * eb;
  for (int j = 0; j < c.size(); ++j) c(j) = (j >= m.firstFlexible() && m.lambda(j) > 0) ? c(j) / m.lambda(j) : 0.0;
  const Eigen::VectorXd ub = phi1b * c;
  Eigen::VectorXd u_red = Eigen::VectorXd::Zero(n1);
  for (int d = 0; d < n1; ++d)
    if (model.phi1bRow(d) >= 0) u_red(d) = ub(model.phi1bRow(d));
  return u_red;
}

}  // namespace

ProbeStatics StaticResponse::probe(const Probe& p) const {
  if (p.kind != Probe::Kind::RailPoint || !reason_.empty() || &stiffness_->impl_->model != &model_) return compute(p);
  // The same arithmetic for the same model, probe point and weights: its result, kept.
  StaticStiffness::Impl& shared = *stiffness_->impl_;
  const StaticStiffness::Impl::ProbeKey key{p.rail, p.position, p.component, weights_};
  {
    std::lock_guard<std::mutex> lock(shared.probes_mutex);
    const auto it = shared.probes.find(key);
    if (it != shared.probes.end()) return it->second;
  }
  ProbeStatics out = compute(p);
  std::lock_guard<std::mutex> lock(shared.probes_mutex);
  shared.probes.emplace(key, out);
  return out;
}

ProbeStatics StaticResponse::compute(const Probe& p) const {
  ProbeStatics out;
  if (p.kind != Probe::Kind::RailPoint) {
    out.reason = "not a rail-point probe";
    return out;
  }
  const std::string& why = reason_.empty() ? stiffness_->reason() : reason_;
  if (!why.empty()) {
    out.reason = why;
    return out;
  }
  const Eigen::VectorXd e = probeLoad(model_, p);
  Eigen::VectorXd u = e;
  stiffness_->solveInPlace(u);
  if (!u.allFinite()) {
    out.reason = "the static solve gave a non-finite deflection";
    return out;
  }
  const Eigen::VectorXd& u_self = stiffness_->selfWeight();
  out.self_weight_applied = u_self.size() > 0;
  if (out.self_weight_applied) out.self_weight = e.dot(u_self);

  detail::staticEnvelope(detail::stationCrossings(model_.contact()), [&](double s) { return vehicleAt(u, s); },
                         out.envelope, out.envelope_s);
  if (out.envelope == 0) {
    out.reason = "the vehicle's weight gives no static deflection at the probe";
    return out;
  }

  Eigen::VectorXd c;
  const Eigen::VectorXd u_red = reducedDeflection(model_, e, c);
  out.reduced = vehicleAt(u_red, out.envelope_s);
  // The kept modes' self-weight sag at the probe, e_P^T phi Lambda^-1 phi^T F_self =
  // c . f1 with f1 = phi^T F_self the reduced model's gravity load (Eq. (40)): the structure
  // block of the static start, Lambda q = f1, read at the probe.
  if (out.self_weight_applied) out.self_weight_kept = c.dot(model_.f1());
  out.available = std::isfinite(out.envelope) && std::isfinite(out.self_weight) && std::isfinite(out.reduced) &&
                  std::isfinite(out.self_weight_kept);
  if (!out.available) out.reason = "non-finite static deflection";
  return out;
}

double dynamicAmplification(double w_max, double w_min, const ProbeStatics& st) {
  if (!st.available) return 0;
  // The baseline is the kept modes' sag, not the full FE one: the reduced model's response
  // starts from (or vibrates about) its own truncated sag, and the difference of the two sags
  // is a static truncation error, reported apart (selfWeightTruncation), not a dynamic response.
  const double base = st.self_weight_kept;
  const double peak = std::max(std::abs(w_max - base), std::abs(w_min - base));
  return peak / std::abs(st.envelope);
}

}  // namespace flextrack
