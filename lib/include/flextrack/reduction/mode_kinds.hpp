#pragma once
/// @file
/// What dominates each structure mode: its kinetic energy split among the
/// DOF families of the track frame (docs/theory.md, "Mode kinds"):
///   axial      translation along the track (rails, element axes along it),
///   transverse translation along the rail's normal (the vehicle's up, else the gravity
///              direction; in 2D the in-plane normal) and rotation about the lateral axis:
///              bending in the vertical plane,
///              the motion that wheel loads excite,
///   lateral    translation along the lateral axis and rotation about the normal: bending out of
///              that plane (3D only),
///   torsion    rotation about the track direction: the nodal rotations, and in 3D the turn of
///              each cross-section of several nodes fitted to their translations
///              (section_rotation.hpp; a truss twists that way).
/// Shares use the diagonal of M (a lumped view; the partition is exact for a lumped mass and
/// sums to one), with each node's translation (rotation) vector projected on the track frame.
/// Rigid-body modes (Modes::rigid) and zero-energy modes are tagged as such, not by share.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flextrack/fe/fe_model.hpp"
#include "flextrack/reduction/modal.hpp"

namespace flextrack {

enum class ModeKind { Rigid, ZeroEnergy, Axial, Transverse, Lateral, Torsion };

/// "rigid", "zero_energy", "axial", "transverse", "lateral", "torsion".
const char* modeKindName(ModeKind kind);
/// Parse a name of modeKindName (flexible kinds only); false if it is not one.
bool parseModeKind(const std::string& name, ModeKind& kind);

/// Orthonormal track frame: along the travel, the rail's normal, lateral = along x normal.
struct TrackFrame {
  Eigen::Vector3d along = Eigen::Vector3d::UnitX();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitY();
  Eigen::Vector3d lateral = Eigen::Vector3d::UnitZ();
};

/// The frame for a travel direction: in 3D normal = `up` made perpendicular to it when `up` is
/// given (non-zero: the vehicle's up or the scene's track.normal, ModelSpec::track_up), else
/// -gravity made perpendicular to it, else (no usable gravity) global y, or z for travel along
/// y. 2D: the in-plane normal whatever `up` and gravity say.
TrackFrame trackFrame(int dim, const Eigen::Vector3d& travel, const Eigen::Vector3d& gravity,
                      const Eigen::Vector3d& up = Eigen::Vector3d::Zero());

/// Kinetic-energy shares of one mode (sum 1).
struct ModeShares {
  double axial = 0, transverse = 0, lateral = 0, torsion = 0;
  ModeKind dominant() const;
};

/// Shares of every column of m.phi.
std::vector<ModeShares> modeShares(const FeModel& body, const Modes& m, const TrackFrame& frame);

/// Kind of every mode: Rigid for the first m.rigid, ZeroEnergy for the next m.zero_energy,
/// else the dominant share.
std::vector<ModeKind> modeKinds(const FeModel& body, const Modes& m, const TrackFrame& frame);
/// The same from the shares modeShares(body, m, frame) already gave.
std::vector<ModeKind> modeKinds(const Modes& m, const std::vector<ModeShares>& shares);

/// Modes chosen by kind: the rigid and zero-energy modes, then the lowest `count` flexible modes
/// whose kind is among `kinds`, picked from the lowest min(n, 3 count + 6) modes of the body
/// (the +6 leaves room for the rigid-body modes of a free 3D body), the search doubled while
/// too few are found, up to min(n, max(3 count + 6, 400)) modes. Cost: one eigen-solve per
/// widening, once (precompute).
/// @throws std::invalid_argument naming structure.modes.kind if fewer than `count` are found.
Modes lowestModesOfKinds(const FeModel& body, int count, const std::vector<ModeKind>& kinds,
                         const TrackFrame& frame);

}  // namespace flextrack
