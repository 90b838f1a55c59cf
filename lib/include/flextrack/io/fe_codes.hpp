#pragma once
/// @file
/// FE models exported by FE codes: NASTRAN DMIG punch files, Abaqus *MATRIX GENERATE output
/// and ANSYS HBMAT (Harwell-Boeing) files, each with the node coordinates of the code's input
/// deck. The model's nodes are the labelled nodes in ascending label order, its DOFs in
/// ascending (node label, component) order, in the basic coordinate system.

#include "flextrack/fe/fe_model.hpp"

#include <Eigen/SparseCore>
#include <map>
#include <string>
#include <vector>

namespace flextrack {

/// One DOF as an FE code names it: node label and component 0..5 (Ux, Uy, Uz, Rx, Ry, Rz).
struct DofLabel {
  long long node = 0;
  int component = 0;
  bool operator<(const DofLabel& o) const { return node != o.node ? node < o.node : component < o.component; }
  bool operator==(const DofLabel& o) const { return node == o.node && component == o.component; }
};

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

/// NASTRAN DMIG punch (read_dmig.cpp): the symmetric DMIG matrices `k_name`, `m_name` (IFO 6
/// or 1, real) from `punch`, node coordinates from the GRID cards of `grid_files` (the bulk
/// data file; the punch file's own GRID cards count too), and, when `load_name` is not empty,
/// the DMIG `load_name` (IFO 9 or 2, columns 1..dim: the loads of a unit acceleration along x,
/// y[, z]) as the gravity load.
/// @param dim 2 (planar: only Ux, Uy, Rz and z = 0) or 3.
/// @throws InputError naming the file, the line and the value for every fault of the files.
LabelledModel readNastranDmig(const std::string& punch, const std::vector<std::string>& grid_files,
                              const std::string& k_name, const std::string& m_name, const std::string& load_name,
                              int dim);

/// Abaqus *MATRIX GENERATE output in the MATRIX INPUT format (read_abaqus_mtx.cpp): the
/// stiffness and mass files, node coordinates from the *NODE blocks of `input` (the .inp file).
/// @throws InputError naming the file, the line and the value for every fault of the files.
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
/// @throws InputError naming the file, the line and the value for every fault of the files.
LabelledModel readAnsysHbmat(const std::string& stiffness, const std::string& mass, const std::string& k_mapping,
                             const std::string& m_mapping, const std::string& input, int dim, int rhs_axis = -1,
                             double rhs_gravity = 0);

/// The mapping file HBMAT writes with `matrix` (Fname.Ext): Fname.mapping.
std::string hbmatMappingPath(const std::string& matrix);

}  // namespace flextrack
