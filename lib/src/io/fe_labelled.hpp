#pragma once
// Models from FE codes (NASTRAN DMIG punch, Abaqus matrix output, ANSYS HBMAT): matrices keyed by the FE
// code's own labels (node label, component), node coordinates by label, assembled into an
// FeModel whose nodes are the labelled nodes in ascending label order and whose DOFs are in
// ascending (node label, component) order. Internal to the library.
//
// The readers (read_dmig.cpp, read_abaqus_mtx.cpp, read_ansys_hbmat.cpp) turn their files into LabelledMatrix and
// NodeTable; assembleLabelled does what is common: the DOF numbering, the symmetric storage
// rules, the node look-up, the dim-2 check, and then the checks and the consistent gravity
// load of readFeModel (checkFeMatrices, matrix_market.hpp).

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <map>
#include <string>
#include <vector>

#include "flextrack/fe/fe_model.hpp"

namespace flextrack::detail {

/// One DOF as an FE code names it: node label and component 0..5 (Ux, Uy, Uz, Rx, Ry, Rz).
struct DofLabel {
  long long node = 0;
  int component = 0;
  bool operator<(const DofLabel& o) const { return node != o.node ? node < o.node : component < o.component; }
  bool operator==(const DofLabel& o) const { return node == o.node && component == o.component; }
};

struct LabelledEntry {
  DofLabel row, col;
  double value = 0;
  int line = 0;  // line of the file the value is on, for messages
};

/// A symmetric matrix as written by an FE code.
struct LabelledMatrix {
  std::string file;  // for messages
  std::string name;  // "KAAX", "stiffness", ...
  /// Triangle: one triangle, upper or lower or a mix; an entry given in both triangles must
  /// have the same value. Square: every off-diagonal entry in both triangles, equal.
  enum class Storage { Triangle, Square } storage = Storage::Triangle;
  std::vector<LabelledEntry> entries;
};

struct NodeCoordinates {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  std::string file;
  int line = 0;
  /// The directions of the node's DOFs in the matrices and loads (columns: components 1-3 and
  /// 4-6 along them, in basic coordinates) when `frame` is not 0 (NASTRAN GRID CD).
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  long long frame = 0;
};
using NodeTable = std::map<long long, NodeCoordinates>;

/// An FeModel read from labelled files, with the labels of its nodes (node k has label
/// node_labels[k], ascending).
struct LabelledModel {
  FeModel model;
  std::vector<long long> node_labels;
  /// When a node has a local frame: the DOFs as the files label them (along the frames) and
  /// u_file = to_file u (file DOFs x model DOFs); both empty otherwise.
  std::map<DofLabel, int> file_dofs;
  Eigen::SparseMatrix<double> to_file;
  /// The index of `label`, or -1.
  int nodeIndex(long long label) const;
};

/// Symmetric M, K from labelled entries. Every node named by K or M must be in `nodes` (else
/// an InputError at the first entry naming it: "no coordinates", naming `nodes_source`, the
/// files the coordinates were read from). dim 2: only Ux, Uy, Rz and z = 0. The same entry
/// given twice in one triangle, or different values in the two triangles, or (Square) an
/// off-diagonal entry without its mirror, is an InputError naming the file, the line and the
/// values. A node with a local frame (NodeCoordinates::frame) has its entries along its axes:
/// the model's DOFs are basic, K = T^T K_file T (u_file = T u per node). The translations
/// (and the rotations) a node has in the files must span as many basic axes (all three, or,
/// when components are missing, the present axes lie in a plane or along a line of basic axes,
/// as r, theta of a cylindrical frame about basic z do); else an InputError naming the node
/// and its frame. Then checkFeMatrices (positive definiteness, rigid_load = M r).
LabelledModel assembleLabelled(int dim, const LabelledMatrix& K, const LabelledMatrix& M, const NodeTable& nodes,
                               const std::string& nodes_source);

/// Unit-acceleration loads keyed by labels: column j of the n x dim result (x, y[, z]) from
/// the entries whose col.node is j + 1; a row not a DOF of the model is an InputError naming
/// the file and line; rows of nodes with a local frame are along its axes (rotated to basic).
/// Replaces model.rigid_load.
void setLabelledGravity(LabelledModel& lm, const std::vector<LabelledEntry>& load, const std::string& file);

/// Component names Ux..Rz.
const char* componentName(int c);

/// Throws InputError(file, "line N", message) (no location for line <= 0): the FE readers'
/// error for a fault at a line of their file.
[[noreturn]] void failAtLine(const std::string& file, int line, const std::string& message);

/// NASTRAN DMIG punch (read_dmig.cpp): the symmetric DMIG matrices `k_name`, `m_name` (IFO 6
/// or 1, real) from `punch`, node coordinates from the GRID cards of `grid_files` (the bulk
/// data file; the punch file's own GRID cards count too), and, when `load_name` is not empty,
/// the DMIG `load_name` (IFO 9 or 2, columns 1..dim: the loads of a unit acceleration along x,
/// y[, z]) as the gravity load.
LabelledModel readNastranDmig(const std::string& punch, const std::vector<std::string>& grid_files,
                              const std::string& k_name, const std::string& m_name, const std::string& load_name,
                              int dim);

/// Abaqus *MATRIX GENERATE output in the MATRIX INPUT format (read_abaqus_mtx.cpp): the
/// stiffness and mass files, node coordinates from the *NODE blocks of `input` (the .inp file).
LabelledModel readAbaqusMatrices(const std::string& stiffness, const std::string& mass, const std::string& input,
                                 int dim);

/// ANSYS HBMAT output (read_ansys_hbmat.cpp): the stiffness and mass in Harwell-Boeing format
/// (RSA), each with its HBMAT mapping file (equation -> node, DOF label; the same file for both
/// when k_mapping == m_mapping, else the two must agree), node coordinates from the NBLOCK blocks
/// or N commands of `input` (read_ansys_nodes.cpp). With rhs_axis 0..dim-1, the stiffness
/// file's right-hand side (RHSTYP F, NRHS 1: HBMAT's Rhs = YES, the load vector of the .full
/// file) is the load of a gravity `rhs_gravity` [m/s^2, not 0] along that axis: column rhs_axis
/// of rigid_load becomes F / rhs_gravity (the other columns stay M r); a file without one is an
/// InputError.
LabelledModel readAnsysHbmat(const std::string& stiffness, const std::string& mass, const std::string& k_mapping,
                             const std::string& m_mapping, const std::string& input, int dim, int rhs_axis = -1,
                             double rhs_gravity = 0);

/// The mapping file HBMAT writes with `matrix` (Fname.Ext): Fname.mapping.
std::string hbmatMappingPath(const std::string& matrix);

}  // namespace flextrack::detail
