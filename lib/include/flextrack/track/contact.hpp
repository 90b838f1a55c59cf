#pragma once
/// @file
/// Rails and moving-contact kinematics (paper, Sec. IV, Eqs. 63-78): the interpolation that
/// gives a wheel's displacement from the nodal DOFs of the rail element under it,
///   q_2b = G(s) q_1b + p(s),                                            Eq. (63)
/// with linear axial and cubic Hermite bending shape functions (Eqs. 73-75).
///
/// Frame-free form used here (equivalent to Eqs. 68-72 for any element frame C^gamma): for a
/// straight element of length l along the unit vector e, at xi in [0, 1],
///   u(xi) = N1 P|| u_a + N2 P|| u_b + H1 P_|_ u_a + H3 P_|_ u_b + l H2 (r_a x e) + l H4 (r_b x e)
/// with P|| = e e^T, P_|_ = I - e e^T, N = (1-xi, xi), H = Eqs. (74)-(75). The slope of the
/// transverse displacement is r x e, which is (0, r_z, -r_y) for e = x: the plus sign for y
/// and the MINUS sign for z (docs/theory.md, "Corrections to the paper": the printed Eq. 71 is wrong there).

#include <Eigen/Core>
#include <array>
#include <vector>

#include "flextrack/fe/fe_model.hpp"
#include "flextrack/track/side.hpp"

namespace flextrack {

/// A rail: an ordered chain of consecutive Beam elements of body 1, all collinear (rectilinear
/// track, paper Sec. IV-A), with rigid approach and exit track before and after it.
struct Rail {
  std::vector<int> elements;   ///< indices into FeModel::elements, in travel order
  double approach_length = 0;  ///< rigid track before the first node [m]
  double exit_length = 0;      ///< rigid track after the last node [m]
  /// Contact offset: the running line of the rail relative to the beam axis
  /// of its elements [m], global components, perpendicular to the rail (a rail on the upper
  /// face of a chord, or beside it). A wheel touches the point axis + offset, which the
  /// rail's rotation theta moves by theta x offset: G gains -[offset]x Theta(s), Theta the
  /// interpolated rotation (docs/theory.md, "Contact offset"). Zero: the wheels run on the
  /// beam axis (the paper's rails) and nothing of the offset is computed.
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  /// For tests only: leave the offset's share out of G_s (offset_slope = false) or G_ss
  /// (offset_curvature = false). That kinematics is inconsistent (G_s is then not dG/ds), which
  /// the energy balance must detect. true in every real model.
  bool offset_slope = true;
  bool offset_curvature = true;
};

/// A contact node of body 2 on a rail. Its position along the rail at s = 0 is taken from the
/// vehicle's node coordinates (the node must lie on the rail line: the beam axis moved by the
/// rail's offset).
struct Wheel {
  int node = 0;  ///< node index in the vehicle FeModel
  int rail = 0;  ///< index into the rail list
  /// Which global translations (x, y, z) of the node the contact constrains, Eq. (63). All by
  /// default. A component left free is not a contact coordinate: it stays in the vehicle's
  /// internal set of the boundary-retained reduction (Eqs. 23-25), so no contact force acts
  /// along it, e.g. a wheel that rolls freely along the rail (docs/theory.md, "Wheels that
  /// roll"). A free component must be along or across the travel direction, every wheel must
  /// constrain something, and at least one wheel must be constrained along the travel (the
  /// driven wheel: s(t) is prescribed through it).
  std::array<bool, 3> constrained{true, true, true};
  /// true if every translation of a `dim`-dimensional model is constrained (the default).
  bool allConstrained(int dim) const {
    for (int c = 0; c < dim; ++c)
      if (!constrained[c]) return false;
    return true;
  }
};

/// Where a rail coordinate sigma falls.
enum class TrackZone { Approach, Structure, Exit, Beyond };

/// Interpolation of one wheel at one s: the up-to-12 body-1 DOFs it touches and the dim x 12
/// blocks of G, G_s, G_ss (columns = [u_a(3), r_a(3), u_b(3), r_b(3)]; rows = dim translations).
struct WheelStencil {
  TrackZone zone = TrackZone::Approach;
  int element = -1;                  ///< rail element index (position in Rail::elements), or -1
  double xi = 0;                     ///< local coordinate in [0, 1]
  std::array<int, 12> dof{};         ///< body-1 DOF index per column, -1 if absent or fixed
  Eigen::Matrix<double, 3, 12> N;    ///< G rows  [-]
  Eigen::Matrix<double, 3, 12> N_s;  ///< dG/ds   [1/m]
  Eigen::Matrix<double, 3, 12> N_ss; ///< d2G/ds2 [1/m^2]
};

/// Contact kinematics of all wheels on their rails. Built once (the rail tables), then
/// evaluated per step with no allocation.
class ContactKinematics {
 public:
  /// @throws std::invalid_argument naming the rail/wheel if a rail is empty, not connected,
  ///   not in order, not collinear, made of Bar elements, if rails are not parallel (the
  ///   vehicle translates rigidly along one direction), if a wheel node is off its rail, or
  ///   (naming vehicle.wheels[k].constrain) if a wheel constrains nothing, leaves free a
  ///   component oblique to the travel, or no wheel is constrained along the travel; or
  ///   if a rail's offset is not finite, has a component along the rail or (planar) out of the
  ///   plane, or sits on a rail none of whose nodes has a free rotational DOF.
  ContactKinematics(const FeModel& structure, const FeModel& vehicle, std::vector<Rail> rails,
                    std::vector<Wheel> wheels);

  int dim() const { return dim_; }
  int numWheels() const { return static_cast<int>(wheels_.size()); }
  /// Number of contact coordinates n_c = dim * wheels (translational compatibility, paper
  /// Sec. IV-B): the layout of every n_c-sized vector (wheel-major, dim per wheel). A wheel
  /// component that is not constrained (Wheel::constrained) keeps its slot: its rows of G are
  /// filled but the vehicle blocks give it no mass, stiffness or force (ReducedModel).
  int numContactDofs() const { return dim_ * numWheels(); }
  /// Contact coordinate k * dim + c is constrained (Wheel::constrained of wheel k, axis c).
  bool constrainedDof(int i) const { return wheels_[i / dim_].constrained[i % dim_]; }
  /// Every component of every wheel is constrained (the paper's contact: no wheel rolls).
  bool allConstrained() const { return all_constrained_; }
  /// Unit direction of travel e (all rails are parallel to it).
  const Eigen::Vector3d& direction() const { return direction_; }
  /// Rail coordinate of wheel k at vehicle position s: sigma = s + offset_k.
  double sigma(int wheel, double s) const { return s + offset_[wheel]; }
  double offset(int wheel) const { return offset_[wheel]; }
  const std::vector<Wheel>& wheels() const { return wheels_; }
  const std::vector<Rail>& rails() const { return rails_; }
  /// Rail stations (node positions along the rail, from 0 at its first node) [m].
  const std::vector<double>& stations(int rail) const { return stations_[rail]; }
  /// Body-1 node indices of a rail, in order (size = elements + 1).
  const std::vector<int>& railNodes(int rail) const { return rail_nodes_[rail]; }
  /// true if the rail has a contact offset (Rail::offset non-zero).
  bool hasOffset(int rail) const { return has_offset_[rail] != 0; }

  /// Fill the stencil of wheel k at s. At an element boundary the element being entered is
  /// used: `side` kAhead takes the element ahead of the boundary, kBehind the one behind (paper,
  /// end of Sec. IV: one-sided limits; track/side.hpp). @throws std::out_of_range if the wheel is beyond all track.
  void stencil(int wheel, double s, Side side, WheelStencil& out) const;

  /// Zone of a wheel at s without filling a stencil.
  TrackZone zone(int wheel, double s) const;

  /// Values of s in (s_lo, s_hi] at which some wheel crosses a rail station (enters, leaves
  /// or changes element), sorted. Used for the one-sided limits and the velocity jump.
  std::vector<double> switchPoints(double s_lo, double s_hi) const;

  /// Interpolation of a rail point at sigma (a probe), same layout as a wheel stencil.
  void railPointStencil(int rail, double sigma, Side side, WheelStencil& out) const;

  /// The stencil of the point xi in [0, 1] of element `element` (its index along the rail), with
  /// EVERY column of N filled, those of fixed DOFs too (dof = -1 there, and where absent): the
  /// share of a point load that goes straight into a support (section_forces.hpp).
  void elementStencil(int rail, int element, double xi, WheelStencil& out) const;

 private:
  void fill(int rail, double sigma, Side side, WheelStencil& out) const;
  void fillElement(int rail, int element, double xi, WheelStencil& out) const;  // N, N_s, N_ss, dof

  int dim_ = 2;
  std::vector<Rail> rails_;
  std::vector<Wheel> wheels_;
  std::vector<double> offset_;
  std::vector<std::vector<double>> stations_;
  std::vector<std::vector<int>> rail_nodes_;
  std::vector<Eigen::Matrix<int, Eigen::Dynamic, 6>> rail_dof_;  // DOF map rows of rail nodes
  std::vector<Eigen::Vector3d> origin_;
  Eigen::Vector3d direction_ = Eigen::Vector3d::UnitX();
  Eigen::Matrix3d cross_e_;  // [e]x, so that r x e = -[e]x r
  bool all_constrained_ = true;
  void checkConstraints() const;
  std::vector<char> has_offset_;              // per rail: Rail::offset != 0
  std::vector<Eigen::Matrix3d> offset_cross_; // per rail: -[offset]x, theta x c = -[c]x theta
  void addOffset(int r, double l, double xi, WheelStencil& out) const;  // contact_offset.cpp
};

}  // namespace flextrack
