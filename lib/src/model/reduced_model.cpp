#include "flextrack/model/reduced_model.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "common/max_abs.hpp"
#include "flextrack/common/progress.hpp"
#include "flextrack/fe/rigid_body.hpp"


namespace flextrack {

using detail::maxAbs;

namespace {

std::vector<int> contactDofs(const FeModel& vehicle, const std::vector<Wheel>& wheels) {
  std::vector<int> b;
  for (size_t k = 0; k < wheels.size(); ++k) {
    const int node = wheels[k].node;
    for (int c = 0; c < vehicle.dim; ++c) {
      if (!wheels[k].constrained[c]) {  // free along this axis: an internal DOF of body 2
        b.push_back(-1);
        continue;
      }
      const int d = vehicle.dof(node, c);
      if (d < 0)
        throw std::invalid_argument("vehicle.wheels[" + std::to_string(k) + "]: node " + std::to_string(node) +
                                    " has no free translational DOF " + std::string(1, "xyz"[c]) +
                                    ", expected every contact node to carry its translations");
      b.push_back(d);
    }
  }
  return b;
}

// Body-2 damping blocks in the (eta_2, q_2b) coordinates.
void vehicleDamping(const ModelSpec& spec, const VehicleReduction& red, const Eigen::MatrixXd& Mcc,
                    const Eigen::MatrixXd& Kcc, const Eigen::MatrixXd& Mnc, Eigen::MatrixXd& Dcc,
                    Eigen::MatrixXd& Dnc, Eigen::MatrixXd& Dnn) {
  const int nc = static_cast<int>(Mcc.rows());
  const int m2 = static_cast<int>(red.lambda2.size());
  Dcc = Eigen::MatrixXd::Zero(nc, nc);
  Dnc = Eigen::MatrixXd::Zero(m2, nc);
  Dnn = Eigen::MatrixXd::Zero(m2, m2);
  const DampingSpec& d = spec.vehicle_damping;
  switch (d.kind) {
    case DampingSpec::Kind::None:
      break;
    case DampingSpec::Kind::Modal:  // Eq. (28): only the internal modes are damped.
      for (int j = 0; j < m2; ++j) {
        const double z = j < d.ratios.size() ? d.ratios(j) : d.ratio;
        Dnn(j, j) = 2 * z * std::sqrt(std::max(0.0, red.lambda2(j)));
      }
      break;
    case DampingSpec::Kind::Rayleigh:  // D2 = a M2 + b K2; phi_2n^T K2 phi~2 = 0 by Eq. (25).
      Dcc = d.alpha * Mcc + d.beta * Kcc;
      Dnc = d.alpha * Mnc;
      Dnn = d.alpha * Eigen::MatrixXd::Identity(m2, m2);
      Dnn.diagonal() += d.beta * red.lambda2;
      break;
    case DampingSpec::Kind::Matrix: {
      if (!spec.vehicle.D)
        throw std::invalid_argument("vehicle.damping: 'matrix' given but the vehicle model has no damping matrix");
      const Eigen::SparseMatrix<double>& D2 = *spec.vehicle.D;
      Dcc = red.phiTilde2.transpose() * (D2 * red.phiTilde2);
      Dnc = red.phi2n.transpose() * (D2 * red.phiTilde2);
      Dnn = red.phi2n.transpose() * (D2 * red.phi2n);
      break;
    }
  }
}

}  // namespace

std::vector<std::string> TermSet::names() const {
  std::vector<std::string> n = {"M0", "K0"};
  if (structure_damping || vehicle_damping) n.push_back("D0");
  if (motion_damping) n.push_back("2s'D_alpha");
  if (k_alpha) n.push_back("s'K_alpha");
  if (k_beta) n.push_back("s''K_beta");
  if (k_gamma) n.push_back("s'^2K_gamma");
  if (k0_tilde) n.push_back("K~0 p");
  if (k0_tilde_r) n.push_back("K~0 r");
  if (k_alpha_tilde) n.push_back("s'K~_alpha r_s");
  if (k_beta_tilde) n.push_back("s''K~_beta p_s");
  if (k_gamma_tilde) n.push_back("s'^2K~_gamma p_ss");
  if (contact_offset) n.push_back("G offset theta x c");
  if (free_rotation) n.push_back("s''K_rot");
  if (vehicle_modes) n.push_back("eta_2");
  if (time_loads) n.push_back("F_e(t)");
  return n;
}

namespace {

// The kept modes of a modal input: the first structure_modes (all rigid ones among them).
Modes keptGivenModes(const GivenModes& g, const ModelSpec& spec) {
  const int available = static_cast<int>(g.modes.lambda.size());
  const int m = spec.structure_modes;
  if (m < 1 || m > available)
    throw std::invalid_argument("structure.modes: found " + std::to_string(m) + ", expected 1.." +
                                std::to_string(available) + " (the modes the modal input gives)");
  if (!spec.structure_mode_kinds.empty())
    throw std::invalid_argument("structure.modes: a mode kind filter needs K and M, not modal input");
  if (g.modes.phi.rows() != spec.structure.numDofs() || g.modes.phi.cols() != available ||
      g.rigid_projections.rows() != available || g.rigid_projections.cols() != 6 ||
      g.gravity_load.rows() != available || g.gravity_load.cols() != 3)
    throw std::invalid_argument("modal input: phi, rigid projections and gravity load disagree in size");
  Modes out;
  out.rigid = std::min(g.modes.rigid, m);
  out.zero_energy = 0;
  out.lambda = g.modes.lambda.head(m);
  out.phi = g.modes.phi.leftCols(m);
  out.rigid_source = g.modes.rigid_source;
  return out;
}

}  // namespace

ReducedModel::ReducedModel(ModelSpec spec) : ReducedModel(std::move(spec), nullptr) {}

ReducedModel::ReducedModel(ModelSpec spec, const ReducedModel* structure_donor)
    : spec_(std::move(spec)), contact_(spec_.structure, spec_.vehicle, spec_.rails, spec_.wheels) {
  build(nullptr, structure_donor);
}

ReducedModel::ReducedModel(ModelSpec spec, Modes structure_modes)
    : spec_(std::move(spec)), contact_(spec_.structure, spec_.vehicle, spec_.rails, spec_.wheels) {
  checkModes(spec_.structure.K, spec_.structure.M, structure_modes, spec_.structure.name);
  build(&structure_modes, nullptr);
}

namespace {

/// spec.structure_solved when the build may take its modes (ModelSpec::structure_solved).
const SolvedModes* reusableModes(const ModelSpec& spec) {
  const SolvedModes* s = spec.structure_solved.get();
  if (!s || !spec.structure_mode_kinds.empty() || s->modes.lambda.size() < spec.structure_modes ||
      s->modes.phi.rows() != spec.structure.numDofs())
    return nullptr;
  return s->fingerprint == matrixFingerprint(spec.structure.K, spec.structure.M) ? s : nullptr;
}

}  // namespace

void ReducedModel::build(const Modes* given, const ReducedModel* structure_donor) {
  const auto t_start = std::chrono::steady_clock::now();
  const ProgressScope progress("flextrack: build");
  if (!spec_.gravity.allFinite())
    throw std::invalid_argument("loads.gravity: found a non-finite component, expected finite [m/s^2]");
  const TrackFrame frame = trackFrame(spec_.structure.dim, contact_.direction(), spec_.gravity, spec_.track_up);
  buildStructureModes(given, structure_donor, frame);
  buildVehicleReduction();
  buildRailRows();
  buildVehicleBlocks();
  buildStructureDamping();
  buildTravelProducts();
  buildLoadProjections();
  buildRunProjections();
  buildModelTerms(frame);
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  build_peak_rss_ = peakRssBytes();
}

void ReducedModel::buildStructureModes(const Modes* given, const ReducedModel* structure_donor,
                                       const TrackFrame& frame) {
  // Body 1: modal reduction, Eqs. (19)-(20) (or the modes given, checked by the caller).
  const FeModel& s1 = spec_.structure;
  const GivenModes* modal_input = spec_.structure_given.get();
  if (structure_donor && structure_donor->phi1Pruned())
    throw std::invalid_argument("ReducedModel: the structure donor's phi_1 was pruned (prune_phi1): it cannot lend its modes");
  if (structure_donor) {  // the same structure, modes and frame: its modes, without the eigen-solve
    modes1_ = structure_donor->modes1_;
    kinds1_ = structure_donor->kinds1_;
    shares1_ = structure_donor->shares1_;
  } else {
    if (given)
      modes1_ = *given;
    else if (modal_input)
      modes1_ = keptGivenModes(*modal_input, spec_);
    else if (const SolvedModes* solved = reusableModes(spec_)) {
      modes1_ = leadingModes(solved->modes, spec_.structure_modes);  // solved by the scene's check
      modes_reused_ = true;
    } else {
      modes1_ = spec_.structure_mode_kinds.empty()
                    ? lowestModes(s1, spec_.structure_modes)  // rigid-body count from the geometry
                    : lowestModesOfKinds(s1, spec_.structure_modes, spec_.structure_mode_kinds, frame);
    }
    progressPhase("mode kinds and constant blocks");
    shares1_ = modeShares(s1, modes1_, frame);
    kinds1_ = modeKinds(modes1_, shares1_);
  }
  m1_ = static_cast<int>(modes1_.lambda.size());
  // The model's copy of the spec lets go of the solved modes: it keeps its own m1 columns only
  // (the n x k matrix is 400 MB at 1e6 DOFs and 50 modes).
  spec_.structure_solved.reset();
}

void ReducedModel::buildVehicleReduction() {
  // Body 2: boundary coordinates retained, Eqs. (23)-(25).
  const FeModel& s2 = spec_.vehicle;
  const std::vector<int> b = contactDofs(s2, spec_.wheels);
  if (contact_.allConstrained()) {
    red2_ = reduceVehicle(s2, b, spec_.vehicle_modes);
  } else {
    try {
      red2_ = reduceVehicle(s2, b, spec_.vehicle_modes);
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      if (what.find("K_2ii") == std::string::npos) throw;
      throw std::invalid_argument(what + "; with wheel components left free (vehicle.wheels[*].constrain) the "
                                  "vehicle itself must hold them: a free wheel needs a stiffness joining it to "
                                  "a constrained one");
    }
  }
  m2_ = static_cast<int>(red2_.lambda2.size());
  nc_ = static_cast<int>(b.size());
}

void ReducedModel::buildRailRows() {
  // phi_1b: the rows of phi_1 at the rail DOFs, the only ones G touches.
  const FeModel& s1 = spec_.structure;
  dof_to_row_.assign(s1.numDofs(), -1);
  std::vector<int> rail_dofs;
  for (int r = 0; r < static_cast<int>(spec_.rails.size()); ++r)
    for (int node : contact_.railNodes(r))
      for (int c = 0; c < 6; ++c) {
        const int d = s1.dof(node, c);
        if (d >= 0 && dof_to_row_[d] < 0) {
          dof_to_row_[d] = static_cast<int>(rail_dofs.size());
          rail_dofs.push_back(d);
        }
      }
  phi1b_.resize(rail_dofs.size(), m1_);
  for (size_t i = 0; i < rail_dofs.size(); ++i) phi1b_.row(i) = modes1_.phi.row(rail_dofs[i]);
}

void ReducedModel::buildVehicleBlocks() {
  // Constant body-2 blocks: every s-dependent matrix of Eqs. 51-61 is a product of these with
  // B(s) = G(s) phi_1b (docs/theory.md, "Constant blocks and the per-step products").
  const FeModel& s2 = spec_.vehicle;
  const Eigen::MatrixXd& Pt = red2_.phiTilde2;
  const Eigen::MatrixXd& Pn = red2_.phi2n;
  Mcc_ = Pt.transpose() * (s2.M * Pt);
  Kcc_ = Pt.transpose() * (s2.K * Pt);
  Mnc_ = Pn.transpose() * (s2.M * Pt);
  Mcc_ = 0.5 * (Mcc_ + Mcc_.transpose()).eval();
  Kcc_ = 0.5 * (Kcc_ + Kcc_.transpose()).eval();
  vehicleDamping(spec_, red2_, Mcc_, Kcc_, Mnc_, Dcc_, Dnc_, Dnn_);
  if (spec_.moving_force)
    for (Eigen::MatrixXd* X : {&Mcc_, &Kcc_, &Mnc_, &Dcc_, &Dnc_}) X->setZero();  // ModelSpec::moving_force
}

void ReducedModel::buildStructureDamping() {
  // Body-1 damping, Eq. (21) or its generalisations.
  const FeModel& s1 = spec_.structure;
  D1_ = Eigen::MatrixXd::Zero(m1_, m1_);
  const DampingSpec& d1 = spec_.structure_damping;
  switch (d1.kind) {
    case DampingSpec::Kind::None:
      break;
    case DampingSpec::Kind::Modal:
      for (int j = 0; j < m1_; ++j) {
        const double z = j < d1.ratios.size() ? d1.ratios(j) : d1.ratio;
        D1_(j, j) = 2 * z * std::sqrt(modes1_.lambda(j));
      }
      break;
    case DampingSpec::Kind::Rayleigh:
      D1_.diagonal().setConstant(d1.alpha);
      D1_.diagonal() += d1.beta * modes1_.lambda;
      break;
    case DampingSpec::Kind::Matrix:
      if (!s1.D || spec_.structure_given)
        throw std::invalid_argument("structure.damping: 'matrix' given but the structure has no damping matrix");
      D1_ = modes1_.phi.transpose() * (*s1.D * modes1_.phi);
      break;
  }
  // Damping acts on the deformation: the rigid-body modes of a free structure (the lowest
  // `rigid` ones, lambda = 0) get no damping and no coupling to the flexible ones, unless the
  // spec asks for it (a damper to an inertial ground). A physical damper inside a free body
  // already has D r = 0 for a rigid motion r; this removes only the alpha M part of Rayleigh
  // damping and the like, which would drag on the free body's momentum.
  if (!d1.rigid_body_modes && modes1_.rigid > 0) {
    D1_.topRows(modes1_.rigid).setZero();
    D1_.leftCols(modes1_.rigid).setZero();
  }
}

void ReducedModel::buildTravelProducts() {
  // p(s) = s p_s on straight parallel rails (the vehicle mesh is given at s = 0).
  const int dim = spec_.structure.dim;
  pdir_.resize(nc_);
  for (int k = 0; k < contact_.numWheels(); ++k) pdir_.segment(k * dim, dim) = contact_.direction().head(dim);
  Kcc_p_ = Kcc_ * pdir_;
  Mcc_p_ = Mcc_ * pdir_;
  Mnc_p_ = Mnc_ * pdir_;
  Dcc_p_ = Dcc_ * pdir_;
  Dnc_p_ = Dnc_ * pdir_;
}

void ReducedModel::buildLoadProjections() {
  // Gravity, Eq. (40): F_e = T^T Fbar_e for any load vector (docs/theory.md, "Corrections to the paper": the paper's (5),
  // (11) are zero on boundary DOFs; a real scene has weight on the wheels and rails).
  const FeModel& s1 = spec_.structure;
  const FeModel& s2 = spec_.vehicle;
  const GivenModes* modal_input = spec_.structure_given.get();
  const Eigen::MatrixXd& Pt = red2_.phiTilde2;
  const Eigen::MatrixXd& Pn = red2_.phi2n;
  const Eigen::Vector3d g1 = spec_.structure_gravity ? spec_.gravity : Eigen::Vector3d::Zero();
  const Eigen::VectorXd F2 = gravityLoad(s2, spec_.gravity);
  if (modal_input) {
    f1_ = modal_input->gravity_load.topRows(m1_) * g1;  // phi^T F(g), F linear in g
  } else {
    f1_ = modes1_.phi.transpose() * gravityLoad(s1, g1);
  }
  f2c_ = Pt.transpose() * F2;
  f2n_ = Pn.transpose() * F2;

  // Time-varying nodal loads: one projected column each.
  load_proj_ = Eigen::MatrixXd::Zero(m1_ + nc_ + m2_, spec_.loads.size());
  for (size_t j = 0; j < spec_.loads.size(); ++j) {
    const NodalLoad& L = spec_.loads[j];
    const std::string name = "loads.nodal[" + std::to_string(j) + "]";
    if (!std::isfinite(L.value)) throw std::invalid_argument(name + ".value: found a non-finite value");
    const FeModel& body = L.body == NodalLoad::Body::Structure ? s1 : s2;
    if (L.body != NodalLoad::Body::Structure && L.body != NodalLoad::Body::Vehicle)
      throw std::invalid_argument(name + ".body: found " + std::to_string(static_cast<int>(L.body)) +
                                  ", expected structure or vehicle");
    if (L.node < 0 || L.node >= body.numNodes())
      throw std::invalid_argument(name + ".node: found " + std::to_string(L.node) + ", expected a node in [0, " +
                                  std::to_string(body.numNodes()) + ")");
    if (L.component < 0 || L.component > 5)
      throw std::invalid_argument(name + ".component: found " + std::to_string(L.component) + ", expected 0..5");
    const int d = body.dof(L.node, L.component);
    if (d < 0) continue;  // a load on a fixed DOF does no work on the system
    if (L.body == NodalLoad::Body::Structure) {
      load_proj_.col(j).head(m1_) = L.value * modes1_.phi.row(d).transpose();
    } else {
      load_proj_.col(j).segment(m1_, nc_) = L.value * Pt.row(d).transpose();
      if (m2_ > 0) load_proj_.col(j).tail(m2_) = L.value * Pn.row(d).transpose();  // (m2 = 0: no storage)
    }
  }
  // The constant loads summed into one column, the others listed (evaluateLoad, recover).
  const_load_proj_ = Eigen::VectorXd::Zero(m1_ + nc_ + m2_);
  shaped_loads_.clear();
  for (size_t j = 0; j < spec_.loads.size(); ++j) {
    if (spec_.loads[j].shape) shaped_loads_.push_back(static_cast<int>(j));
    else const_load_proj_ += load_proj_.col(j);
  }
}

void ReducedModel::buildRunProjections() {
  // What a run reads of the whole phi_1 besides rows: each mode's largest translation (the
  // "mode" initial state) and the rigid-body projections (momentum balance).
  const FeModel& s1 = spec_.structure;
  const int dim = s1.dim;
  peak_translation_ = Eigen::VectorXd::Zero(m1_);
  for (int j = 0; j < m1_; ++j) {
    double peak = 0;
    for (int node = 0; node < s1.numNodes(); ++node)
      for (int c = 0; c < 3; ++c) {
        const int d = s1.dof(node, c);
        if (d >= 0 && std::abs(modes1_.phi(d, j)) > peak) {
          peak = std::abs(modes1_.phi(d, j));
          peak_translation_(j) = modes1_.phi(d, j);
        }
      }
  }
  phi1_m_rigid_ = Eigen::MatrixXd::Zero(m1_, 6);
  if (const GivenModes* modal_input = spec_.structure_given.get()) {
    phi1_m_rigid_ = modal_input->rigid_projections.topRows(m1_);
  } else {
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    for (int c = 0; c < dim; ++c)
      phi1_m_rigid_.col(c) = modes1_.phi.transpose() * (s1.M * rigidBodyField(s1, Eigen::Vector3d::Unit(c), zero));
    for (int ax = dim == 2 ? 2 : 0; ax < 3; ++ax)
      phi1_m_rigid_.col(3 + ax) = modes1_.phi.transpose() * (s1.M * rigidBodyField(s1, zero, Eigen::Vector3d::Unit(ax)));
  }
  free_rotation_ = buildFreeRotation(s1, spec_.vehicle, phi1_m_rigid_, contact_.direction(), Mcc_, Mnc_, modes1_.rigid);
  if (spec_.prune_phi1) pruneStructureModes();
}

void ReducedModel::buildModelTerms(const TrackFrame& frame) {
  // Terms that can be non-zero for this model (the motion narrows them in termsForRun).
  const FeModel& s2 = spec_.vehicle;
  const double tiny = 1e-12;
  model_terms_.structure_damping = maxAbs(D1_) > 0;
  model_terms_.vehicle_damping = maxAbs(Dnn_) > 0 || maxAbs(Dcc_) > 0 || maxAbs(Dnc_) > 0;
  model_terms_.vehicle_contact_damping = maxAbs(Dcc_) > 0 || maxAbs(Dnc_) > 0;  // zero under Eq. (28)
  model_terms_.k_alpha = model_terms_.vehicle_contact_damping;  // s' B^T Dcc B_s: zero under Eq. (28)
  model_terms_.vehicle_modes = m2_ > 0;
  // K~0 p = (s Kcc) p_s vanishes when body 2 is translation invariant along the track (a
  // rigid translation of all contact nodes produces no strain): tested to round-off.
  // The threshold is relative to the vehicle's own stiffness scale (Kcc itself may vanish:
  // a statically determinate vehicle has no strain under any wheel motion).
  double k2_scale = 0;
  for (int d = 0; d < s2.numDofs(); ++d) k2_scale = std::max(k2_scale, std::abs(s2.K.coeff(d, d)));
  model_terms_.k0_tilde = Kcc_p_.norm() > tiny * (k2_scale * pdir_.norm() + 1e-300);
  // s' K~_alpha p_s = s' T^T Dbar phi~ p_s would damp the rigid travel itself (a drag a M p_s s'
  // with mass-proportional damping, that no real damper makes): body-2 damping acts on the
  // velocity relative to the travel, and the term cancels (docs/theory.md).
  model_terms_.k_alpha_tilde = false;
  model_terms_.motion_damping = true;
  model_terms_.k_beta = true;
  model_terms_.k_gamma = true;
  model_terms_.k_beta_tilde = Mcc_p_.norm() > 0 || Mnc_p_.norm() > 0;
  model_terms_.k_gamma_tilde = false;  // p_ss = 0 on straight rails
  model_terms_.free_rotation = free_rotation_.active;  // s'' K_rot: a free structure only
  // A vehicle whose every rigid motion is strain free (rigidBodyModes: the null space of its K
  // over the rigid fields, certified against the round-off bound) has Kcc R_w = 0 for the rigid
  // field R_w = B phi_r its wheels get from a rigid mode of the structure: the static extension
  // of a rigid wheel motion is the rigid motion of the whole vehicle, of zero strain energy, and
  // Kcc is positive semi-definite.
  const int fields = dim() == 3 ? 6 : 3;
  // A track irregularity moves the wheels off the vehicle's mesh line by r(s): the structure's
  // rigid turn then moves them by a x r n too, which strains the vehicle (first order in r).
  bool rigid_free = free_rotation_.active && !spec_.moving_force && !spec_.irregularity &&
                    rigidBodyModes(s2).count() == fields;
  // and, measured, Kcc annihilates the rigid fields at the wheels to 1e-9 of |Kcc| |R_w|
  for (int a = 0; rigid_free && a < fields; ++a) {
    Eigen::VectorXd r = Eigen::VectorXd::Zero(nc_);
    const Eigen::Vector3d t = a < dim() ? Eigen::Vector3d(Eigen::Vector3d::Unit(a)) : Eigen::Vector3d(Eigen::Vector3d::Zero());
    const Eigen::Vector3d w = a < dim() ? Eigen::Vector3d(Eigen::Vector3d::Zero())
                                        : Eigen::Vector3d(dim() == 3 ? Eigen::Vector3d::Unit(a - 3) : Eigen::Vector3d::UnitZ());
    for (int k = 0; k < contact_.numWheels(); ++k) {
      const Eigen::Vector3d X = s2.nodes.row(contact_.wheels()[k].node).transpose();
      r.segment(k * dim(), dim()) = (t + w.cross(X)).head(dim());
    }
    rigid_free = (Kcc_ * r).norm() <= 1e-9 * maxAbs(Kcc_) * r.norm() * std::sqrt(double(nc_));
  }
  model_terms_.k0_rigid = !rigid_free;
  model_terms_.time_loads = !spec_.loads.empty();
  // Track irregularity: p = s e + r(s), p_s = e + r_s, p_ss = r_ss (docs/theory.md, "Track
  // irregularity"). Without one, nothing below is on and the run is the straight-rail run.
  for (int r = 0; r < static_cast<int>(spec_.rails.size()); ++r)
    model_terms_.contact_offset = model_terms_.contact_offset || contact_.hasOffset(r);
  profile_normal_ = frame.normal;
  profile_lateral_ = frame.lateral;
  if (spec_.irregularity) {
    checkIrregularity();
    model_terms_.irregularity = true;
    model_terms_.k_beta_tilde = true;                   // s'' Mcc r_s even where Mcc e = 0
    model_terms_.k_gamma_tilde = true;                  // s'^2 [B^T Mcc; Mnc] r_ss
    // B^T Kcc r: zero for a statically determinate vehicle (Kcc = 0 to round-off, relative to
    // the vehicle's stiffness scale as for K~0 p above).
    model_terms_.k0_tilde_r = maxAbs(Kcc_) > tiny * (k2_scale + 1e-300);
    model_terms_.k_alpha_tilde = model_terms_.vehicle_contact_damping;  // s' [B^T Dcc; Dnc] r_s
  }
}

void ReducedModel::checkIrregularity() const {
  const TrackIrregularity& ti = *spec_.irregularity;
  if (ti.rails.size() != spec_.rails.size())
    throw std::invalid_argument("track.irregularity: found profiles for " + std::to_string(ti.rails.size()) +
                                " rails, expected " + std::to_string(spec_.rails.size()) + " (one per rail)");
  for (std::size_t r = 0; r < ti.rails.size(); ++r)
    if (ti.rails[r].lateral && spec_.structure.dim != 3)
      throw std::invalid_argument("track.irregularity: rail " + std::to_string(r) +
                                  " has a lateral profile, expected none on a planar (dim 2) model");
}

void ReducedModel::pruneStructureModes() {
  const int n1 = spec_.structure.numDofs();
  kept_row_.assign(n1, -1);
  std::vector<int> kept;
  auto keep = [&](int d, const char* what) {
    if (d < 0 || d >= n1)
      throw std::invalid_argument(std::string("ModelSpec.phi1_rows: ") + what + " DOF " + std::to_string(d) +
                                  " out of range, expected 0.." + std::to_string(n1 - 1));
    if (kept_row_[d] < 0) {
      kept_row_[d] = static_cast<int>(kept.size());
      kept.push_back(d);
    }
  };
  for (int d = 0; d < n1; ++d)
    if (dof_to_row_[d] >= 0) keep(d, "rail");
  for (int d : spec_.phi1_rows) keep(d, "kept");
  phi1_kept_.resize(static_cast<Eigen::Index>(kept.size()), m1_);
  for (std::size_t i = 0; i < kept.size(); ++i) phi1_kept_.row(i) = modes1_.phi.row(kept[i]);
  modes1_.phi.resize(0, m1_);  // frees the n_1 x m1 storage
  phi1_pruned_ = true;
}

Eigen::MatrixXd::ConstRowXpr ReducedModel::phi1Row(int dof1) const {
  if (!phi1_pruned_) return modes1_.phi.row(dof1);
  if (dof1 < 0 || dof1 >= static_cast<int>(kept_row_.size()) || kept_row_[dof1] < 0)
    throw std::out_of_range("ReducedModel::phi1Row: the row of body-1 DOF " + std::to_string(dof1) +
                            " was not kept (ModelSpec.prune_phi1; add it to ModelSpec.phi1_rows)");
  return phi1_kept_.row(kept_row_[dof1]);
}

}  // namespace flextrack
