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
  /// True when K holds, for every element of `elements`, that element's own stiffness (a
  /// positive semidefinite matrix whose null space is the element's rigid-body motions) and
  /// possibly more: then K u = 0 only if every element moves rigidly under u, and the
  /// mechanism test of the structure's modes measures the elements' deformation
  /// (docs/theory.md, "Mechanisms and round-off"). Set by the generators (makeBeam, the
  /// trusses, the deck); false for matrices read from files, whose elements only name rails.
  bool element_stiffness = false;
  std::string name;                           ///< for messages ("structure", "vehicle", a file)
  /// Optional, n x 3: column j is the work-equivalent load of a unit uniform acceleration along
  /// axis j, i.e. (M of the model BEFORE supports were removed) times the rigid translation,
  /// restricted to the free DOFs. It keeps the consistent-mass coupling to fixed DOFs that M
  /// alone has lost. Filled by the generators and by readFeModel (M as read) or
  /// readGravityLoad (a load file), kept by applySupports/addNodalMass; when empty gravityLoad
  /// uses M. Code that edits M directly (not through addNodalMass) must update or clear it.
  /// Not used per step.
  Eigen::MatrixX3d rigid_load;
  /// The rows of the stiffness at the DOFs applySupports fixed, before it removed them: row i
  /// belongs to the fixed DOF support_dofs[i] = {node, component}, its columns are the free
  /// DOFs (numDofs()). K_full[fixed, :] u = the support's reaction + the load at that DOF: the
  /// reactions and section forces of section_forces.hpp. support_rigid_load: the same rows of
  /// rigid_load (empty when rigid_load is). Empty for a model whose matrices came constrained
  /// (no applySupports). Kept by every later applySupports; not used per step.
  Eigen::SparseMatrix<double> support_K;
  std::vector<std::array<int, 2>> support_dofs;
  Eigen::MatrixX3d support_rigid_load;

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
/// `direction` is normalized here; in 2D it and `start` must have z = 0.
/// Supports:
///  - PinnedPinned (simply supported): node 0 fixes all translations, the last node fixes the
///    transverse ones only (a roller: axial motion free, no axial restraint force); in 3D
///    node 0 also fixes the rotation about the beam axis (torsion), else the beam would spin
///    freely. Supports are global DOFs, so the beam must be parallel to a coordinate axis
///    (for a beam along x: 2D fixes Ux, Uy at node 0 and Uy at the last node; 3D adds Uz at
///    both ends and Rx at node 0).
///  - ClampedClamped: every DOF of both end nodes. ClampedFree: every DOF of node 0.
///  - FreeFree: nothing (3 rigid-body modes in 2D, 6 in 3D).
/// Stiffness: Euler-Bernoulli frame element (axial EA, bending EIz in the local x-y plane with
/// v' = theta_z, EIy in the local x-z plane with w' = -theta_y, torsion GJ). Local frame:
/// x along the axis, y = (r cross x) / |r cross x|, z = x cross y, with the reference vector r = global z
/// (global y when the axis is within 0.1 rad of z): for an axis in the global x-y plane the
/// local z is the global z, so Iz is the in-plane bending inertia as in 2D.
/// Consistent mass: the standard Hermite/linear matrices with m = massPerLength(); torsional
/// inertia per length m * (Iy + Iz) / A (= rho J_polar without added mass). No rotary inertia.
/// Lumped mass: HRZ lumping of the consistent diagonal (every DOF gets a positive mass: m l/2
/// per translation, m l^3/78 per bending rotation, the torsional inertia l/2 per node). It is
/// diagonal for members parallel to coordinate axes; for a skewed 3D member the nodal 3x3
/// rotational block is the rotated diagonal (block-diagonal, positive definite).
/// @throws std::invalid_argument on non-positive length, elements < 1, bad section data
///   (E, A, Iz, rho > 0; in 3D also Iy, J, G > 0; added mass >= 0), a zero or (2D) out-of-plane
///   direction, or PinnedPinned with a direction not parallel to a coordinate axis.
FeModel makeBeam(int dim, double length, int elements, const BeamSection& section,
                 MassKind mass, BeamEnds ends,
                 const Eigen::Vector3d& start = Eigen::Vector3d::Zero(),
                 const Eigen::Vector3d& direction = Eigen::Vector3d::UnitX());

/// Remove the fixed DOFs of `supports` from a model (renumbers `dof` keeping the order of the
/// remaining DOFs, shrinks M, K, D and the rows of rigid_load; appends the fixed DOFs' rows of K
/// and rigid_load to support_K, support_dofs, support_rigid_load). Components a node lacks or
/// that are already fixed are ignored.
/// @throws std::invalid_argument if a support names a node that does not exist.
void applySupports(FeModel& model, const std::vector<Support>& supports);

/// Planar truss/frame of `bays` equal bays along x: two chords (bottom y = 0, top y = depth),
/// verticals and one diagonal per bay. The chords are Beam elements (rails may run on them);
/// verticals and diagonals are Beam elements too when `web_as_beams`, else Bars (pinned joints,
/// their rotations carried by the chords). Node numbering: bottom chord 0..bays, top chord
/// bays+1..2*bays+1. Diagonals alternate: bay i runs from bottom node i to top node i+1 for
/// even i, from top node i to bottom node i+1 for odd i. Element order (rails are chains of
/// consecutive chord elements): bottom chord bay i is element i, top chord bay i is element
/// bays+i, vertical i is 2*bays+i (i = 0..bays), diagonal of bay i is 3*bays+1+i.
/// No supports (free-free); apply them with applySupports.
/// @throws std::invalid_argument on bays < 1, non-positive bay_length or depth, or bad section
///   data (chord: as makeBeam in 2D; web: E, A, rho > 0, plus Iz > 0 when web_as_beams).
FeModel makePlanarTruss(int bays, double bay_length, double depth, const BeamSection& chord,
                        const BeamSection& web, MassKind mass, bool web_as_beams = false);

/// Spatial box truss of `bays` bays along x, square cross-section of side `width`: four
/// longerons (Beam elements, rails run on them), battens and face diagonals. Node numbering:
/// longeron j (0..3: (y,z) = (0,0), (w,0), (w,w), (0,w)) node i is j*(bays+1)+i. Free-free.
/// All web members are Bars: at every station i four battens (longeron j to j+1 mod 4) and one
/// cross-section diagonal (longeron 0 to 2: without it the pin-jointed square frames would
/// rack, a mechanism); in bay i, one diagonal per face j (between longerons j and j+1 mod 4),
/// from (j, i) to (j+1, i+1) for even i, from (j+1, i) to (j, i+1) for odd i.
/// Element order: longeron j bay i is element j*bays+i; batten (i, j) is 4*bays+4*i+j;
/// cross-section diagonal i is 8*bays+4+i; face diagonal (bay i, face j) is 9*bays+5+4*i+j.
/// DOFs: Ux, Uy, Uz, Ry, Rz per node (dof(k, Rx) = -1). The bar webs carry no rotation, so a
/// longeron's twist Rx would meet only its own torsion: each longeron could spin about its
/// axis (a mechanism) and the twists are decoupled from all other DOFs in K and M; they are
/// removed. Lost with them: only the longerons' polar inertia about their own axes.
/// @throws std::invalid_argument on bays < 1, non-positive bay_length or width, or bad section
///   data (longeron: as makeBeam in 3D; web: E, A, rho > 0).
FeModel makeBoxTruss(int bays, double bay_length, double width, const BeamSection& longeron,
                     const BeamSection& web, MassKind mass);

/// Space-frame deck of `bays` bays along x (a multi-cell box girder of 3D frame members, for
/// large-model benchmarks): at every station a grid of ny x nz nodes, (y, z) = (j cell, k
/// depth), j = 0..ny-1, k = 0..nz-1. Node (i, j, k) is i ny nz + k ny + j (station-major, so
/// the bandwidth is one station). All members are Beam elements (every node has its six DOFs
/// and no mechanism exists): first the longitudinal lines ((j, k) line bay i is element
/// (k ny + j) bays + i: a rail runs on the line elements (k ny + j) bays .. + bays - 1), then
/// at every station the transverse members (y neighbours at every level, verticals between
/// levels), then in every bay one diagonal per cell face of the top and bottom planes and of
/// the two side walls (alternating with the bay parity). Free-free.
/// @throws std::invalid_argument on bays < 1, ny < 2, nz < 1, non-positive lengths, or bad
///   section data (as makeBeam in 3D).
FeModel makeSpaceFrameDeck(int bays, double bay_length, int ny, double cell, int nz, double depth,
                           const BeamSection& member, MassKind mass);

/// A point mass with translational DOFs only (dim of them): the common vehicle, n_2i = 0.
/// DOF k = component k (Ux, Uy[, Uz]); M = mass I, K = 0 (no entries), no elements.
/// @throws std::invalid_argument on dim not 2 or 3, a non-positive or non-finite mass, or a
///   non-finite position (z != 0 in 2D).
FeModel makePointMass(int dim, double mass, const Eigen::Vector3d& position);

/// A set of unconnected point masses (wheel loads of a rigid vehicle whose mass is lumped at
/// its wheels), node k at positions.row(k) with masses(k). K = 0.
/// DOFs node-major: node k component c is k*dim + c.
/// @throws std::invalid_argument as makePointMass, or on masses.size() != positions.rows()
///   or no mass at all.
FeModel makeWheelSet(int dim, const Eigen::VectorXd& masses, const Eigen::MatrixX3d& positions);

/// Add a concentrated mass (to each translational DOF) and rotary inertia (to each rotational
/// DOF) at a node; DOFs the node lacks or that are fixed receive nothing. Keeps rigid_load.
/// @throws std::invalid_argument on a node out of range or a negative or non-finite value.
void addNodalMass(FeModel& model, int node, double mass, double rotary_inertia = 0);

/// Index lists of the translational DOFs (Ux, Uy[, Uz]) of the given nodes, in node order.
/// @throws std::invalid_argument if a node lacks one of them (fixed or absent).
std::vector<int> translationalDofs(const FeModel& model, const std::vector<int>& nodes);

/// Dense gravity (or any uniform acceleration) load vector F = M * (g on every translational
/// DOF). Rotational DOFs get the M coupling terms of a consistent mass matrix. When
/// model.rigid_load is filled, F = rigid_load * g: this is M of the unsupported model times the
/// rigid translation, so the consistent-mass share of DOFs next to supports is kept (the
/// work-equivalent load of a uniform weight; e.g. exact nodal deflections of a Hermite beam).
/// @throws std::invalid_argument on non-finite g, or g.z() != 0 for a planar model.
Eigen::VectorXd gravityLoad(const FeModel& model, const Eigen::Vector3d& g);

}  // namespace flextrack
