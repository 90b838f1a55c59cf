#pragma once
// Private to the library: element matrices of line elements and the assembler shared by the
// beam and truss generators (fe_model.cpp, fe_truss.cpp). Not installed.

#include "flextrack/fe/fe_model.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>
#include <vector>

namespace flextrack::detail {

/// Rows: the local x (along the axis), y, z unit vectors in global components.
/// Reference vector global z, or global y when the axis is within 0.1 rad of z (fe_model.hpp).
Eigen::Matrix3d localFrame(const Eigen::Vector3d& axis_unit);

/// Checks a section's data for use in `dim`; `what` names it in the message.
/// Bars (`bar` true) need only E, A, rho (and added mass >= 0).
/// @throws std::invalid_argument naming the member, the field, the value and the requirement.
void checkSection(const BeamSection& section, int dim, bool bar, const std::string& what);

/// Global stiffness and mass of a frame element from xa to xb: 6 x 6 in 2D (Ux, Uy, Rz per
/// node), 12 x 12 in 3D (Ux..Rz per node).
void beamElement(int dim, const Eigen::Vector3d& xa, const Eigen::Vector3d& xb,
                 const BeamSection& section, MassKind mass, Eigen::MatrixXd& Ke,
                 Eigen::MatrixXd& Me);

/// Global stiffness and mass of a bar (axial only) from xa to xb: 2*dim square, the
/// translations of both nodes. Consistent mass m l/6 [2 1; 1 2] per direction, lumped m l/2.
void barElement(int dim, const Eigen::Vector3d& xa, const Eigen::Vector3d& xb,
                const BeamSection& section, MassKind mass, Eigen::MatrixXd& Ke,
                Eigen::MatrixXd& Me);

/// Assembles line elements on a node set where every node carries all the DOFs of `dim`
/// (3 per node in 2D: Ux, Uy, Rz; 6 in 3D), numbered node-major in component order.
class Assembler {
 public:
  Assembler(int dim, const Eigen::MatrixX3d& nodes);
  void addBeam(int a, int b, const BeamSection& section, MassKind mass);
  void addBar(int a, int b, const BeamSection& section, MassKind mass);
  /// The free-free model (fills rigid_load = M * unit translations).
  FeModel finish(const std::string& name) const;

 private:
  void scatter(const Eigen::MatrixXd& Ke, const Eigen::MatrixXd& Me, const std::vector<int>& idx);
  int dofsPerNode() const { return dim_ == 2 ? 3 : 6; }
  int dim_;
  Eigen::MatrixX3d nodes_;
  std::vector<Eigen::Triplet<double>> k_, m_;
  std::vector<Element> elements_;
};

/// The components of a node in a model of `dim`, in DOF order.
const std::vector<Component>& componentsOf(int dim);

}  // namespace flextrack::detail
