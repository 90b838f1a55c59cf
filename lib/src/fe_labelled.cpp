// Assembly of models keyed by an FE code's labels (fe_labelled.hpp).

#include "fe_labelled.hpp"

#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_map>

#include "flextrack/errors.hpp"
#include "flextrack/matrix_market.hpp"

#include "text_detail.hpp"

namespace flextrack::detail {

namespace {

std::string line(int l) { return "line " + std::to_string(l); }

std::string dofName(const DofLabel& d) { return std::to_string(d.node) + " " + componentName(d.component); }

struct Seen {
  double value;
  int line;
  bool row_le_col;  // which triangle (row index <= column index)
  bool mirrored = false;
};

// One matrix over the DOF numbering `index`, with the storage rules of LabelledMatrix.
Eigen::SparseMatrix<double> assemble(const LabelledMatrix& A, const std::map<DofLabel, int>& index) {
  const int n = static_cast<int>(index.size());
  double scale = 0;
  for (const LabelledEntry& e : A.entries) scale = std::max(scale, std::abs(e.value));
  // The two triangles of a symmetric matrix written by one program hold the same numbers;
  // a difference beyond round-off of the printed digits (1e-10 of the largest entry, as
  // readFeModel's symmetry check) is an asymmetric matrix.
  const double tol = 1e-10 * scale;
  std::unordered_map<long long, Seen> seen;
  seen.reserve(A.entries.size());
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(2 * A.entries.size());
  for (const LabelledEntry& e : A.entries) {
    const int i = index.at(e.row), j = index.at(e.col);
    const int lo = std::min(i, j), hi = std::max(i, j);
    const long long key = static_cast<long long>(lo) * n + hi;
    auto [it, fresh] = seen.try_emplace(key, Seen{e.value, e.line, i <= j});
    if (!fresh) {
      Seen& s = it->second;
      if (i == j || s.row_le_col == (i <= j) || s.mirrored)
        throw InputError(A.file, line(e.line),
                         A.name + ": entry (" + dofName(e.row) + ", " + dofName(e.col) + ") = " + num(e.value) +
                             " is given again (first on line " + std::to_string(s.line) +
                             "); expected each entry once per triangle");
      if (std::abs(e.value - s.value) > tol)
        throw InputError(A.file, line(e.line),
                         A.name + " is not symmetric: entry (" + dofName(e.row) + ", " + dofName(e.col) +
                             ") = " + num(e.value) + " but its mirror on line " + std::to_string(s.line) + " is " +
                             num(s.value) + "; expected equal values (|difference| <= 1e-10 max|A| = " + num(tol) +
                             ")");
      s.mirrored = true;
      continue;
    }
    t.emplace_back(i, j, e.value);
    if (i != j) t.emplace_back(j, i, e.value);
  }
  if (A.storage == LabelledMatrix::Storage::Square) {
    for (const LabelledEntry& e : A.entries) {
      const int i = index.at(e.row), j = index.at(e.col);
      if (i == j) continue;
      const Seen& s = seen.at(static_cast<long long>(std::min(i, j)) * n + std::max(i, j));
      if (!s.mirrored)
        throw InputError(A.file, line(s.line),
                         A.name + " is stored square but entry (" + dofName(e.row) + ", " + dofName(e.col) +
                             ") = " + num(e.value) + " has no mirror (" + dofName(e.col) + ", " + dofName(e.row) +
                             "); expected a symmetric matrix");
    }
  }
  Eigen::SparseMatrix<double> S(n, n);
  S.setFromTriplets(t.begin(), t.end());
  S.makeCompressed();
  return S;
}

}  // namespace

const char* componentName(int c) {
  static const char* const names[6] = {"Ux", "Uy", "Uz", "Rx", "Ry", "Rz"};
  return c >= 0 && c < 6 ? names[c] : "?";
}

int LabelledModel::nodeIndex(long long label) const {
  const auto it = std::lower_bound(node_labels.begin(), node_labels.end(), label);
  return it != node_labels.end() && *it == label ? static_cast<int>(it - node_labels.begin()) : -1;
}

LabelledModel assembleLabelled(int dim, const LabelledMatrix& K, const LabelledMatrix& M, const NodeTable& nodes,
                               const std::string& nodes_source) {
  // The DOFs: every (node, component) either matrix names, ascending.
  std::map<DofLabel, int> index;
  for (const LabelledMatrix* A : {&K, &M})
    for (const LabelledEntry& e : A->entries)
      for (const DofLabel& d : {e.row, e.col}) {
        if (index.count(d)) continue;
        if (!nodes.count(d.node))
          throw InputError(A->file, line(e.line),
                           A->name + " names node " + std::to_string(d.node) + ", which has no coordinates in " +
                               nodes_source + "; expected every node of the matrices defined there");
        if (dim == 2 && d.component != Ux && d.component != Uy && d.component != Rz)
          throw InputError(A->file, line(e.line),
                           A->name + " has DOF " + dofName(d) +
                               "; a planar model (structure.dim 2) has only Ux, Uy and Rz (components 1, 2, 6)");
        index.emplace(d, 0);
      }
  if (index.empty()) throw InputError(K.file, "", K.name + " has no entries; expected a stiffness matrix");
  LabelledModel lm;
  FeModel& m = lm.model;
  m.dim = dim;
  for (const auto& [d, i] : index)
    if (lm.node_labels.empty() || lm.node_labels.back() != d.node) lm.node_labels.push_back(d.node);
  const int nn = static_cast<int>(lm.node_labels.size());
  m.nodes.setZero(nn, 3);
  m.dof.setConstant(nn, 6, -1);
  for (int k = 0; k < nn; ++k) {
    const NodeCoordinates& c = nodes.at(lm.node_labels[k]);
    if (dim == 2 && c.x.z() != 0)
      throw InputError(c.file, line(c.line),
                       "node " + std::to_string(lm.node_labels[k]) + " has z = " + num(c.x.z()) +
                           "; a planar model (structure.dim 2) lies in the x-y plane (z = 0)");
    m.nodes.row(k) = c.x.transpose();
  }
  int next = 0;
  for (auto& [d, i] : index) {
    i = next++;
    m.dof(lm.nodeIndex(d.node), d.component) = i;
  }
  m.K = assemble(K, index);
  m.M = assemble(M, index);
  // A DOF without mass (a lumped mass matrix without rotary inertia, NASTRAN's default
  // COUPMASS) makes M singular; name it before the factorisation's pivot does (by index).
  for (const auto& [d, i] : index)
    if (!(m.M.coeff(i, i) > 0))
      throw InputError(M.file, "",
                       M.name + " has M(" + dofName(d) + ", " + dofName(d) + ") = " + num(m.M.coeff(i, i)) +
                           ": a DOF without mass; M must be positive definite (export a consistent mass, "
                           "e.g. NASTRAN PARAM,COUPMASS,1, or give rotations rotary inertia)");
  checkFeMatrices(m, M.file, K.file);
  return lm;
}

void failAtLine(const std::string& file, int line, const std::string& message) {
  throw InputError(file, line > 0 ? "line " + std::to_string(line) : "", message);
}

void setLabelledGravity(LabelledModel& lm, const std::vector<LabelledEntry>& load, const std::string& file) {
  FeModel& m = lm.model;
  Eigen::MatrixX3d F = Eigen::MatrixX3d::Zero(m.numDofs(), 3);
  std::vector<int> first_line(static_cast<std::size_t>(m.numDofs()) * 3, 0);
  for (const LabelledEntry& e : load) {
    const int j = static_cast<int>(e.col.node) - 1;
    if (j < 0 || j >= m.dim)
      throw InputError(file, line(e.line),
                       "gravity load column " + std::to_string(e.col.node) + ": expected 1.." +
                           std::to_string(m.dim) + " (the loads of a unit acceleration along x, y" +
                           (m.dim == 3 ? ", z" : "") + ")");
    const int k = lm.nodeIndex(e.row.node);
    const int d = k < 0 ? -1 : m.dof(k, e.row.component);
    if (d < 0)
      throw InputError(file, line(e.line),
                       "gravity load on " + dofName(e.row) + " = " + num(e.value) +
                           ", which is not a DOF of the stiffness and mass matrices");
    int& seen = first_line[static_cast<std::size_t>(d) * 3 + j];
    if (seen)
      throw InputError(file, line(e.line),
                       "gravity load on " + dofName(e.row) + " in column " + std::to_string(j + 1) +
                           " is given again (first on line " + std::to_string(seen) + ")");
    seen = e.line;
    F(d, j) = e.value;
  }
  m.rigid_load = F;
}

}  // namespace flextrack::detail
