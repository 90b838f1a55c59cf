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
#include "flextrack/model/free_rotation.hpp"
#include "flextrack/model/model_spec.hpp"
#include "flextrack/model/term_set.hpp"

namespace flextrack {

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
  /// The drive's stiffness on a free structure's rigid rotation (free_rotation.hpp); inactive
  /// for a supported structure.
  const FreeRotation& freeRotation() const { return free_rotation_; }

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
  /// The sum of the columns of loadProjections() whose load has no time function (constant
  /// loads, e.g. the weights of moving forces): Eq. (62) and the recovery add it once instead
  /// of one column per load.
  const Eigen::VectorXd& constantLoadProjection() const { return const_load_proj_; }
  /// The indices of the loads that have a time function (the columns added one by one).
  const std::vector<int>& shapedLoads() const { return shaped_loads_; }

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
  FreeRotation free_rotation_;
  void pruneStructureModes();
  Eigen::MatrixXd phi1b_;
  std::vector<int> dof_to_row_;
  Eigen::MatrixXd Mcc_, Kcc_, Dcc_, Mnc_, Dnc_, D1_, Dnn_, load_proj_;
  Eigen::VectorXd pdir_, f1_, f2c_, f2n_, Kcc_p_, Mcc_p_, Mnc_p_, Dcc_p_, Dnc_p_;
  Eigen::VectorXd const_load_proj_;
  std::vector<int> shaped_loads_;
  Eigen::Vector3d profile_normal_ = Eigen::Vector3d::UnitY(), profile_lateral_ = Eigen::Vector3d::UnitZ();
  void checkIrregularity() const;
};

}  // namespace flextrack

// The per-step buffers, declared in their own header; the algorithms on a model (evaluate,
// recover, the low-rank products, the velocity jump) are in algorithm/, one layer up.
#include "flextrack/model/workspace.hpp"
