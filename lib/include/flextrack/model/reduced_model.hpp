#pragma once
/// @file
/// The reduced, constraint-free equations of motion (paper, Eqs. 38-62), assembled per step
/// from constant blocks precomputed once and B(s) = G(s) phi_1b:
///   M0 eta'' + C eta' + K eta = F,                                      Eq. (62)
///   M0 = T^T Mbar T, C = D0 + 2 s' D_alpha, K = K0 + s' K_alpha + s'' K_beta + s'^2 K_gamma,
///   F = T^T Fbar_e - K~0 p - s' K~_alpha p_s - s'' K~_beta p_s - s'^2 K~_gamma p_ss.
/// eta = [eta_1 (m1 structure modes); eta_2 (m2 vehicle fixed-interface modes)].
/// See docs/theory.md for the derivation of each block and the equation map.

#include <Eigen/Core>
#include <Eigen/Cholesky>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "flextrack/track/contact.hpp"
#include "flextrack/fe/fe_model.hpp"
#include "flextrack/integrators/integrator.hpp"
#include "flextrack/track/irregularity.hpp"
#include "flextrack/reduction/modal.hpp"
#include "flextrack/reduction/mode_kinds.hpp"

namespace flextrack {

/// Damping of one body.
struct DampingSpec {
  enum class Kind { None, Modal, Rayleigh, Matrix };
  Kind kind = Kind::None;
  double ratio = 0;  ///< Modal: the same ratio zeta for every mode (Eqs. 21, 28)
  Eigen::VectorXd ratios;  ///< Modal: per-mode ratios (overrides `ratio` where given)
  double alpha = 0;  ///< Rayleigh: D = alpha M + beta K
  double beta = 0;
  // Matrix: FeModel::D is used.
  /// Structure only: damp its rigid-body modes too. Off by default: damping acts on the
  /// deformation, and a free structure has no inertial ground for a damper to push on (the
  /// alpha M of Rayleigh damping, or a given matrix, would otherwise drag on its rigid-body
  /// motion and remove momentum). Modal damping never touches them (2 zeta sqrt(0) = 0).
  bool rigid_body_modes = false;
};

/// A nodal force component f(t) = value * shape(t) on one body.
struct NodalLoad {
  int body = 1;        ///< 1 structure, 2 vehicle
  int node = 0;
  int component = Uy;  ///< Component
  double value = 0;    ///< [N] or [N m]
  std::function<double(double)> shape;  ///< time function; empty = constant 1
};

/// Everything that defines the reduced model (built once).
struct ModelSpec {
  FeModel structure;                 ///< body 1 (supports already applied)
  int structure_modes = 10;          ///< m1 (with structure_mode_kinds: flexible modes of those kinds)
  /// Empty: keep the lowest structure_modes modes. Else keep the rigid ones and the lowest
  /// structure_modes flexible modes of these kinds (lowestModesOfKinds, mode_kinds.hpp).
  std::vector<ModeKind> structure_mode_kinds;
  DampingSpec structure_damping;
  FeModel vehicle;                   ///< body 2
  int vehicle_modes = 0;             ///< m2 (fixed-interface modes kept)
  DampingSpec vehicle_damping;
  std::vector<Rail> rails;
  std::vector<Wheel> wheels;         ///< contact nodes of body 2 (n_c = dim * wheels)
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  ///< [m/s^2], on the vehicle and (see below) the structure
  /// Gravity on the structure too (its self-weight sag). false: weight on the vehicle only, as
  /// in the classical moving-mass solutions that neglect the beam's own weight.
  bool structure_gravity = true;
  std::vector<NodalLoad> loads;
  /// After the build keep only the rows of phi_1 a run reads: the rail DOFs (phi1b) and
  /// `phi1_rows` (structure probes). structureModes().phi is then emptied (0 x m1; at 1e6 DOFs
  /// and 50 modes it is 400 MB) and phi1Row() serves the kept rows. false (the default) keeps
  /// the whole n_1 x m1 phi_1 for callers that recover full fields.
  bool prune_phi1 = false;
  /// Modal input: body 1's modes given (the first structure_modes of them are kept) instead
  /// of computed from structure.K, M; `structure` then holds only the partial mesh the modes
  /// are given on (K empty, M the diagonal masses used for the mode kinds).
  std::shared_ptr<const GivenModes> structure_given;
  /// The structure's lowest modes solved already (by the scene reader's mechanism check). The
  /// build takes its first structure_modes of them instead of solving again when they are
  /// enough, no structure_mode_kinds are asked for, and their fingerprint is that of
  /// structure.K, M (matrixFingerprint: a structure changed after the solve is solved anew).
  std::shared_ptr<const SolvedModes> structure_solved;
  std::vector<int> phi1_rows;  ///< body-1 DOFs kept besides the rail DOFs (with prune_phi1)
  /// Track irregularity (irregularity.hpp): one entry per rail, or null for straight rails
  /// (then p(s) = s p_s and nothing of it is computed).
  std::shared_ptr<const TrackIrregularity> irregularity;
};

/// Which terms of Eq. (62) a run needs: a term whose factor vanishes for the scene is not
/// computed (paper: "one can simply bypass that part of the computation").
struct TermSet {
  bool motion_damping = false;   ///< 2 s' D_alpha        (s' != 0)
  bool k_beta = false;           ///< s'' K_beta          (s'' != 0)
  bool k_gamma = false;          ///< s'^2 K_gamma        (s' != 0)
  bool k_alpha = false;          ///< s' K_alpha          (body-2 damping coupling contact DOFs, s' != 0)
  /// The body-2 damping blocks on the contact coordinates in D0 (B^T Dcc B, Dnc B): present
  /// whenever Dcc or Dnc is non-zero, whatever the motion (a parked vehicle is damped too).
  bool vehicle_contact_damping = false;
  bool structure_damping = false;///< phi_1^T D_1 phi_1
  bool vehicle_damping = false;  ///< D_2 blocks (Eq. 28 form or general)
  bool vehicle_modes = false;    ///< eta_2 block present (m2 > 0)
  bool k0_tilde = false;         ///< K~0 p       (body 2 not translation invariant on its rails)
  /// s' K~_alpha r_s: only the rail profile's part of p_s. Body-2 damping acts on the velocity
  /// relative to the rigid travel (q2b' - s' e), so the travel itself is not damped and the
  /// straight part of K~_alpha p_s cancels (docs/theory.md, "Damping acts on the
  /// deformation"); the profile's slope r_s is a real motion of the wheels and is damped.
  /// Needs a track irregularity and body-2 damping on the contact DOFs.
  bool k_alpha_tilde = false;
  bool k_beta_tilde = false;     ///< s'' K~_beta p_s  (drive reaction while accelerating; with a profile, r_s too)
  bool k_gamma_tilde = false;    ///< s'^2 K~_gamma p_ss (p_ss = r_ss: only with a track irregularity)
  bool time_loads = false;       ///< time-varying nodal loads
  /// A track irregularity: p(s) = s e + r(s), the profile evaluated at the wheels per step.
  bool irregularity = false;
  bool k0_tilde_r = false;       ///< K~0 r = B^T Kcc r (a vehicle strained by the profile's differences between wheels)
  /// A contact offset on some rail (Rail::offset): G, G_s, G_ss gain theta x offset (set by the
  /// model; the terms of Eq. 62 are the same, with the offset inside B, B_s, B_ss).
  bool contact_offset = false;
  /// Names of the terms in use, e.g. {"M0", "D0", "2s'D_alpha", "s'^2K_gamma"}.
  std::vector<std::string> names() const;
};

/// The invariant part of the reduced model: modes, constant body-2 blocks, rail tables,
/// load projections. Never modified by the per-step evaluation.
class ReducedModel {
 public:
  /// Build from a spec. @throws std::invalid_argument with the offending field on bad input.
  explicit ReducedModel(ModelSpec spec);
  /// Build from a spec reusing the structure modes, kinds and shares of `structure_donor` (if
  /// not null), which the caller guarantees was built from the same structure FE model,
  /// structure_modes, structure_mode_kinds, rail direction and gravity: a sweep over vehicles
  /// (study_sweep.hpp checks that by digest). The model is then the one ReducedModel(spec)
  /// builds, bit for bit, without the structure's eigen-solve.
  ReducedModel(ModelSpec spec, const ReducedModel* structure_donor);
  /// Build from a spec with the structure modes given instead of solved for: a model rebuilt
  /// from its serialised form (the Python module's pickle), the eigen-solve of body 1 skipped.
  /// They must be the modes the spec asks for (the lowest ones, or those of the kinds): that is
  /// not checked; checkModes (mode_check.hpp) checks that they are M-orthonormal eigenpairs of this
  /// structure. The vehicle reduction is computed as usual.
  /// @throws std::invalid_argument as the other constructor, or from checkModes.
  ReducedModel(ModelSpec spec, Modes structure_modes);

  int m1() const { return m1_; }
  int m2() const { return m2_; }
  int nc() const { return nc_; }
  int size() const { return m1_ + m2_; }
  int dim() const { return spec_.structure.dim; }
  const ModelSpec& spec() const { return spec_; }
  const ContactKinematics& contact() const { return contact_; }
  const Modes& structureModes() const { return modes1_; }
  /// true when the build took the structure's modes from ModelSpec::structure_solved (the
  /// scene reader's eigen-solve) instead of solving again.
  bool structureModesReused() const { return modes_reused_; }
  /// What dominates each kept structure mode (mode_kinds.hpp), in the track frame.
  const std::vector<ModeKind>& structureModeKinds() const { return kinds1_; }
  const std::vector<ModeShares>& structureModeShares() const { return shares1_; }
  const VehicleReduction& vehicleReduction() const { return red2_; }
  /// Terms that may be non-zero for this model whatever the motion (the run narrows them).
  const TermSet& modelTerms() const { return model_terms_; }
  /// Seconds spent building (eigen-solves and constant blocks).
  double buildSeconds() const { return build_seconds_; }
  /// Peak resident set size of the process when the build ended [bytes] (getrusage).
  double buildPeakRss() const { return build_peak_rss_; }

  /// Row of phi_1 at a body-1 DOF (1 x m1): from structureModes().phi, or after pruning
  /// (ModelSpec::prune_phi1) from the kept rows. @throws std::out_of_range if it was pruned.
  Eigen::MatrixXd::ConstRowXpr phi1Row(int dof1) const;
  /// true if structureModes().phi was emptied after the build (ModelSpec::prune_phi1).
  bool phi1Pruned() const { return phi1_pruned_; }
  /// Signed largest translation of each structure mode over all nodes (m1): the value of
  /// phi_1(d, j) with the largest |.| over translational DOFs d (0 for a mode with none).
  const Eigen::VectorXd& modePeakTranslation() const { return peak_translation_; }
  /// phi_1^T M_1 r for the rigid-body fields r of body 1 (m1 x 6): columns 0..2 unit
  /// translations along x, y, z; 3..5 unit rotations about the x, y, z axes through the origin.
  /// (Planar models: only columns 0, 1 and 5 are filled, the rest are zero.)
  const Eigen::MatrixXd& phi1MRigid() const { return phi1_m_rigid_; }

  // Constant blocks (names follow docs/theory.md).
  const Eigen::MatrixXd& phi1b() const { return phi1b_; }   ///< n_1b x m1 rail DOF rows of phi_1
  int phi1bRow(int dof1) const { return dof_to_row_[dof1]; } ///< row of a body-1 DOF in phi1b, -1
  const Eigen::MatrixXd& Mcc() const { return Mcc_; }   ///< phi~2^T M2 phi~2
  const Eigen::MatrixXd& Kcc() const { return Kcc_; }   ///< phi~2^T K2 phi~2
  const Eigen::MatrixXd& Dcc() const { return Dcc_; }   ///< phi~2^T D2 phi~2
  const Eigen::MatrixXd& Mnc() const { return Mnc_; }   ///< phi_2n^T M2 phi~2
  const Eigen::MatrixXd& Dnc() const { return Dnc_; }   ///< phi_2n^T D2 phi~2
  const Eigen::MatrixXd& D1() const { return D1_; }     ///< phi_1^T D1 phi_1 (m1 x m1)
  const Eigen::MatrixXd& Dnn() const { return Dnn_; }   ///< phi_2n^T D2 phi_2n (m2 x m2)
  const Eigen::VectorXd& pdir() const { return pdir_; } ///< p_s: travel direction per contact DOF
  const Eigen::VectorXd& f1() const { return f1_; }     ///< phi_1^T F_1 (gravity)
  const Eigen::VectorXd& f2c() const { return f2c_; }   ///< phi~2^T F_2 (gravity)
  const Eigen::VectorXd& f2n() const { return f2n_; }   ///< phi_2n^T F_2 (gravity)
  const Eigen::VectorXd& KccP() const { return Kcc_p_; }///< Kcc p_s (zero when translation invariant)
  const Eigen::VectorXd& MccP() const { return Mcc_p_; }///< Mcc p_s
  const Eigen::VectorXd& MncP() const { return Mnc_p_; }///< Mnc p_s
  const Eigen::VectorXd& DccP() const { return Dcc_p_; }///< Dcc p_s
  const Eigen::VectorXd& DncP() const { return Dnc_p_; }///< Dnc p_s
  /// The track irregularity (null: straight rails).
  const TrackIrregularity* irregularity() const { return spec_.irregularity.get(); }
  bool irregular() const { return static_cast<bool>(spec_.irregularity); }
  /// Unit directions of the vertical profile (the track frame's normal) and of the lateral
  /// one (travel x normal; 3D only).
  const Eigen::Vector3d& profileNormal() const { return profile_normal_; }
  const Eigen::Vector3d& profileLateral() const { return profile_lateral_; }
  /// Projections of the time-varying nodal loads: column j = [phi_1^T f_j ; phi~2^T f_j ; phi_2n^T f_j].
  const Eigen::MatrixXd& loadProjections() const { return load_proj_; }

 private:
  /// The constructors' body. given: the structure modes (or null); structure_donor: a model of the
  /// same structure whose modes are taken (or null).
  void build(const Modes* given, const ReducedModel* structure_donor);
  // The build's phases, in the order build() runs them (each reads what the ones before set).
  /// modes1_, kinds1_, shares1_, m1_: Eqs. (19)-(20), or the modes given or lent.
  void buildStructureModes(const Modes* given, const ReducedModel* structure_donor, const TrackFrame& frame);
  void buildVehicleReduction();   ///< red2_, m2_, nc_: Eqs. (23)-(25)
  void buildRailRows();           ///< phi1b_, dof_to_row_
  void buildVehicleBlocks();      ///< Mcc_, Kcc_, Mnc_ and the body-2 damping blocks
  void buildStructureDamping();   ///< D1_: Eq. (21) or its generalisations
  void buildTravelProducts();     ///< pdir_ and the blocks times it
  void buildLoadProjections();    ///< gravity (Eq. (40)) and the nodal loads' columns
  void buildRunProjections();     ///< peak translations, phi_1^T M_1 r; prunes phi_1 if asked
  void buildModelTerms(const TrackFrame& frame);  ///< model_terms_, the profile directions
  ModelSpec spec_;
  ContactKinematics contact_;
  Modes modes1_;
  bool modes_reused_ = false;
  std::vector<ModeKind> kinds1_;
  std::vector<ModeShares> shares1_;
  VehicleReduction red2_;
  TermSet model_terms_;
  int m1_ = 0, m2_ = 0, nc_ = 0;
  double build_seconds_ = 0, build_peak_rss_ = 0;
  bool phi1_pruned_ = false;
  Eigen::MatrixXd phi1_kept_;            ///< kept rows of phi_1 (pruned only)
  std::vector<int> kept_row_;            ///< row in phi1_kept_ of each body-1 DOF, -1 (pruned only)
  Eigen::VectorXd peak_translation_;
  Eigen::MatrixXd phi1_m_rigid_;
  void pruneStructureModes();
  Eigen::MatrixXd phi1b_;
  std::vector<int> dof_to_row_;
  Eigen::MatrixXd Mcc_, Kcc_, Dcc_, Mnc_, Dnc_, D1_, Dnn_, load_proj_;
  Eigen::VectorXd pdir_, f1_, f2c_, f2n_, Kcc_p_, Mcc_p_, Mnc_p_, Dcc_p_, Dnc_p_;
  Eigen::Vector3d profile_normal_ = Eigen::Vector3d::UnitY(), profile_lateral_ = Eigen::Vector3d::UnitZ();
  void checkIrregularity() const;
};

/// Per-step buffers, sized once from a model (Pinocchio's Data). evaluate() fills M0, C, K, F
/// and the contact matrices B, B_s, B_ss without allocating.
struct Workspace {
  explicit Workspace(const ReducedModel& model);
  Eigen::MatrixXd M0, C, K;   ///< n x n, n = m1 + m2
  Eigen::VectorXd F;          ///< n
  Eigen::MatrixXd B, B_s, B_ss;  ///< n_c x m1: G phi_1b and its s-derivatives
  Eigen::MatrixXd McB, McBs, McBss, DcB, DcBs, KcB;  ///< n_c x m1 products with the constant blocks
  Eigen::VectorXd p;          ///< n_c, p(s) = s e + r(s) (e the travel direction per wheel; r = 0 on straight rails)
  /// Track irregularity (sized n_c only when the model has one): the profile offsets of the
  /// wheels r(s), and r_s, r_ss; r_acc, r_force scratch. p_s = e + r_s, p_ss = r_ss.
  Eigen::VectorXd r, r_s, r_ss, r_acc, r_force;
  /// Per wheel: the vertical and lateral profile r at its rail coordinate [m] (output columns).
  Eigen::VectorXd wheel_r_vertical, wheel_r_lateral;
  std::vector<std::size_t> profile_cache;  ///< per wheel x {vertical, lateral}: the table lookup's cached interval
  Eigen::MatrixXd Bt, B_st, B_sst;  ///< m1 x n_c: B, B_s, B_ss transposed (built first, contiguous wheel rows)
  Eigen::VectorXd phi_row;    ///< m1 scratch: one row of phi_1b
  std::vector<WheelStencil> stencils;
  TermSet terms;              ///< the terms evaluate() computes (set by the caller once)
  double s = 0, s_dot = 0, s_ddot = 0;  ///< where the buffers were last evaluated
};

/// Fill ws.B, ws.B_s, ws.B_ss at s (wheel stencils, `side` as ContactKinematics::stencil).
void evaluateContact(const ReducedModel& model, Workspace& ws, double s, int side);

/// Eq. (62) at (s, s', s'') and time t (for time-varying loads): fills ws.M0, ws.C, ws.K, ws.F.
/// Only the terms in ws.terms are computed. No allocation.
void evaluate(const ReducedModel& model, Workspace& ws, double s, double s_dot, double s_ddot,
              double t, int side = +1);

/// true when Eq. (62) of this model, with these terms, has the diagonal-plus-low-rank form of
/// evaluateLowRank: the structure's damping diagonal in its modes (none, modal, Rayleigh; a
/// damping matrix projected on the modes is dense).
bool hasLowRankForm(const ReducedModel& model, const TermSet& terms);
/// Rank of that form: r = n_c + m2.
int lowRankOf(const ReducedModel& model);

/// Eq. (62) at (s, s', s'') and t in the form X = diag(dX) + L Y_X (integrator.hpp,
/// LowRankForm), with L = [B^T 0; 0 I_m2] (n x (n_c + m2)): every coupling of the modal
/// coordinates runs through the wheels' n_c rows B = G phi_1b and the vehicle's m2 modes, so
///   M0 = diag(1) + L [Mcc B, Mnc^T; Mnc B, 0],
///   C  = diag(D1, diag Dnn) + L [Dcc B + 2 s' Mcc B_s, Dnc^T; Dnc B + 2 s' Mnc B_s, Dnn - diag Dnn],
///   K  = diag(Lambda_1, Lambda_2) + L [Kcc B + s'' Mcc B_s + s'^2 Mcc B_ss + s' Dcc B_s, 0; (the same with Mnc, Dnc), 0]
/// (each term only when ws.terms has it, as evaluate()). Also fills ws.B, B_s, B_ss and ws.F;
/// not ws.M0, C, K. O(n r^2); no allocation. Requires hasLowRankForm (not checked per call)
/// and form sized n x r (form.resize(model.size(), lowRankOf(model))).
void evaluateLowRank(const ReducedModel& model, Workspace& ws, double s, double s_dot, double s_ddot, double t,
                     int side, LowRankForm& form);

/// Physical quantities recovered from (eta, eta', eta'') after evaluate() at the same s.
struct Recovered {
  /// Wheel displacements, velocities, accelerations (Eq. 63: G q1b + p and its derivatives).
  /// At a component the wheel leaves free (Wheel::constrained) this is the motion of the rail
  /// point under the wheel, not the wheel's own (an internal DOF: probe the vehicle node).
  Eigen::VectorXd q2b, q2b_dot, q2b_ddot;
  Eigen::VectorXd q2b_rel_dot;  ///< q2b' - s' p_s: wheel velocities relative to the rigid travel (damped)
  Eigen::VectorXd contact_force;          ///< F_c (n_c): force of body 2 on body 1 [N], Eq. (9); 0 at a free component
  double kinetic = 0, potential = 0;      ///< energies [J] (potential includes gravity)
  /// Vibration energy [J]: the kinetic energy relative to the rigid travel plus the elastic
  /// energy of both bodies (no gravity, no travel). The scale of the energy balance.
  double vibration = 0;
  double damping_power = 0;               ///< v_rel^T D v_rel [W] (>= 0), v_rel relative to the travel
  /// Power of the drive [W]: the constraint forces, -s' F_c.(G_s q_1b + p_s), plus the power
  /// it spends on the vehicle's dampers through the travelling frame, -s' p~^T D2 v_rel.
  double drive_power = 0;
  double load_power = 0;                  ///< power of time-varying nodal loads [W]
  Eigen::VectorXd work;                   ///< scratch (G_s q_1b), sized once
  Eigen::VectorXd tmp_c, tmp_1, tmp_2;    ///< scratch of sizes n_c, m1, m2
  explicit Recovered(const ReducedModel& model);
};

/// Contact forces (Eq. 9 with E_2 of Eq. 11, projected on phi~2), energies and powers.
void recover(const ReducedModel& model, const Workspace& ws, const Eigen::VectorXd& eta,
             const Eigen::VectorXd& eta_dot, const Eigen::VectorXd& eta_ddot, double t,
             Recovered& out);

/// Velocity jump where B_s jumps (a wheel entering or leaving the structure over a support
/// with non-zero slope, or crossing an element boundary where the axial rows of G_s jump) or
/// the profile's slope r_s does (a kink of a piecewise-linear table): plastic impulse along the
/// eliminated constraint, T^T Mbar (qbar'+ - qbar'-) = 0, i.e.
///   M0 (eta'+ - eta'-) = -s' [B^T Mcc dBe; Mnc dBe],  dBe = (B_s+ - B_s-) eta_1 + (r_s+ - r_s-).
/// `before` holds B_s behind the switch point (evaluateContact with side -1 for forward
/// travel) and `after` the full evaluate() ahead of it (side +1). Updates eta_dot in place.
/// Runs only at switch points, so it may allocate (one small LDLT).
/// @return the kinetic energy the impact dissipates [J], 1/2 |qbar'+ - qbar'-|^2 in the Mbar
///   norm (>= 0): with T^T Mbar (qbar'+ - qbar'-) = 0 it is
///   1/2 (s'^2 dBe^T Mcc dBe - d_eta'^T M0 d_eta'). The rest of the
///   kinetic-energy change at the switch point is the impulsive work of the prescribed travel.
double velocityJump(const ReducedModel& model, const Workspace& before, const Workspace& after,
                    double s_dot, const Eigen::VectorXd& eta, Eigen::VectorXd& eta_dot);

}  // namespace flextrack
