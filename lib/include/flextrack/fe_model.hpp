#pragma once
/// @file
/// Finite-element body data (the input side of the method): nodes, a DOF map, sparse M, K, D,
/// and the line elements that rails are made of. Built by the generators below or read from
/// Matrix Market files (matrix_market.hpp). Everything is in SI units, absolute nodal
/// displacements in one inertial frame (paper, Sec. II).

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace flextrack {

/// Nodal DOF components, in the order of the DOF-map columns.
enum Component : int { Ux = 0, Uy = 1, Uz = 2, Rx = 3, Ry = 4, Rz = 5 };

/// Kind of a line element. Rails must be made of Beam elements: a Bar (axial only) carries no
/// rotations, so G_s and G_ss are not usable on it (paper, after Eq. 37).
enum class ElementKind { Beam, Bar };

/// A two-node line element of a body, by node index.
struct Element {
  int a = 0;  ///< first node
  int b = 0;  ///< second node
  ElementKind kind = ElementKind::Beam;
};

/// Finite-element model of one body over its free (unconstrained) DOFs.
/// Invariant: M, K (and D if present) are n x n with n = numDofs(); every non-negative entry of
/// `dof` is a distinct index in [0, n).
struct FeModel {
  int dim = 2;               ///< 2: planar (x-y; components Ux, Uy, Rz), 3: spatial
  Eigen::MatrixX3d nodes;    ///< reference coordinates [m], one row per node (z = 0 in 2D)
  /// dof(node, component) = index of that DOF in M, K, or -1 if the node has no such DOF or it
  /// is fixed by a support.
  Eigen::Matrix<int, Eigen::Dynamic, 6> dof;
  Eigen::SparseMatrix<double> M;              ///< mass [kg, kg m^2]
  Eigen::SparseMatrix<double> K;              ///< stiffness [N/m, N m/rad]
  std::optional<Eigen::SparseMatrix<double>> D;  ///< viscous damping, if given explicitly
  std::vector<Element> elements;              ///< line elements (rails, probes along members)
  std::string name;                           ///< for messages ("structure", "vehicle", a file)

  int numNodes() const { return static_cast<int>(nodes.rows()); }
  int numDofs() const { return static_cast<int>(M.rows()); }
};

/// Cross-section and material of a uniform Euler-Bernoulli beam/frame member.
struct BeamSection {
  double E = 0;        ///< Young's modulus [Pa]
  double A = 0;        ///< area [m^2]
  double Iz = 0;       ///< second moment for bending in the x-y plane [m^4]
  double Iy = 0;       ///< second moment for bending out of plane (3D) [m^4]
  double J = 0;        ///< torsion constant (3D) [m^4]
  double G = 0;        ///< shear modulus (3D) [Pa]
  double rho = 0;      ///< density [kg/m^3]
  double added_mass_per_length = 0;  ///< non-structural mass [kg/m]
  double massPerLength() const { return rho * A + added_mass_per_length; }
};

enum class MassKind { Consistent, Lumped };

/// Fixed DOFs of one node.
struct Support {
  int node = 0;
  std::array<bool, 6> fixed{};  ///< indexed by Component
};

/// Standard end conditions of a straight beam.
enum class BeamEnds { PinnedPinned, ClampedClamped, ClampedFree, FreeFree };

/// A straight uniform beam from `start` along `direction` (unit, any direction in 3D, in the
/// x-y plane in 2D) of `length`, split into `elements` equal beam elements; nodes 0..elements.
/// Planar (dim 2): DOFs Ux, Uy, Rz per node. Spatial (dim 3): 6 DOFs per node.
/// Pinned ends fix translations (and, in 3D, the torsion Rx at the first node); clamped ends fix all.
/// Lumped mass: HRZ lumping with rotary inertia (every DOF gets a positive mass).
/// @throws std::invalid_argument on non-positive length, elements < 1, or bad section data.
FeModel makeBeam(int dim, double length, int elements, const BeamSection& section,
                 MassKind mass, BeamEnds ends,
                 const Eigen::Vector3d& start = Eigen::Vector3d::Zero(),
                 const Eigen::Vector3d& direction = Eigen::Vector3d::UnitX());

/// Remove the fixed DOFs of `supports` from a model (renumbers `dof`, shrinks M, K, D).
/// @throws std::invalid_argument if a support names a node that does not exist.
void applySupports(FeModel& model, const std::vector<Support>& supports);

/// Planar truss/frame of `bays` equal bays along x: two chords (bottom y = 0, top y = depth),
/// verticals and one diagonal per bay. The chords are Beam elements (rails may run on them);
/// verticals and diagonals are Beam elements too when `web_as_beams`, else Bars (pinned joints,
/// their rotations carried by the chords). Node numbering: bottom chord 0..bays, top chord
/// bays+1..2*bays+1. No supports (free-free); apply them with applySupports.
FeModel makePlanarTruss(int bays, double bay_length, double depth, const BeamSection& chord,
                        const BeamSection& web, MassKind mass, bool web_as_beams = false);

/// Spatial box truss of `bays` bays along x, square cross-section of side `width`: four
/// longerons (Beam elements, rails run on them), battens and face diagonals. Node numbering:
/// longeron j (0..3: (y,z) = (0,0), (w,0), (w,w), (0,w)) node i is j*(bays+1)+i. Free-free.
FeModel makeBoxTruss(int bays, double bay_length, double width, const BeamSection& longeron,
                     const BeamSection& web, MassKind mass);

/// A point mass with translational DOFs only (dim of them): the common vehicle, n_2i = 0.
FeModel makePointMass(int dim, double mass, const Eigen::Vector3d& position);

/// A set of unconnected point masses (wheel loads of a rigid vehicle whose mass is lumped at
/// its wheels), node k at positions.row(k) with masses(k). K = 0.
FeModel makeWheelSet(int dim, const Eigen::VectorXd& masses, const Eigen::MatrixX3d& positions);

/// Add a concentrated mass (translations) and rotary inertia (rotations) at a node.
void addNodalMass(FeModel& model, int node, double mass, double rotary_inertia = 0);

/// Index lists of the translational DOFs (Ux, Uy[, Uz]) of the given nodes, in node order.
/// @throws std::invalid_argument if a node lacks one of them (fixed or absent).
std::vector<int> translationalDofs(const FeModel& model, const std::vector<int>& nodes);

/// Dense gravity (or any uniform acceleration) load vector F = M * (g on every translational
/// DOF). Rotational DOFs get the M coupling terms of a consistent mass matrix.
Eigen::VectorXd gravityLoad(const FeModel& model, const Eigen::Vector3d& g);

}  // namespace flextrack
