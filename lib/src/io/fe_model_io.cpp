// readFeModel / writeFeModel: M, K, D as Matrix Market files plus a JSON mesh
// (matrix_market.hpp). nlohmann::json is used here only, never in a public header.

#include "flextrack/common/errors.hpp"
#include "flextrack/io/matrix_market.hpp"
#include "flextrack/linalg/sparse_cholesky.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>
#include "io/fe_labelled.hpp"
#include "common/text_detail.hpp"

namespace flextrack {

namespace {

using detail::num;

using nlohmann::json;

// JSON accessors that name the path and the value on failure.
class Mesh {
 public:
  explicit Mesh(std::string path) : path_(std::move(path)) {}
  [[noreturn]] void fail(const std::string& where, const std::string& message) const {
    throw InputError(path_, where, message);
  }
  const json& member(const json& obj, const std::string& where, const char* key) const {
    if (!obj.contains(key)) fail(where.empty() ? key : where + "." + key, "missing (required)");
    return obj.at(key);
  }
  long long integer(const json& v, const std::string& where, const char* what) const {
    if (!v.is_number_integer()) fail(where, std::string("expected an integer ") + what + ", got " + v.dump());
    return v.get<long long>();
  }
  double real(const json& v, const std::string& where) const {
    if (!v.is_number()) fail(where, "expected a number, got " + v.dump());
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(where, "expected a finite number, got " + v.dump());
    return x;
  }
  const json& array(const json& v, const std::string& where, std::size_t size, const char* what) const {
    if (!v.is_array() || (size > 0 && v.size() != size))
      fail(where, std::string("expected ") + what + ", got " + v.dump());
    return v;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string at(const std::string& base, std::size_t k) { return base + "[" + std::to_string(k) + "]"; }

void checkSquare(const Eigen::SparseMatrix<double>& A, const std::string& file, const char* name,
                 int n) {
  if (A.rows() != A.cols())
    throw InputError(file, "", std::string(name) + " must be square, got " + std::to_string(A.rows()) +
                                   " x " + std::to_string(A.cols()));
  if (A.rows() != n)
    throw InputError(file, "", std::string(name) + " is " + std::to_string(A.rows()) + " x " +
                                   std::to_string(A.cols()) + " but the mesh indexes " +
                                   std::to_string(n) + " DOFs; expected equal sizes");
}

void checkSymmetric(const Eigen::SparseMatrix<double>& A, const std::string& file, const char* name) {
  const Eigen::SparseMatrix<double> At = A.transpose();
  const Eigen::SparseMatrix<double> diff = A - At;
  double scale = 0;
  for (int c = 0; c < A.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it)
      scale = std::max(scale, std::abs(it.value()));
  double worst = 0;
  int wi = 0, wj = 0;
  for (int c = 0; c < diff.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(diff, c); it; ++it)
      if (std::abs(it.value()) > worst) {
        worst = std::abs(it.value());
        wi = static_cast<int>(it.row());
        wj = static_cast<int>(it.col());
      }
  if (worst > 1e-10 * scale)
    throw InputError(file, "entry (" + std::to_string(wi + 1) + ", " + std::to_string(wj + 1) + ")",
                     std::string(name) + " is not symmetric: A(" + std::to_string(wi + 1) + "," +
                         std::to_string(wj + 1) + ") = " + num(A.coeff(wi, wj)) + " but A(" +
                         std::to_string(wj + 1) + "," + std::to_string(wi + 1) + ") = " +
                         num(A.coeff(wj, wi)) + "; expected |difference| <= 1e-10 max|A| = " +
                         num(1e-10 * scale));
}

// Positive definiteness of A by its sparse Cholesky (sparse_cholesky.hpp: CHOLMOD supernodal
// with a fill-reducing ordering, or Eigen's SimplicialLLT): a failed factorisation is a
// non-positive pivot. `dof` is the DOF where it was found, -1 if the backend does not tell.
bool positiveDefinite(const Eigen::SparseMatrix<double>& A, long& dof) {
  SparseCholesky chol;
  const bool ok = chol.factorize(A.triangularView<Eigen::Lower>());
  dof = chol.failedColumn();
  return ok;
}

std::string pivotPlace(long dof) {
  return dof >= 0 ? " at DOF " + std::to_string(dof) + " (index " + std::to_string(dof) + " of the mesh)" : "";
}

void checkPositiveDefinite(const Eigen::SparseMatrix<double>& M, const std::string& file) {
  long dof = -1;
  if (!positiveDefinite(M, dof))
    throw InputError(file, "", std::string("M is not positive definite: its Cholesky factorisation (") +
                                   SparseCholesky::backend() + ") found a non-positive pivot" + pivotPlace(dof) +
                                   ", expected > 0 for every pivot");
}

// K (or D) positive semidefinite: K + sigma M positive definite, sigma = 1e-8 max K_ii / M_ii
// (matrix_market.hpp explains the test).
// factorise = false: the diagonal checks only (readFeModel's factorise_stiffness).
void checkSemidefinite(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M,
                       const std::string& file, const char* name, bool factorise = true) {
  double ratio = 0;
  for (int i = 0; i < K.rows(); ++i) {
    const double kii = K.coeff(i, i);
    if (kii < 0)
      throw InputError(file, "entry (" + std::to_string(i + 1) + ", " + std::to_string(i + 1) + ")",
                       std::string(name) + " is not positive semidefinite: diagonal entry " +
                           num(kii) + ", expected >= 0");
    ratio = std::max(ratio, kii / M.coeff(i, i));
  }
  if (ratio == 0) {
    // A semidefinite matrix with a zero diagonal is zero.
    if (K.nonZeros() > 0 && K.coeffs().cwiseAbs().maxCoeff() > 0)
      throw InputError(file, "", std::string(name) +
                                     " is not positive semidefinite: zero diagonal but non-zero "
                                     "off-diagonal entries");
    return;
  }
  if (!factorise) return;
  const double sigma = 1e-8 * ratio;
  const Eigen::SparseMatrix<double> shifted = K + sigma * M;
  long dof = -1;
  if (!positiveDefinite(shifted, dof))
    throw InputError(file, "", std::string(name) + " is not positive semidefinite: the Cholesky factorisation of " +
                                   name + " + sigma M (sigma = " + num(sigma) + ", " + SparseCholesky::backend() +
                                   ") found a non-positive pivot" + pivotPlace(dof) +
                                   ", expected > 0 for every pivot (generalized eigenvalues >= -sigma)");
}

// M times the unit rigid translations (column j: 1 on every Uj DOF), n x 3: the load of a unit
// uniform acceleration, computed on the model as read, before any supports the caller applies.
Eigen::MatrixX3d rigidTranslationLoad(const FeModel& model) {
  Eigen::MatrixX3d unit = Eigen::MatrixX3d::Zero(model.numDofs(), 3);
  for (int k = 0; k < model.numNodes(); ++k)
    for (int c = 0; c < 3; ++c)
      if (model.dof(k, c) >= 0) unit(model.dof(k, c), c) = 1;
  return model.M * unit;
}

}  // namespace

FeModel readFeModel(const std::string& mass_path, const std::string& stiffness_path,
                    const std::string& mesh_path, const std::string& damping_path, bool factorise_stiffness) {
  FeModel model;
  model.M = readMatrixMarket(mass_path);
  model.K = readMatrixMarket(stiffness_path);
  if (!damping_path.empty()) model.D = readMatrixMarket(damping_path);
  readMeshInto(model, mesh_path);
  const int n = static_cast<int>((model.dof.array() >= 0).count());  // the mesh's DOFs (M may differ)
  checkSquare(model.M, mass_path, "M", n);  // against the mesh's DOF count; then K, D against M
  checkFeMatrices(model, mass_path, stiffness_path, damping_path, factorise_stiffness);
  return model;
}

FeModel readMesh(const std::string& mesh_path) {
  FeModel model;
  readMeshInto(model, mesh_path);
  const int n = static_cast<int>((model.dof.array() >= 0).count());
  model.M.resize(n, n);  // empty, n x n: numDofs() is n (fe_model.hpp invariant)
  model.K.resize(n, n);
  return model;
}

namespace {

json parseMeshFile(const std::string& mesh_path) {
  std::ifstream in(mesh_path);
  if (!in) throw InputError(mesh_path, "", "cannot open the file for reading");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(mesh_path, "byte " + std::to_string(e.byte), std::string("invalid JSON: ") + e.what());
  }
}

// "nodes": [x, y, z] per node ([x, y] allowed in a planar model, whose z must be 0).
void readMeshNodes(const Mesh& mesh, const json& root, FeModel& model) {
  const json& nodes = mesh.member(root, "", "nodes");
  mesh.array(nodes, "nodes", 0, "an array of [x, y, z] node positions");
  const int nn = static_cast<int>(nodes.size());
  const int dim = model.dim;
  model.nodes.setZero(nn, 3);
  for (int k = 0; k < nn; ++k) {
    const std::string w = at("nodes", k);
    const json& p = nodes[k];
    if (!p.is_array() || (p.size() != 3 && !(dim == 2 && p.size() == 2)))
      mesh.fail(w, std::string("expected [x, y, z]") + (dim == 2 ? " or [x, y]" : "") + ", got " + p.dump());
    for (std::size_t c = 0; c < p.size(); ++c) model.nodes(k, c) = mesh.real(p[c], at(w, c));
    if (dim == 2 && model.nodes(k, 2) != 0)
      mesh.fail(at(w, 2), "expected z = 0 in a planar (dim 2) model, got " + p[2].dump());
  }
}

// The component (Ux .. Rz) that `d[1]` names; a planar model takes Ux, Uy, Rz only.
int meshComponent(const Mesh& mesh, const json& d, const std::string& w, int dim) {
  if (!d[1].is_string()) mesh.fail(at(w, 1), "expected a component name, got " + d[1].dump());
  const std::string cname = d[1].get<std::string>();
  int comp = -1;
  for (int c = 0; c < 6; ++c)
    if (cname == detail::componentName(c)) comp = c;
  const bool planar_ok = comp == Ux || comp == Uy || comp == Rz;
  if (comp < 0 || (dim == 2 && !planar_ok))
    mesh.fail(at(w, 1), "component \"" + cname + "\" is not valid, expected " +
                            (dim == 2 ? "\"Ux\", \"Uy\" or \"Rz\" (dim 2)"
                                      : "one of \"Ux\", \"Uy\", \"Uz\", \"Rx\", \"Ry\", \"Rz\""));
  return comp;
}

// "dofs": [node, component, index] per DOF; each index 0..n-1 once, each (node, component) once.
void readMeshDofs(const Mesh& mesh, const json& root, FeModel& model) {
  const json& dofs = mesh.member(root, "", "dofs");
  mesh.array(dofs, "dofs", 0, "an array of [node, component, index]");
  const int n = static_cast<int>(dofs.size());
  const int nn = static_cast<int>(model.nodes.rows());
  model.dof.setConstant(nn, 6, -1);
  std::vector<std::string> owner(n);  // JSON path that claimed each index
  for (int k = 0; k < n; ++k) {
    const std::string w = at("dofs", k);
    const json& d = mesh.array(dofs[k], w, 3, "[node, \"Ux\"|\"Uy\"|\"Uz\"|\"Rx\"|\"Ry\"|\"Rz\", index]");
    const long long node = mesh.integer(d[0], at(w, 0), "node number");
    if (node < 0 || node >= nn)
      mesh.fail(at(w, 0), "node " + std::to_string(node) + " does not exist, expected 0.." +
                              std::to_string(nn - 1));
    const int comp = meshComponent(mesh, d, w, model.dim);
    const long long index = mesh.integer(d[2], at(w, 2), "DOF index");
    if (index < 0 || index >= n)
      mesh.fail(at(w, 2), "index " + std::to_string(index) + " is out of range, expected 0.." +
                              std::to_string(n - 1) + " (the mesh lists " + std::to_string(n) + " DOFs)");
    if (!owner[index].empty())
      mesh.fail(at(w, 2), "index " + std::to_string(index) + " is already used by " + owner[index] +
                              "; expected unique indices");
    if (model.dof(node, comp) >= 0)
      mesh.fail(w, "node " + std::to_string(node) + " component " + d[1].get<std::string>() +
                       " is listed twice; expected each (node, component) once");
    owner[index] = w;
    model.dof(node, comp) = static_cast<int>(index);
  }
}

// "elements" (optional): [a, b, "beam"|"bar"] per element, a != b.
void readMeshElements(const Mesh& mesh, const json& root, FeModel& model) {
  if (!root.contains("elements")) return;
  const int nn = static_cast<int>(model.nodes.rows());
  const json& els = mesh.array(root.at("elements"), "elements", 0, "an array of [a, b, \"beam\"|\"bar\"]");
  for (std::size_t k = 0; k < els.size(); ++k) {
    const std::string w = at("elements", k);
    const json& e = mesh.array(els[k], w, 3, "[a, b, \"beam\"|\"bar\"]");
    Element el;
    for (int s = 0; s < 2; ++s) {
      const long long node = mesh.integer(e[s], at(w, s), "node number");
      if (node < 0 || node >= nn)
        mesh.fail(at(w, s), "node " + std::to_string(node) + " does not exist, expected 0.." +
                                std::to_string(nn - 1));
      (s == 0 ? el.a : el.b) = static_cast<int>(node);
    }
    if (el.a == el.b) mesh.fail(w, "expected two different nodes, got " + e.dump());
    if (e[2] == "beam")
      el.kind = ElementKind::Beam;
    else if (e[2] == "bar")
      el.kind = ElementKind::Bar;
    else
      mesh.fail(at(w, 2), "expected \"beam\" or \"bar\", got " + e[2].dump());
    model.elements.push_back(el);
  }
}

}  // namespace

void readMeshInto(FeModel& model, const std::string& mesh_path) {
  Mesh mesh(mesh_path);
  const json root = parseMeshFile(mesh_path);
  if (!root.is_object()) mesh.fail("", "expected a JSON object at the top level, got " + root.dump());

  const long long dim = mesh.integer(mesh.member(root, "", "dim"), "dim", "(2 or 3)");
  if (dim != 2 && dim != 3) mesh.fail("dim", "expected 2 or 3, got " + std::to_string(dim));
  model.dim = static_cast<int>(dim);
  model.name = mesh_path;
  if (root.contains("name")) {
    if (!root.at("name").is_string()) mesh.fail("name", "expected a string, got " + root.at("name").dump());
    model.name = root.at("name").get<std::string>();
  }
  readMeshNodes(mesh, root, model);
  readMeshDofs(mesh, root, model);
  readMeshElements(mesh, root, model);
}

void checkFeMatrices(FeModel& model, const std::string& mass_path, const std::string& stiffness_path,
                     const std::string& damping_path, bool factorise_stiffness) {
  const int n = static_cast<int>(model.M.rows());
  checkSquare(model.M, mass_path, "M", n);
  checkSquare(model.K, stiffness_path, "K", n);
  if (model.D) checkSquare(*model.D, damping_path, "D", n);
  checkSymmetric(model.M, mass_path, "M");
  checkSymmetric(model.K, stiffness_path, "K");
  if (model.D) checkSymmetric(*model.D, damping_path, "D");
  checkPositiveDefinite(model.M, mass_path);
  checkSemidefinite(model.K, model.M, stiffness_path, "K", factorise_stiffness);
  if (model.D) checkSemidefinite(*model.D, model.M, damping_path, "D");
  model.rigid_load = rigidTranslationLoad(model);
}

void readGravityLoad(FeModel& model, const std::string& path) {
  const Eigen::SparseMatrix<double> F = readMatrixMarket(path);  // finite values, or InputError
  const int n = model.numDofs();
  if (F.rows() != n || F.cols() != model.dim)
    throw InputError(path, "", "the gravity load is " + std::to_string(F.rows()) + " x " +
                                   std::to_string(F.cols()) + ", expected " + std::to_string(n) + " x " +
                                   std::to_string(model.dim) + ": one row per DOF of the model (" +
                                   std::to_string(n) + ", as M and K) and one column per axis (x, y" +
                                   (model.dim == 3 ? ", z" : "") +
                                   "), the load of a unit acceleration (1 m/s^2) along that axis");
  model.rigid_load = Eigen::MatrixX3d::Zero(n, 3);
  model.rigid_load.leftCols(model.dim) = Eigen::MatrixXd(F);
}

void writeFeModel(const FeModel& model, const std::string& mass_path, const std::string& stiffness_path,
                  const std::string& mesh_path, const std::string& damping_path) {
  if (model.D && damping_path.empty())
    throw std::invalid_argument("writeFeModel: model '" + model.name +
                                "' has a damping matrix D but no damping_path was given");
  writeMatrixMarket(mass_path, model.M);
  writeMatrixMarket(stiffness_path, model.K);
  if (model.D) writeMatrixMarket(damping_path, *model.D);
  json root;
  root["dim"] = model.dim;
  root["name"] = model.name;
  json nodes = json::array();
  for (int k = 0; k < model.numNodes(); ++k)
    nodes.push_back({model.nodes(k, 0), model.nodes(k, 1), model.nodes(k, 2)});
  root["nodes"] = nodes;
  std::vector<std::pair<int, int>> byIndex(model.numDofs(), {-1, -1});
  for (int k = 0; k < model.numNodes(); ++k)
    for (int c = 0; c < 6; ++c)
      if (model.dof(k, c) >= 0) byIndex[model.dof(k, c)] = {k, c};
  json dofs = json::array();
  for (int i = 0; i < model.numDofs(); ++i)
    dofs.push_back({byIndex[i].first, detail::componentName(std::max(byIndex[i].second, 0)), i});
  root["dofs"] = dofs;
  json els = json::array();
  for (const Element& e : model.elements)
    els.push_back({e.a, e.b, e.kind == ElementKind::Beam ? "beam" : "bar"});
  root["elements"] = els;
  std::ofstream out(mesh_path);
  if (!out) throw std::runtime_error("writeFeModel: cannot open '" + mesh_path + "' for writing");
  out << root.dump(1) << '\n';
  out.flush();
  if (!out) throw std::runtime_error("writeFeModel: writing '" + mesh_path + "' failed");
}

}  // namespace flextrack
