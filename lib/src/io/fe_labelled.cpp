// Assembly of models keyed by an FE code's labels (fe_labelled.hpp).

#include "io/fe_labelled.hpp"

#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_map>

#include "flextrack/common/errors.hpp"
#include "flextrack/io/matrix_market.hpp"

#include "common/text_detail.hpp"

namespace flextrack::detail {

namespace {

std::string line(int l) { return "line " + std::to_string(l); }

std::string dofName(const DofLabel& d) { return std::to_string(d.node) + " " + componentName(d.component); }

// The matrix index of each DOF label, by hash (a 1e6-DOF deck has 1e7 entries to look up).
class DofLookup {
 public:
  explicit DofLookup(const std::map<DofLabel, int>& index) {
    map_.reserve(index.size());
    for (const auto& [d, i] : index) map_.emplace(key(d), i);
  }
  int operator()(const DofLabel& d) const { return map_.at(key(d)); }

 private:
  static long long key(const DofLabel& d) { return d.node * 8 + d.component; }
  std::unordered_map<long long, int> map_;
};

// One matrix over the DOF numbering `index`, with the storage rules of LabelledMatrix. The
// entries are grouped by their (lower, upper) index pair by a sort (not a hash map of every
// entry: memory); in each group, in file order, the second entry must be the mirror of the
// first (other triangle, same value) and there is no third; the error reported is that of the
// earliest offending entry in the file, as a pass in file order would find it.
Eigen::SparseMatrix<double> assemble(const LabelledMatrix& A, const std::map<DofLabel, int>& index) {
  const int n = static_cast<int>(index.size());
  double scale = 0;
  for (const LabelledEntry& e : A.entries) scale = std::max(scale, std::abs(e.value));
  // The two triangles of a symmetric matrix written by one program hold the same numbers;
  // a difference beyond round-off of the printed digits (1e-10 of the largest entry, as
  // readFeModel's symmetry check) is an asymmetric matrix.
  const double tol = 1e-10 * scale;
  const DofLookup at(index);
  const std::size_t ne = A.entries.size();
  std::vector<int> ii(ne), jj(ne);
  std::vector<std::pair<long long, std::size_t>> keys(ne);
  for (std::size_t k = 0; k < ne; ++k) {
    const LabelledEntry& e = A.entries[k];
    ii[k] = at(e.row);
    jj[k] = at(e.col);
    keys[k] = {static_cast<long long>(std::min(ii[k], jj[k])) * n + std::max(ii[k], jj[k]), k};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(2 * ne);
  constexpr std::size_t none = static_cast<std::size_t>(-1);
  std::size_t bad = none, bad_ref = 0, unmirrored = none;
  bool bad_again = false;
  for (std::size_t g = 0; g < ne;) {
    std::size_t h = g + 1;
    while (h < ne && keys[h].first == keys[g].first) ++h;
    const std::size_t f = keys[g].second;
    const int i = ii[f], j = jj[f];
    t.emplace_back(i, j, A.entries[f].value);
    if (i != j) t.emplace_back(j, i, A.entries[f].value);
    if (h - g >= 2) {
      const std::size_t s = keys[g + 1].second;
      std::size_t off = none;
      bool again = false;
      if (i == j || (ii[s] <= jj[s]) == (i <= j)) off = s, again = true;
      else if (std::abs(A.entries[s].value - A.entries[f].value) > tol) off = s;
      else if (h - g >= 3) off = keys[g + 2].second, again = true;
      if (off != none && (bad == none || off < bad)) bad = off, bad_ref = f, bad_again = again;
    } else if (i != j && (unmirrored == none || f < unmirrored)) {
      unmirrored = f;
    }
    g = h;
  }
  if (bad != none) {
    const LabelledEntry& e = A.entries[bad];
    const LabelledEntry& first = A.entries[bad_ref];
    if (bad_again)
      throw InputError(A.file, line(e.line),
                       A.name + ": entry (" + dofName(e.row) + ", " + dofName(e.col) + ") = " + num(e.value) +
                           " is given again (first on line " + std::to_string(first.line) +
                           "); expected each entry once per triangle");
    throw InputError(A.file, line(e.line),
                     A.name + " is not symmetric: entry (" + dofName(e.row) + ", " + dofName(e.col) + ") = " +
                         num(e.value) + " but its mirror on line " + std::to_string(first.line) + " is " +
                         num(first.value) + "; expected equal values (|difference| <= 1e-10 max|A| = " + num(tol) +
                         ")");
  }
  if (A.storage == LabelledMatrix::Storage::Square && unmirrored != none) {
    const LabelledEntry& e = A.entries[unmirrored];
    throw InputError(A.file, line(e.line),
                     A.name + " is stored square but entry (" + dofName(e.row) + ", " + dofName(e.col) + ") = " +
                         num(e.value) + " has no mirror (" + dofName(e.col) + ", " + dofName(e.row) +
                         "); expected a symmetric matrix");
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

}  // namespace flextrack::detail

namespace flextrack {

int LabelledModel::nodeIndex(long long label) const {
  const auto it = std::lower_bound(node_labels.begin(), node_labels.end(), label);
  return it != node_labels.end() && *it == label ? static_cast<int>(it - node_labels.begin()) : -1;
}

}  // namespace flextrack

namespace flextrack::detail {

namespace {

// One file DOF of a node with a local frame: its share of a basic DOF, u_file += value u_basic.
struct FrameTerm {
  DofLabel file, basic;
  double value;
};

// The basic DOFs of node `label` (its file DOFs `present`, a bit per component) and, for a
// node with a local frame, the terms of u_file = T u_basic. An axis entry below 1e-12 is
// round-off of the frame's construction (a cylindrical frame about basic z has exact zeros, a
// computed one 1e-16): such an axis lies along the other basic axes; dropping the entry changes
// K by 1e-12 of itself, below the digits any FE code prints.
std::vector<int> basicComponents(long long label, unsigned present, const NodeCoordinates& c, int dim,
                                 std::vector<FrameTerm>& terms) {
  std::vector<int> out;
  for (int t = 0; t < 6; t += 3) {
    std::vector<int> P;
    for (int i = t; i < t + 3; ++i)
      if (present >> i & 1u) P.push_back(i);
    if (P.empty()) continue;
    if (c.frame == 0) {
      out.insert(out.end(), P.begin(), P.end());
      continue;
    }
    std::vector<int> Q;
    for (int q = 0; q < 3; ++q)
      for (int i : P)
        if (std::abs(c.axes(q, i - t)) > 1e-12) {
          Q.push_back(q);
          break;
        }
    std::string comps, axes;
    for (int i : P) {
      comps += std::string(comps.empty() ? "" : ", ") + std::to_string(i + 1);
      // (+ 0.0: no "-0" in the message)
      axes += std::string(axes.empty() ? "" : ", ") + "(" + num(c.axes(0, i - t) + 0.0, 6) + ", " +
              num(c.axes(1, i - t) + 0.0, 6) + ", " + num(c.axes(2, i - t) + 0.0, 6) + ")";
    }
    if (Q.size() != P.size())
      failAtLine(c.file, c.line,
                 "node " + std::to_string(label) + " has its DOFs in coordinate system " + std::to_string(c.frame) +
                     " and the matrices hold only its " + (t == 0 ? "translations" : "rotations") + " " + comps +
                     ", along " + axes + " (basic): they do not span basic axes, so the rotation to the basic "
                     "system would need the missing components; export all three (no single-DOF constraint "
                     "along a local axis: put the supports in the scene) or use CD = 0 for this node");
    for (int q : Q) {
      if (dim == 2 && t + q != Ux && t + q != Uy && t + q != Rz)
        failAtLine(c.file, c.line,
                   "node " + std::to_string(label) + ": its " + (t == 0 ? "translations " : "rotations ") + comps +
                       " along the axes " + axes + " of coordinate system " + std::to_string(c.frame) +
                       " leave the x-y plane; a planar model (structure.dim 2) needs the system's z axis along basic z");
      out.push_back(t + q);
      for (int i : P) terms.push_back({{label, i}, {label, t + q}, c.axes(q, i - t)});
    }
  }
  return out;
}

// The DOFs of the files: every (node, component) either matrix names, ascending (sorted
// and made unique, then checked once each; on a fault, the first entry naming it). The
// indices are 0 here and numbered by the caller.
std::map<DofLabel, int> fileDofs(int dim, const LabelledMatrix& K, const LabelledMatrix& M, const NodeTable& nodes,
                                 const std::string& nodes_source) {
  std::vector<DofLabel> all;
  all.reserve(2 * (K.entries.size() + M.entries.size()));
  for (const LabelledMatrix* A : {&K, &M})
    for (const LabelledEntry& e : A->entries) all.push_back(e.row), all.push_back(e.col);
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  auto faulty = [&](const DofLabel& d) {
    const auto n = nodes.find(d.node);
    return n == nodes.end() ||
           (dim == 2 && n->second.frame == 0 && d.component != Ux && d.component != Uy && d.component != Rz);
  };
  if (std::any_of(all.begin(), all.end(), faulty))
    for (const LabelledMatrix* A : {&K, &M})
      for (const LabelledEntry& e : A->entries)
        for (const DofLabel& d : {e.row, e.col}) {
          if (!faulty(d)) continue;
          if (!nodes.count(d.node))
            throw InputError(A->file, line(e.line),
                             A->name + " names node " + std::to_string(d.node) + ", which has no coordinates in " +
                                 nodes_source + "; expected every node of the matrices defined there");
          throw InputError(A->file, line(e.line),
                           A->name + " has DOF " + dofName(d) +
                               "; a planar model (structure.dim 2) has only Ux, Uy and Rz (components 1, 2, 6)");
        }
  std::map<DofLabel, int> file_index;
  for (const DofLabel& d : all) file_index.emplace_hint(file_index.end(), d, 0);
  if (file_index.empty()) throw InputError(K.file, "", K.name + " has no entries; expected a stiffness matrix");
  return file_index;
}

// The model's DOFs, in the basic system (the same as the files' unless a node has a frame),
// with index 0; `terms` receives the frame terms of u_file = T u_basic.
std::map<DofLabel, int> basicDofs(const std::map<DofLabel, int>& file_index, const NodeTable& nodes, int dim,
                                  std::vector<FrameTerm>& terms) {
  std::map<DofLabel, int> index;
  for (auto it = file_index.begin(); it != file_index.end();) {
    const long long label = it->first.node;
    unsigned present = 0;
    for (; it != file_index.end() && it->first.node == label; ++it) present |= 1u << it->first.component;
    for (int c : basicComponents(label, present, nodes.at(label), dim, terms)) index.emplace(DofLabel{label, c}, 0);
  }
  return index;
}

// The model's nodes (the labels of `index`, ascending, with their coordinates) and its DOF
// table; numbers `index` 0..n-1 in (label, component) order.
void placeNodes(LabelledModel& lm, std::map<DofLabel, int>& index, const NodeTable& nodes, int dim) {
  FeModel& m = lm.model;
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
}

// u_file = T u: per node, its frame's axes (identity for the nodes without one); then
// K = T^T K_file T, M the same, made exactly symmetric (the two triangles of the product
// differ by the order of the sums: round-off).
void rotateToBasic(LabelledModel& lm, std::map<DofLabel, int>& file_index, const std::map<DofLabel, int>& index,
                   const std::vector<FrameTerm>& terms, const NodeTable& nodes) {
  FeModel& m = lm.model;
  std::vector<Eigen::Triplet<double>> t;
  for (const FrameTerm& f : terms) t.emplace_back(file_index.at(f.file), index.at(f.basic), f.value);
  for (const auto& [d, i] : file_index)
    if (nodes.at(d.node).frame == 0) t.emplace_back(i, index.at(d), 1.0);
  lm.to_file.resize(static_cast<Eigen::Index>(file_index.size()), static_cast<Eigen::Index>(index.size()));
  lm.to_file.setFromTriplets(t.begin(), t.end());
  for (Eigen::SparseMatrix<double>* A : {&m.K, &m.M}) {
    const Eigen::SparseMatrix<double> B = lm.to_file.transpose() * (*A) * lm.to_file;
    *A = 0.5 * (B + Eigen::SparseMatrix<double>(B.transpose()));
    A->prune([](Eigen::Index, Eigen::Index, double v) { return v != 0; });
    A->makeCompressed();
  }
  lm.file_dofs = std::move(file_index);
}

// A DOF without mass (a lumped mass matrix without rotary inertia, NASTRAN's default
// COUPMASS) makes M singular; name it before the factorisation's pivot does (by index).
void requireMassOnEveryDof(const FeModel& m, const std::map<DofLabel, int>& index, const LabelledMatrix& M,
                           const NodeTable& nodes) {
  for (const auto& [d, i] : index)
    if (!(m.M.coeff(i, i) > 0))
      throw InputError(M.file, "",
                       M.name + " has M(" + dofName(d) + ", " + dofName(d) + ") = " + num(m.M.coeff(i, i)) +
                           (nodes.at(d.node).frame ? " (rotated to the basic system)" : "") +
                           ": a DOF without mass; M must be positive definite (export a consistent mass, "
                           "e.g. NASTRAN PARAM,COUPMASS,1, or give rotations rotary inertia)");
}

}  // namespace

LabelledModel assembleLabelled(int dim, const LabelledMatrix& K, const LabelledMatrix& M, const NodeTable& nodes,
                               const std::string& nodes_source) {
  std::map<DofLabel, int> file_index = fileDofs(dim, K, M, nodes, nodes_source);
  std::vector<FrameTerm> terms;
  std::map<DofLabel, int> index = basicDofs(file_index, nodes, dim, terms);
  LabelledModel lm;
  FeModel& m = lm.model;
  m.dim = dim;
  placeNodes(lm, index, nodes, dim);
  int next = 0;
  for (auto& [d, i] : file_index) i = next++;
  m.K = assemble(K, file_index);
  m.M = assemble(M, file_index);
  if (!terms.empty()) rotateToBasic(lm, file_index, index, terms, nodes);
  requireMassOnEveryDof(m, index, M, nodes);
  // These readers build scene structures only: the structure's eigen-solve factorises K and
  // refuses one that is not positive semidefinite, so K + sigma M is not factorised here too
  // (readFeModel's factorise_stiffness; tests/reduction/factorisation_count_test.cpp).
  checkFeMatrices(m, M.file, K.file, "", false);
  return lm;
}

void failAtLine(const std::string& file, int line, const std::string& message) {
  throw InputError(file, line > 0 ? "line " + std::to_string(line) : "", message);
}

void setLabelledGravity(LabelledModel& lm, const std::vector<LabelledEntry>& load, const std::string& file) {
  FeModel& m = lm.model;
  const bool rotated = lm.to_file.size() > 0;
  const int n = rotated ? static_cast<int>(lm.file_dofs.size()) : m.numDofs();
  Eigen::MatrixX3d F = Eigen::MatrixX3d::Zero(n, 3);
  std::vector<int> first_line(static_cast<std::size_t>(n) * 3, 0);
  for (const LabelledEntry& e : load) {
    const int j = static_cast<int>(e.col.node) - 1;
    if (j < 0 || j >= m.dim)
      throw InputError(file, line(e.line),
                       "gravity load column " + std::to_string(e.col.node) + ": expected 1.." +
                           std::to_string(m.dim) + " (the loads of a unit acceleration along x, y" +
                           (m.dim == 3 ? ", z" : "") + ")");
    int d = -1;
    if (rotated) {
      const auto it = lm.file_dofs.find(e.row);
      if (it != lm.file_dofs.end()) d = it->second;
    } else {
      const int k = lm.nodeIndex(e.row.node);
      d = k < 0 ? -1 : m.dof(k, e.row.component);
    }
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
  // Rows along the nodes' frames: the work u_file^T F_file = u^T T^T F_file.
  if (rotated) F = lm.to_file.transpose() * F;
  m.rigid_load = F;
}

}  // namespace flextrack::detail
