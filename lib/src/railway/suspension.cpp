// Rigid bodies joined by spring-dampers between points of them (suspension.hpp).

#include "flextrack/railway/suspension.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

namespace flextrack {

namespace {

void require(bool ok, const std::string& what, const std::string& message) {
  if (!ok) throw std::invalid_argument(what + ": " + message);
}

bool finiteNonNegative(double v) { return std::isfinite(v) && v >= 0; }

/// d += sign * (n . (u + theta x r)) on the DOFs of `node`: n_c on translation c and
/// n . (e_j x r) on rotation j. Returns whether any DOF of the node moves the point along n.
bool addPoint(const FeModel& m, int node, const Eigen::Vector3d& r, const Eigen::Vector3d& n, double sign,
              Eigen::VectorXd& d) {
  bool any = false;
  for (int c = 0; c < 6; ++c) {
    const int i = m.dof(node, c);
    if (i < 0) continue;
    const double w = c < 3 ? n(c) : n.dot(Eigen::Vector3d::Unit(c - 3).cross(r));
    d(i) += sign * w;
    any = any || w != 0;
  }
  return any;
}

}  // namespace

Eigen::VectorXd springRow(const FeModel& model, const SuspensionSpring& s) {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(model.numDofs());
  const bool on_a = addPoint(model, s.a, s.ra, s.direction, -1, d);
  const bool on_b = addPoint(model, s.b, s.rb, s.direction, +1, d);
  require(on_a && on_b, model.name,
          "a spring between bodies " + std::to_string(s.a) + " and " + std::to_string(s.b) +
              " acts along no DOF of one of them (a lever arm without the rotation it needs?)");
  return d;
}

FeModel assembleSuspension(const SuspensionLayout& layout, const std::string& name) {
  const int nb = static_cast<int>(layout.bodies.size());
  require(layout.dim == 2 || layout.dim == 3, name, "dim must be 2 or 3");
  FeModel m;
  m.dim = layout.dim;
  m.name = name;
  m.nodes.resize(nb, 3);
  m.dof = Eigen::Matrix<int, Eigen::Dynamic, 6>::Constant(nb, 6, -1);
  int n = 0;
  for (int k = 0; k < nb; ++k) {
    const SuspensionBody& b = layout.bodies[k];
    require(finiteNonNegative(b.mass) && b.rotary_inertia.allFinite() && b.rotary_inertia.minCoeff() >= 0, name,
            "body " + std::to_string(k) + ": mass and rotary inertia must be >= 0 and finite");
    m.nodes.row(k) = b.position.transpose();
    for (int c = 0; c < 6; ++c) {
      if (!b.dofs[c]) continue;
      require(layout.dim == 3 || c == Ux || c == Uy || c == Rz, name,
              "body " + std::to_string(k) + ": a planar body has Ux, Uy, Rz only");
      m.dof(k, c) = n++;
    }
  }
  std::vector<Eigen::Triplet<double>> mt, kt, ct;
  for (int k = 0; k < nb; ++k)
    for (int c = 0; c < 6; ++c)
      if (m.dof(k, c) >= 0) {
        const double v = c < 3 ? layout.bodies[k].mass : layout.bodies[k].rotary_inertia(c - 3);
        if (v != 0) mt.emplace_back(m.dof(k, c), m.dof(k, c), v);
      }
  m.M.resize(n, n);
  m.M.setFromTriplets(mt.begin(), mt.end());
  m.K.resize(n, n);
  for (std::size_t j = 0; j < layout.springs.size(); ++j) {
    const SuspensionSpring& s = layout.springs[j];
    const std::string what = "spring " + std::to_string(j);
    require(s.a >= 0 && s.a < nb && s.b >= 0 && s.b < nb && s.a != s.b, name, what + ": two different bodies");
    require(std::abs(s.direction.norm() - 1) < 1e-12, name, what + ": the direction must be a unit vector");
    require(finiteNonNegative(s.stiffness) && finiteNonNegative(s.damping), name,
            what + ": stiffness and damping must be >= 0 and finite");
    const Eigen::VectorXd d = springRow(m, s);
    for (int p = 0; p < n; ++p)
      for (int q = 0; q < n; ++q)
        if (d(p) != 0 && d(q) != 0) {
          if (s.stiffness != 0) kt.emplace_back(p, q, s.stiffness * d(p) * d(q));
          if (s.damping != 0) ct.emplace_back(p, q, s.damping * d(p) * d(q));
        }
  }
  m.K.setFromTriplets(kt.begin(), kt.end());
  Eigen::SparseMatrix<double> D(n, n);
  D.setFromTriplets(ct.begin(), ct.end());
  m.D = std::move(D);
  return m;
}

}  // namespace flextrack
