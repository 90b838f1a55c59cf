#include "flextrack/reduced_model.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "flextrack/progress.hpp"
#include "flextrack/rigid_body.hpp"

#include "reduced_model_detail.hpp"
#include "small_dense.hpp"

namespace flextrack {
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

double maxAbs(const Eigen::MatrixXd& A) { return A.size() ? A.cwiseAbs().maxCoeff() : 0.0; }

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
  if (vehicle_modes) n.push_back("eta_2");
  if (time_loads) n.push_back("F_e(t)");
  return n;
}

namespace {

// The kept modes of a modal input: the first structure_modes (all rigid ones among them).
Modes givenModes(const GivenModes& g, const ModelSpec& spec) {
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
  const FeModel& s1 = spec_.structure;
  const FeModel& s2 = spec_.vehicle;
  if (!spec_.gravity.allFinite())
    throw std::invalid_argument("loads.gravity: found a non-finite component, expected finite [m/s^2]");

  // Body 1: modal reduction, Eqs. (19)-(20) (or the modes given, checked by the caller).
  const TrackFrame frame = trackFrame(s1.dim, contact_.direction(), spec_.gravity);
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
      modes1_ = givenModes(*modal_input, spec_);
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

  // Body 2: boundary coordinates retained, Eqs. (23)-(25).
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

  // phi_1b: the rows of phi_1 at the rail DOFs, the only ones G touches.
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

  // Constant body-2 blocks (READING_NOTES: every s-dependent matrix of Eqs. 51-61 is a
  // product of these with B(s) = G(s) phi_1b).
  const Eigen::MatrixXd& Pt = red2_.phiTilde2;
  const Eigen::MatrixXd& Pn = red2_.phi2n;
  Mcc_ = Pt.transpose() * (s2.M * Pt);
  Kcc_ = Pt.transpose() * (s2.K * Pt);
  Mnc_ = Pn.transpose() * (s2.M * Pt);
  Mcc_ = 0.5 * (Mcc_ + Mcc_.transpose()).eval();
  Kcc_ = 0.5 * (Kcc_ + Kcc_.transpose()).eval();
  vehicleDamping(spec_, red2_, Mcc_, Kcc_, Mnc_, Dcc_, Dnc_, Dnn_);

  // Body-1 damping, Eq. (21) or its generalisations.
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
      if (!s1.D || modal_input) throw std::invalid_argument("structure.damping: 'matrix' given but the structure has no damping matrix");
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

  // p(s) = s p_s on straight parallel rails (the vehicle mesh is given at s = 0).
  const int dim = s1.dim;
  pdir_.resize(nc_);
  for (int k = 0; k < contact_.numWheels(); ++k) pdir_.segment(k * dim, dim) = contact_.direction().head(dim);
  Kcc_p_ = Kcc_ * pdir_;
  Mcc_p_ = Mcc_ * pdir_;
  Mnc_p_ = Mnc_ * pdir_;
  Dcc_p_ = Dcc_ * pdir_;
  Dnc_p_ = Dnc_ * pdir_;

  // Gravity, Eq. (40): F_e = T^T Fbar_e for any load vector (READING_NOTES: the paper's (5),
  // (11) are zero on boundary DOFs; a real scene has weight on the wheels and rails).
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
    const FeModel& body = L.body == 1 ? s1 : s2;
    if (L.body != 1 && L.body != 2)
      throw std::invalid_argument(name + ".body: found " + std::to_string(L.body) + ", expected structure or vehicle");
    if (L.node < 0 || L.node >= body.numNodes())
      throw std::invalid_argument(name + ".node: found " + std::to_string(L.node) + ", expected a node in [0, " +
                                  std::to_string(body.numNodes()) + ")");
    if (L.component < 0 || L.component > 5)
      throw std::invalid_argument(name + ".component: found " + std::to_string(L.component) + ", expected 0..5");
    const int d = body.dof(L.node, L.component);
    if (d < 0) continue;  // a load on a fixed DOF does no work on the system
    if (L.body == 1) {
      load_proj_.col(j).head(m1_) = L.value * modes1_.phi.row(d).transpose();
    } else {
      load_proj_.col(j).segment(m1_, nc_) = L.value * Pt.row(d).transpose();
      if (m2_ > 0) load_proj_.col(j).tail(m2_) = L.value * Pn.row(d).transpose();  // (m2 = 0: no storage)
    }
  }

  // What a run reads of the whole phi_1 besides rows: each mode's largest translation (the
  // "mode" initial state) and the rigid-body projections (momentum balance).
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
  if (modal_input) {
    phi1_m_rigid_ = modal_input->rigid_projections.topRows(m1_);
  } else {
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    for (int c = 0; c < dim; ++c)
      phi1_m_rigid_.col(c) = modes1_.phi.transpose() * (s1.M * rigidBodyField(s1, Eigen::Vector3d::Unit(c), zero));
    for (int ax = dim == 2 ? 2 : 0; ax < 3; ++ax)
      phi1_m_rigid_.col(3 + ax) = modes1_.phi.transpose() * (s1.M * rigidBodyField(s1, zero, Eigen::Vector3d::Unit(ax)));
  }
  if (spec_.prune_phi1) pruneStructureModes();

  // Terms that can be non-zero for this model (the motion narrows them in termsForRun).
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
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  build_peak_rss_ = peakRssBytes();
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

Workspace::Workspace(const ReducedModel& model) {
  const int n = model.size(), m1 = model.m1(), nc = model.nc();
  M0 = Eigen::MatrixXd::Zero(n, n);
  C = Eigen::MatrixXd::Zero(n, n);
  K = Eigen::MatrixXd::Zero(n, n);
  F = Eigen::VectorXd::Zero(n);
  for (Eigen::MatrixXd* A : {&B, &B_s, &B_ss, &McB, &McBs, &McBss, &DcB, &DcBs, &KcB}) *A = Eigen::MatrixXd::Zero(nc, m1);
  for (Eigen::MatrixXd* A : {&Bt, &B_st, &B_sst}) *A = Eigen::MatrixXd::Zero(m1, nc);
  phi_row = Eigen::VectorXd::Zero(m1);
  p = Eigen::VectorXd::Zero(nc);
  stencils.resize(model.contact().numWheels());
  terms = model.modelTerms();
  if (model.irregular()) {
    const int nw = model.contact().numWheels();
    for (Eigen::VectorXd* v : {&r, &r_s, &r_ss, &r_acc, &r_force}) *v = Eigen::VectorXd::Zero(nc);
    wheel_r_vertical = Eigen::VectorXd::Zero(nw);
    wheel_r_lateral = Eigen::VectorXd::Zero(nw);
    profile_cache.assign(2 * static_cast<std::size_t>(nw), 0);
  }
}

namespace {

// The wheels' profile offsets r, r_s, r_ss at s (one cached lookup per profile and wheel).
void evaluateProfile(const ReducedModel& model, Workspace& ws, double s) {
  const ContactKinematics& ck = model.contact();
  const TrackIrregularity& ti = *model.irregularity();
  const int dim = ck.dim();
  const Eigen::Vector3d& n = model.profileNormal();
  const Eigen::Vector3d& l = model.profileLateral();
  for (int k = 0; k < ck.numWheels(); ++k) {
    const RailIrregularity& ri = ti.rails[ck.wheels()[k].rail];
    const double sigma = ck.sigma(k, s);
    ProfileValue v, h;
    if (ri.vertical) v = ri.vertical->eval(sigma, ws.profile_cache[2 * k]);
    if (ri.lateral) h = ri.lateral->eval(sigma, ws.profile_cache[2 * k + 1]);
    ws.wheel_r_vertical(k) = v.r;
    ws.wheel_r_lateral(k) = h.r;
    for (int i = 0; i < dim; ++i) {
      ws.r(k * dim + i) = v.r * n(i) + h.r * l(i);
      ws.r_s(k * dim + i) = v.r_s * n(i) + h.r_s * l(i);
      ws.r_ss(k * dim + i) = v.r_ss * n(i) + h.r_ss * l(i);
    }
  }
}

}  // namespace

void evaluateContact(const ReducedModel& model, Workspace& ws, double s, int side) {
  const ContactKinematics& ck = model.contact();
  const int dim = ck.dim();
  const Eigen::Index m1 = model.m1();
  const Eigen::MatrixXd& phi1b = model.phi1b();
  // Built transposed (m1 x n_c: a wheel row of B is a contiguous column), then copied into B.
  // Each entry is the same sum over the stencil slots c in the same order as B.row(r) +=
  // N(i, c) phi_1b.row(row); a slot with N(i, c) == 0 is skipped, which leaves the sum's bits
  // unchanged (adding +-0 to an entry that starts at +0 never changes it, phi_1b is finite).
  ws.Bt.setZero();
  ws.B_st.setZero();
  ws.B_sst.setZero();
  double* row = ws.phi_row.data();
  for (int k = 0; k < ck.numWheels(); ++k) {
    WheelStencil& st = ws.stencils[k];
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
  ws.B = ws.Bt.transpose();
  ws.B_s = ws.B_st.transpose();
  ws.B_ss = ws.B_sst.transpose();
  ws.p = s * model.pdir();
  if (model.irregular()) {
    evaluateProfile(model, ws, s);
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

}  // namespace

void evaluate(const ReducedModel& model, Workspace& ws, double s, double s_dot, double s_ddot, double t,
              int side) {
  evaluateContact(model, ws, s, side);
  ws.s_dot = s_dot;
  ws.s_ddot = s_ddot;
  evaluateBlocks(model, ws, s_dot, s_ddot);
  detail::evaluateLoad(model, ws, s, s_dot, s_ddot, t);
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
  if (on.time_loads) {
    const Eigen::MatrixXd& P = model.loadProjections();
    for (int j = 0; j < P.cols(); ++j) {
      const NodalLoad& L = model.spec().loads[j];
      const double f = L.shape ? L.shape(t) : 1.0;
      F1.noalias() += f * P.col(j).head(m1);
      F1.noalias() += f * (B.transpose() * P.col(j).segment(m1, model.nc()));
    }
  }
  if (m2 > 0) {
    auto F2 = ws.F.tail(m2);
    F2 = model.f2n();
    if (on.k_beta_tilde && accel) F2.noalias() -= s_ddot * model.MncP();
    if (on.time_loads) {
      const Eigen::MatrixXd& P = model.loadProjections();
      for (int j = 0; j < P.cols(); ++j) {
        const NodalLoad& L = model.spec().loads[j];
        F2.noalias() += (L.shape ? L.shape(t) : 1.0) * P.col(j).tail(m2);
      }
    }
  }
  if (on.irregularity) evaluateProfileForces(model, ws, s_dot, s_ddot);
}

Recovered::Recovered(const ReducedModel& model) {
  const int nc = model.nc();
  q2b = Eigen::VectorXd::Zero(nc);
  q2b_dot = Eigen::VectorXd::Zero(nc);
  q2b_rel_dot = Eigen::VectorXd::Zero(nc);
  q2b_ddot = Eigen::VectorXd::Zero(nc);
  contact_force = Eigen::VectorXd::Zero(nc);
  work = Eigen::VectorXd::Zero(nc);
  tmp_c = Eigen::VectorXd::Zero(nc);
  tmp_1 = Eigen::VectorXd::Zero(model.m1());
  tmp_2 = Eigen::VectorXd::Zero(model.m2());
}

void recover(const ReducedModel& model, const Workspace& ws, const Eigen::VectorXd& eta,
             const Eigen::VectorXd& eta_dot, const Eigen::VectorXd& eta_ddot, double t, Recovered& out) {
  const int m1 = model.m1(), m2 = model.m2(), nc = model.nc();
  const auto e1 = eta.head(m1), e1d = eta_dot.head(m1), e1dd = eta_ddot.head(m1);
  const auto e2 = eta.tail(m2), e2d = eta_dot.tail(m2), e2dd = eta_ddot.tail(m2);
  const double s = ws.s, sd = ws.s_dot, sdd = ws.s_ddot;
  const Eigen::VectorXd& pdir = model.pdir();
  // Wheel kinematics from Eq. (63) and its time derivatives (cf. Eqs. 35-36).
  out.q2b.noalias() = ws.B * e1;          // elastic part; p = s p_s added below
  out.work.noalias() = ws.B_s * e1;       // G_s q_1b
  if (model.irregular()) {                // p = s e + r: q2b gains r, the slope term G_s q_1b + p_s gains r_s
    out.q2b += ws.r;
    out.work += ws.r_s;
  }
  out.q2b_dot.noalias() = ws.B * e1d;
  out.q2b_dot += sd * (out.work + pdir);
  out.q2b_ddot.noalias() = ws.B * e1dd;
  out.q2b_ddot.noalias() += (2 * sd) * (ws.B_s * e1d);
  out.q2b_ddot += sdd * (out.work + pdir);
  out.q2b_ddot.noalias() += (sd * sd) * (ws.B_ss * e1);
  if (model.irregular()) out.q2b_ddot += (sd * sd) * ws.r_ss;
  // Relative to the rigid travel s' p_s: what body-2 damping acts on.
  out.q2b_rel_dot = out.q2b_dot - sd * pdir;
  // Contact force from the body-2 equation (9) with E_2 of (11), projected on phi~_2
  // (phi~_2^T E_2 = -I):  F_c = phi~2^T (F_2e - M_2 q2'' - D_2 q2' - K_2 q2).
  Eigen::VectorXd& Fc = out.contact_force;
  Fc = model.f2c();
  Fc.noalias() -= model.Mcc() * out.q2b_ddot;
  Fc.noalias() -= model.Kcc() * out.q2b;
  if (ws.terms.k0_tilde) Fc -= s * model.KccP();
  if (m2 > 0) Fc.noalias() -= model.Mnc().transpose() * e2dd;
  if (ws.terms.vehicle_damping) {
    Fc.noalias() -= model.Dcc() * out.q2b_rel_dot;
    if (m2 > 0) Fc.noalias() -= model.Dnc().transpose() * e2d;
  }
  double load_power = 0;
  if (ws.terms.time_loads) {
    const Eigen::MatrixXd& P = model.loadProjections();
    for (int j = 0; j < P.cols(); ++j) {
      const NodalLoad& L = model.spec().loads[j];
      const double f = L.shape ? L.shape(t) : 1.0;
      Fc += f * P.col(j).segment(m1, nc);
      load_power += f * (P.col(j).head(m1).dot(e1d) + P.col(j).segment(m1, nc).dot(out.q2b_dot) +
                         P.col(j).tail(m2).dot(e2d));
    }
  }
  // Energies: body 1 in modal coordinates (phi_1^T M_1 phi_1 = I), body 2 in (eta_2, q_2b).
  // Products go through the preallocated scratch vectors (a dot with a product expression
  // would allocate a temporary).
  const Eigen::VectorXd& lam1 = model.structureModes().lambda;
  Eigen::VectorXd& tc = out.tmp_c;
  tc.noalias() = model.Mcc() * out.q2b_dot;
  double kin = 0.5 * e1d.squaredNorm() + 0.5 * out.q2b_dot.dot(tc);
  const Eigen::VectorXd& vr = out.q2b_rel_dot;
  tc.noalias() = model.Mcc() * vr;
  double kin_rel = 0.5 * e1d.squaredNorm() + 0.5 * vr.dot(tc);  // kinetic energy relative to the travel
  double strain = 0.5 * e1.dot(lam1.cwiseProduct(e1));
  double pot = strain - model.f1().dot(e1);
  // 1/2 q2b^T Kcc q2b with q2b = B eta_1 + s p_s, expanded so that Kcc p_s ~ 0 cancels exactly.
  tc.noalias() = model.Kcc() * out.q2b;
  const double strain2 = 0.5 * out.q2b.dot(tc) + s * out.q2b.dot(model.KccP()) + 0.5 * s * s * pdir.dot(model.KccP());
  strain += strain2;
  pot += strain2;
  pot -= model.f2c().dot(out.q2b) + s * model.f2c().dot(pdir);
  // Dissipation v_rel^T D v_rel (structure: its own velocities; vehicle: relative to the
  // travel), and the power the drive spends on the vehicle's dampers through the travelling
  // frame they push on, s' p~^T D2 v_rel = s' (DccP . v_rel + DncP . eta2').
  out.tmp_1.noalias() = model.D1() * e1d;
  tc.noalias() = model.Dcc() * vr;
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
  out.load_power = load_power;
  // Power of the eliminated constraint forces (the drive): F_c^T (G q1' - q2b') = -s' F_c^T
  // (G_s q_1b + p_s), and the drive's share of the vehicle's damper forces.
  out.drive_power = -sd * Fc.dot(out.work + pdir) - sd * p_frame;
  out.q2b += s * pdir;
}

double velocityJump(const ReducedModel& model, const Workspace& before, const Workspace& after, double s_dot,
                    const Eigen::VectorXd& eta, Eigen::VectorXd& eta_dot) {
  const int m1 = model.m1(), m2 = model.m2();
  const Eigen::MatrixXd dBs = after.B_s - before.B_s;
  if (dBs.cwiseAbs().maxCoeff() == 0.0 || s_dot == 0.0) return 0.0;
  // M0 (eta'+ - eta'-) = -s' T^T Mbar (T_s+ - T_s-) eta, with
  // T^T Mbar dT_s = [B^T Mcc dB_s, 0; Mnc dB_s, 0].
  const Eigen::VectorXd dBe = dBs * eta.head(m1);
  Eigen::VectorXd rhs(m1 + m2);
  rhs.head(m1) = -s_dot * (after.B.transpose() * (model.Mcc() * dBe));
  if (m2 > 0) rhs.tail(m2) = -s_dot * (model.Mnc() * dBe);
  const Eigen::VectorXd d_eta_dot = after.M0.ldlt().solve(rhs);
  eta_dot += d_eta_dot;
  // Dissipated energy 1/2 |dv|^2_Mbar, dv = T d_eta' + s' dT_s eta: with T^T Mbar dv = 0 (the
  // update's condition) |dv|^2 = s' dv^T Mbar dT_s eta = s'^2 dBe^T Mcc dBe - d_eta'^T M0 d_eta'.
  const double loss = 0.5 * (s_dot * s_dot * dBe.dot(model.Mcc() * dBe) - d_eta_dot.dot(after.M0 * d_eta_dot));
  return std::max(0.0, loss);  // >= 0 up to round-off
}

}  // namespace flextrack
