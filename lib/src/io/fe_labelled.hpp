#pragma once
// Models from FE codes (NASTRAN DMIG punch, Abaqus matrix output, ANSYS HBMAT): matrices keyed by the FE
// code's own labels (node label, component), node coordinates by label, assembled into an
// FeModel whose nodes are the labelled nodes in ascending label order and whose DOFs are in
// ascending (node label, component) order. Internal to the library.
//
// The readers (fe_codes.hpp: read_dmig.cpp, read_abaqus_mtx.cpp, read_ansys_hbmat.cpp) turn
// their files into LabelledMatrix and NodeTable; assembleLabelled does what is common: the DOF numbering, the symmetric storage
// rules, the node look-up, the dim-2 check, and then the checks and the consistent gravity
// load of readFeModel (checkFeMatrices, matrix_market.hpp).

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <map>
#include <string>
#include <vector>

#include "flextrack/fe/fe_model.hpp"
#include "flextrack/io/fe_codes.hpp"

namespace flextrack::detail {

// DofLabel and LabelledModel, and the readers, are public (fe_codes.hpp); the library's
// code names them in this namespace too.
using flextrack::DofLabel;
using flextrack::LabelledModel;
using flextrack::readNastranDmig;
using flextrack::readAbaqusMatrices;
using flextrack::readAnsysHbmat;
using flextrack::hbmatMappingPath;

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

}  // namespace flextrack::detail
