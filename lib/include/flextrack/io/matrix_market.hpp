#pragma once
/// @file
/// Matrix Market files (https://math.nist.gov/MatrixMarket/formats.html) and FE models read
/// from them: M, K (and D) as Matrix Market files plus a JSON mesh naming the DOFs.

#include "flextrack/fe/fe_model.hpp"

#include <Eigen/SparseCore>
#include <string>

namespace flextrack {

/// Read a real matrix from a Matrix Market file.
/// Accepted: header "%%MatrixMarket matrix coordinate|array real|integer|double general|symmetric"
/// (keywords case-insensitive), '%' comment lines and blank lines before the size line.
/// Coordinate: "rows cols nnz" then nnz lines "i j value" (1-based; a symmetric file stores the
/// lower triangle i >= j, mirrored here). Array: "rows cols" then the values column by column
/// (symmetric: the lower triangle column by column). Integer fields must hold integers.
/// @throws InputError (errors.hpp) naming the file, the line, the value found and what was
///   expected: unreadable file, wrong header, bad size line (or a dimension above 1e8), fewer
///   or more entries than announced, indices out of range or above the diagonal of a
///   symmetric file, duplicate entries, non-numeric, NaN or infinite values, extra tokens on a
///   line.
Eigen::SparseMatrix<double> readMatrixMarket(const std::string& path);

/// Write `matrix` as "coordinate real general" with 17 significant digits (exact round trip);
/// explicit zeros of the sparse storage are not written.
/// @throws std::invalid_argument on non-finite entries; std::runtime_error if the file cannot
///   be written.
void writeMatrixMarket(const std::string& path, const Eigen::SparseMatrix<double>& matrix);

/// Read an FE model: M, K (and D when damping_path is not empty) from Matrix Market files and
/// the mesh from JSON:
///   {"dim": 2|3, "nodes": [[x, y, z], ...], "dofs": [[node, "Ux"|"Uy"|"Uz"|"Rx"|"Ry"|"Rz",
///    index], ...], "elements": [[a, b, "beam"|"bar"], ...], "name": "..." (optional)}
/// (2D: only Ux, Uy, Rz; nodes may be [x, y] with z = 0; "elements" may be omitted).
/// Checks, each error naming the file, the entry or JSON path, the value and what was expected:
/// M and K (and D) square and of size n = number of "dofs" entries; DOF indices in [0, n) and
/// unique, (node, component) pairs unique, nodes named by dofs and elements exist; all values
/// finite; M, K, D symmetric (max |A - A^T| <= 1e-10 max |A|); M positive definite (its sparse
/// Cholesky, sparse_cholesky.hpp, succeeds: all pivots > 0); K (and D) positive semidefinite,
/// checked as: the Cholesky of K + sigma M succeeds with sigma = 1e-8 max_i K_ii / M_ii. By Sylvester's law of
/// inertia a negative pivot means K has a generalized eigenvalue (w.r.t. M) below -sigma;
/// rigid-body (zero) eigenvalues, exact or with round-off far below sigma, pass.
/// rigid_load is M r (r: the unit rigid translations) with M as read, so that supports applied
/// afterwards (applySupports) keep the coupling of the free DOFs to the fixed ones in the
/// gravity load. This is the consistent load only if the files hold the UNCONSTRAINED model:
/// from a matrix exported already constrained the coupling M_fs is gone and cannot be rebuilt;
/// give the load with readGravityLoad instead.
/// factorise_stiffness = false leaves out the Cholesky of K + sigma M (K's diagonal is still
/// checked), for a caller whose eigen-solve factorises K anyway and refuses a K that is not
/// positive semidefinite (lowestModes, modal.hpp; its test is stricter: K_ff with the rigid
/// modes held must be positive definite, else K + delta M with delta far below sigma): the scene
/// reader for a structure, which saves one factorisation of a large model (docs/benchmarks.md).
/// @throws InputError as described; std::runtime_error from readMatrixMarket.
FeModel readFeModel(const std::string& mass_path, const std::string& stiffness_path,
                    const std::string& mesh_path, const std::string& damping_path = "",
                    bool factorise_stiffness = true);

/// The checks readFeModel makes on a model's matrices, for readers of other formats (NASTRAN
/// DMIG, Abaqus matrix output): M, K (and D) square of one size, symmetric, M positive
/// definite, K (and D) positive semidefinite, each error naming the file given for that matrix;
/// then rigid_load = M r (the unit rigid translations over the model's Ux, Uy, Uz DOFs) with M
/// as it is, the consistent gravity load when M is the unconstrained matrix (see readFeModel).
/// @throws InputError as readFeModel.
/// factorise_stiffness as readFeModel's.
void checkFeMatrices(FeModel& model, const std::string& mass_path, const std::string& stiffness_path,
                     const std::string& damping_path = "", bool factorise_stiffness = true);

/// Only the mesh of readFeModel's format (nodes, DOF map, elements; the same checks and
/// messages), no matrices: M and K are n x n with no entries. For models given by their modes
/// (scene_modal.hpp). @throws InputError naming the file and the JSON path.
FeModel readMesh(const std::string& mesh_path);
/// readMesh into an existing model (its dim, name, nodes, dof, elements are replaced).
void readMeshInto(FeModel& model, const std::string& mesh_path);

/// Replace model.rigid_load by unit-acceleration loads read from a Matrix Market file (array
/// or coordinate, real): n rows (one per DOF of `model`, in its index order: the rows of M and
/// K) and dim columns; column j is the load vector of a uniform acceleration of +1 m/s^2
/// along axis j (x, y[, z]) [N per m/s^2], e.g. the load vectors an FE program writes for
/// gravity load cases of unit magnitude along each axis (NASTRAN GRAV, Abaqus *DLOAD GRAV),
/// exported with the same constraints as M and K. gravityLoad then gives rigid_load * g.
/// Call it before applySupports (which keeps the rows of the free DOFs).
/// @throws InputError naming the file: a size other than n x dim (the value found and the
///   size expected); from readMatrixMarket: an unreadable file, non-finite values, ...
void readGravityLoad(FeModel& model, const std::string& path);

/// Write a model in the format readFeModel reads (M, K, D if present, and the JSON mesh).
/// @throws std::runtime_error if a file cannot be written; std::invalid_argument if D is present
///   and damping_path is empty.
void writeFeModel(const FeModel& model, const std::string& mass_path,
                  const std::string& stiffness_path, const std::string& mesh_path,
                  const std::string& damping_path = "");

}  // namespace flextrack
