#pragma once
/// @file
/// What defines a reduced model (built once, reduced_model.hpp): the two bodies, their modes
/// and damping, the rails and wheels, gravity and nodal loads, and the track irregularity.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "flextrack/fe/fe_model.hpp"
#include "flextrack/reduction/modal.hpp"
#include "flextrack/reduction/mode_kinds.hpp"
#include "flextrack/track/contact.hpp"
#include "flextrack/track/irregularity.hpp"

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
  enum class Body { Structure = 1, Vehicle = 2 };  ///< body 1 and body 2 of the paper
  Body body = Body::Structure;
  int node = 0;
  Component component = Uy;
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
  /// The track's up in 3D (the scene's track.normal or the frame vehicle's up): the track
  /// normal is this made perpendicular to the rails (trackFrame, mode_kinds.hpp). Zero: -gravity,
  /// or global y without gravity.
  Eigen::Vector3d track_up = Eigen::Vector3d::Zero();
  /// Gravity on the structure too (its self-weight sag). false: weight on the vehicle only, as
  /// in the classical moving-mass solutions that neglect the beam's own weight.
  bool structure_gravity = true;
  std::vector<NodalLoad> loads;
  /// The vehicle is a set of moving forces: its weights are nodal loads and its masses only keep
  /// body 2's mass matrix positive definite. The build then sets the contact blocks Mcc, Kcc,
  /// Dcc, Mnc, Dnc to zero: no inertia at all reaches Eq. (62), whose M0, C, K then do not
  /// depend on s (docs/theory.md, "Constant matrices").
  bool moving_force = false;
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

}  // namespace flextrack
