#pragma once
/// @file
/// Section forces of the structure (bending moment, shear force, support reactions) by the
/// mode-acceleration method (docs/theory.md, "Section forces: the mode-acceleration method").
///
/// Each section force is a linear functional of the structure's displacement u plus the statics
/// of the loads next to it:
///   Q = g^T u - w_L^T f_eq + w(p)^T F,
/// g from the stiffness alone (rows of the free stiffness K and of the supports' rows
/// FeModel::support_K: no element data, so imported models work as beams do). A cut across the
/// structure at the point X normal to the rail direction e leaves the nodes L with
/// (r - X).e <= 0 on its left; the force the right part exerts on the left one is minus the
/// resultant of everything acting on the left part, and by the equilibrium of every node
///   sum_{i in L} w_i . (K_full u)_i = sum_{i in L} w_i . (f_eq,i + R_i)
/// for a rigid field w: the translation d gives the shear force V = sum F . d, the rotation about
/// a = e x d through X (negated) the bending moment M = -sum ((r - X) x F + m) . a (sagging
/// positive: M = E I v'' for a beam along e, v along d). The elements inside L pass their loads
/// on as statically equivalent nodal loads; the elements the cut crosses do not, so the point
/// loads on them (the wheels) are taken from their nodal shares back to their true points. A
/// reaction is a support's row: R = K_full[r, :] u - f_r.
///
/// Mode-acceleration: u = K^-1 f(t) - sum_j phi_j (eta_j'' + (D1 eta')_j) / lambda_j over the
/// kept flexible modes, so that with z = K^-1 g (one sparse solve per section, at the build) and
/// c_j = g^T phi_j / lambda_j,
///   Q(t) = z^T f(t) - c^T (eta_1'' + D1 eta_1') + local statics,
/// where f(t) is the wheels' contact forces on the rail DOFs (the contact's shape functions), the
/// self weight and the nodal loads (z^T f precomputed for the last two): per sample, O(wheels +
/// m1) per section, nothing in proportion to the FE model's size.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "flextrack/algorithm/recover.hpp"
#include "flextrack/algorithm/static_response.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/algorithm/evaluate.hpp"

namespace flextrack {

/// One section force of the structure.
struct Section {
  enum class Kind { BendingMoment, ShearForce, Reaction };
  Kind kind = Kind::BendingMoment;
  /// BendingMoment, ShearForce: a point of the cut [m] (a rail point or a structure node); the
  /// cut is the plane through it normal to the rail direction. Its nodes on the plane are on
  /// the left (the cut is just ahead of them).
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  /// BendingMoment, ShearForce: the direction d of the shear force, and of the bending plane
  /// (rail direction, d): Ux, Uy or Uz. Reaction: the fixed component (Ux .. Rz).
  int component = Uy;
  int node = -1;  ///< Reaction: the supported structure node
};

/// Bending moment [N m] (or shear force [N]) at a rail point sigma [m] of rail `rail`: the
/// point on the rail's beam axis. @throws std::invalid_argument for a bad rail or sigma.
Section railSection(const ReducedModel& model, Section::Kind kind, int rail, double sigma, int component);
/// The same from the contact kinematics and the structure alone (before a model is built).
Section railSection(const ContactKinematics& contact, const FeModel& structure, Section::Kind kind, int rail,
                    double sigma, int component);

/// The rigid weights w of a section (the file comment) and its stiffness functional g.
class SectionWeights {
 public:
  /// @param e the rail direction (unit). @throws std::invalid_argument naming `name` when the
  ///   structure has no support rows, a reaction's DOF is not fixed by a support, or a shear
  ///   direction is along the rail.
  SectionWeights(const FeModel& structure, const Section& s, const Eigen::Vector3d& e, const std::string& name);
  /// w of the DOF (node, component): the rigid field on the left part, 0 on the right; a
  /// reaction's: 1 at its DOF.
  double operator()(int node, int component) const;
  /// w(p) . F of a point force F at p, if p is on the left (0 for a reaction).
  double atPoint(const Eigen::Vector3d& p, const Eigen::Vector3d& F) const;
  /// The point r is on the left of the cut (the cut's own plane included).
  bool left(const Eigen::Vector3d& r) const;
  /// g = K w_free + support_K^T w_fixed (n1), entries below 1e-12 of its largest set to zero.
  /// h = 0: the nodes on the left count wholly (the statics, exact for the loads). h > 0: each
  /// node counts by the share of its tributary length h on the left of the cut,
  /// clamp(1/2 - (r - X).e / h, 0, 1): the inertia of the left part (the dynamic part of mode
  /// acceleration) with the mass next to the cut split as the continuum splits it.
  Eigen::VectorXd functional(double h = 0.0) const;
  /// The membership of a node in the left part (h as in functional()); 1 for a reaction.
  double share(int node, double h) const;
  /// The rigid field at the DOF (node, component), wherever the node is.
  double rigid(int node, int component) const;
  /// The support row (FeModel::support_dofs) of a reaction, else -1.
  int supportRow() const { return support_row_; }

 private:
  const FeModel& fe_;
  Section s_;
  Eigen::Vector3d e_, d_ = Eigen::Vector3d::Zero(), a_ = Eigen::Vector3d::Zero();
  double tol_;
  int support_row_ = -1;
};

class SectionForces;

/// The static influence line of one section force under the vehicle's wheel weights.
struct SectionStatics {
  double self_weight = 0;  ///< under the structure's self weight (0 without it) [N, N m]
  double envelope = 0;     ///< of largest magnitude over every vehicle position s, signed
  double envelope_s = 0;   ///< where [m]
};

/// SectionStatics of section i: the influence line is a cubic in s between the positions
/// where a wheel crosses a rail station or the cut, so its extremes are exact (not sampled).
/// @param weights the static weight of each wheel [N] along gravity (Scene::wheel_weights).
SectionStatics sectionStatics(SectionForces& forces, int i, const std::vector<double>& weights);

/// DAF of a section-force column: max |Q(t) - Q_self| / |static envelope| over the run (the
/// column's extremes), 0 if the envelope is 0. phi'_dyn = DAF - 1 (EN 1991-2 6.4.6.5).
double sectionAmplification(double column_max, double column_min, const SectionStatics& st);

/// The section forces of a list of sections: the invariants built once, evaluate() per sample.
class SectionForces {
 public:
  /// @param stiffness the model's StaticStiffness when one is shared, else nullptr (own one).
  /// @throws std::invalid_argument (naming `names[i]`, or "section i" when names is shorter)
  ///   when the structure has no stiffness to solve with (modal input, a free structure), no
  ///   support rows (its matrices came constrained), a reaction at a DOF no support fixes, a
  ///   shear or bending direction along the rail, or when the kept modes' rows at the section
  ///   were pruned (ModelSpec::prune_phi1).
  SectionForces(const ReducedModel& model, std::vector<Section> sections, const std::vector<std::string>& names = {},
                std::shared_ptr<const StaticStiffness> stiffness = nullptr);

  int size() const { return static_cast<int>(sec_.size()); }
  const ReducedModel& model() const { return model_; }
  const std::vector<Section>& sections() const { return sections_; }

  /// out(i) = section force i by mode acceleration at a state of the run: ws evaluated at it
  /// (its wheel stencils), rec the recovered contact forces, eta' and eta'' (m1 + m2), t [s]
  /// for the nodal loads' time functions. No allocation.
  void evaluate(const Workspace& ws, const Recovered& rec, const Eigen::VectorXd& eta_dot,
                const Eigen::VectorXd& eta_ddot, double t, Eigen::Ref<Eigen::VectorXd> out);
  /// out(i) = the plain modal sum g^T phi_1 eta_1 plus the same local statics: what the kept
  /// modes give without the quasi-static correction (for comparisons). No allocation.
  void evaluateModal(const Workspace& ws, const Recovered& rec, const Eigen::VectorXd& eta,
                     Eigen::Ref<Eigen::VectorXd> out);

  /// Static section force i under the wheel forces F_k = weights[k] * gravity direction with the
  /// vehicle at s (wheels off the structure carry nothing to it): the influence line.
  double staticVehicleAt(int i, const std::vector<double>& weights, double s);
  /// Static section force i under the structure's self weight (0 without it) [N, N m].
  double staticSelfWeight(int i) const { return sec_[i].q_self; }
  /// The s at which section i's influence line may kink or jump besides the rail stations:
  /// where a wheel crosses the cut.
  std::vector<double> cutCrossings(int i) const;

 private:
  struct PerSection {
    Eigen::VectorXd z_b;      ///< z = K^-1 g at the rail DOFs (rows of phi1b)
    Eigen::VectorXd c, cD;    ///< g^T phi_j / lambda_j, D1^T c (m1)
    Eigen::VectorXd b;        ///< g^T phi_j (m1): the plain modal sum
    double q_self = 0;        ///< z^T F_self (- the support's own share for a reaction)
    Eigen::VectorXd q_loads;  ///< z^T f_j per structure nodal load (- its value at a reaction's DOF)
    /// Per rail, per element: the 12 weights of the nodal shares taken back (w_L, or the
    /// reaction's unit) where the element needs the local statics, and whether it does.
    std::vector<std::vector<Eigen::Matrix<double, 12, 1>>> w_el;
    std::vector<std::vector<char>> local;
    std::unique_ptr<SectionWeights> weights;
  };
  /// z^T N^T F: the wheel's share of the quasi-static part (st: the run's stencil of wheel k).
  double wheelQuasiStatic(const PerSection& p, const WheelStencil& st, const Eigen::Vector3d& F) const;
  /// The local statics of wheel k's force F: its nodal shares on the element taken back (a
  /// reaction: the share straight into the support), its true point put in.
  double wheelLocal(const PerSection& p, const Section& s, int k, const WheelStencil& st, const Eigen::Vector3d& F);
  Eigen::Vector3d wheelForce(const Recovered& rec, int k) const;
  double loadsAt(const PerSection& p, double t) const;
  void build(PerSection& p, const Section& s, const std::string& name, const StaticStiffness& K);
  const ReducedModel& model_;
  std::vector<Section> sections_;
  std::vector<PerSection> sec_;
  Eigen::Vector3d e_;     ///< rail direction
  WheelStencil full_, tmp_;  ///< scratch: a stencil with every column; one of staticVehicleAt
  std::vector<std::function<double(double)>> shapes_;  ///< of the structure nodal loads
  std::shared_ptr<const StaticStiffness> stiffness_;
};

}  // namespace flextrack
