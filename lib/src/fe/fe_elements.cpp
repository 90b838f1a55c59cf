// Element matrices of line elements and their assembly (see fe_elements.hpp).
// References: J. S. Przemieniecki, Theory of Matrix Structural Analysis (1968), Ch. 5 and 11
// (frame element stiffness and consistent mass); E. Hinton, T. Rock, O. C. Zienkiewicz,
// "A note on mass lumping and related processes in the finite element method", Earthquake
// Eng. Struct. Dyn. 4 (1976) 245-249 (HRZ lumping).

#include "fe/fe_elements.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "common/text_detail.hpp"

namespace flextrack::detail {

namespace {


void requirePositiveSection(double v, const std::string& what, const char* field) {
  if (!(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(what + ": section." + field + " must be positive and finite, got " +
                                num(v));
}

// Bending of a Hermite element in its local x-v plane, DOFs (v1, v1', v2, v2').
Eigen::Matrix4d bendingStiffness(double EI, double l) {
  Eigen::Matrix4d k;
  k << 12, 6 * l, -12, 6 * l,  //
      6 * l, 4 * l * l, -6 * l, 2 * l * l,  //
      -12, -6 * l, 12, -6 * l,  //
      6 * l, 2 * l * l, -6 * l, 4 * l * l;
  return k * (EI / (l * l * l));
}

Eigen::Matrix4d bendingMass(double m, double l, MassKind kind) {
  Eigen::Matrix4d k;
  if (kind == MassKind::Consistent) {
    k << 156, 22 * l, 54, -13 * l,  //
        22 * l, 4 * l * l, 13 * l, -3 * l * l,  //
        54, 13 * l, 156, -22 * l,  //
        -13 * l, -3 * l * l, -22 * l, 4 * l * l;
    return k * (m * l / 420);
  }
  // HRZ: the consistent diagonal (156, 4 l^2, 156, 4 l^2) m l / 420 scaled so that the
  // translations carry the element mass m l: factor 420 / 312, rotations 4 l^2 m l / 312.
  k.setZero();
  k(0, 0) = k(2, 2) = m * l / 2;
  k(1, 1) = k(3, 3) = m * l * l * l / 78;
  return k;
}

// Two-node linear element (axial or torsion): stiffness c/l [1 -1; -1 1], mass mu l/6 [2 1; 1 2]
// (lumped: mu l/2 each).
Eigen::Matrix2d linearStiffness(double c, double l) {
  Eigen::Matrix2d k;
  k << 1, -1, -1, 1;
  return k * (c / l);
}
Eigen::Matrix2d linearMass(double mu, double l, MassKind kind) {
  Eigen::Matrix2d k;
  if (kind == MassKind::Consistent)
    k << 2, 1, 1, 2;
  else
    k << 3, 0, 0, 3;
  return k * (mu * l / 6);
}

template <int N>
void place(Eigen::MatrixXd& target, const Eigen::Matrix<double, N, N>& block,
           const std::array<int, N>& at) {
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) target(at[i], at[j]) += block(i, j);
}

double lengthOf(const Eigen::Vector3d& xa, const Eigen::Vector3d& xb) {
  const double l = (xb - xa).norm();
  if (!(l > 0) || !std::isfinite(l))
    throw std::invalid_argument("line element: node positions must differ and be finite, got length " +
                                num(l));
  return l;
}

}  // namespace

Eigen::Matrix3d localFrame(const Eigen::Vector3d& axis_unit) {
  const Eigen::Vector3d ex = axis_unit.normalized();
  // cos(0.1 rad): beyond it the axis is too close to z for z to be a good reference.
  const Eigen::Vector3d ref =
      std::abs(ex.z()) > std::cos(0.1) ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d ey = ref.cross(ex).normalized();
  const Eigen::Vector3d ez = ex.cross(ey);
  Eigen::Matrix3d R;
  R.row(0) = ex.transpose();
  R.row(1) = ey.transpose();
  R.row(2) = ez.transpose();
  return R;
}

void checkSection(const BeamSection& s, int dim, bool bar, const std::string& what) {
  requirePositiveSection(s.E, what, "E");
  requirePositiveSection(s.A, what, "A");
  requirePositiveSection(s.rho, what, "rho");
  if (!(s.added_mass_per_length >= 0) || !std::isfinite(s.added_mass_per_length))
    throw std::invalid_argument(what + ": section.added_mass_per_length must be >= 0 and finite, got " +
                                num(s.added_mass_per_length));
  if (bar) return;
  requirePositiveSection(s.Iz, what, "Iz");
  if (dim == 3) {
    requirePositiveSection(s.Iy, what, "Iy");
    requirePositiveSection(s.J, what, "J");
    requirePositiveSection(s.G, what, "G");
  }
}

void beamElement(int dim, const Eigen::Vector3d& xa, const Eigen::Vector3d& xb,
                 const BeamSection& s, MassKind mass, Eigen::MatrixXd& Ke, Eigen::MatrixXd& Me) {
  const double l = lengthOf(xa, xb);
  const double m = s.massPerLength();
  const Eigen::Vector3d axis = (xb - xa) / l;
  if (dim == 2) {
    // Local DOFs (u1, v1, th1, u2, v2, th2), v' = theta_z.
    Eigen::MatrixXd kl = Eigen::MatrixXd::Zero(6, 6), ml = Eigen::MatrixXd::Zero(6, 6);
    place<2>(kl, linearStiffness(s.E * s.A, l), {0, 3});
    place<2>(ml, linearMass(m, l, mass), {0, 3});
    place<4>(kl, bendingStiffness(s.E * s.Iz, l), {1, 2, 4, 5});
    place<4>(ml, bendingMass(m, l, mass), {1, 2, 4, 5});
    const double c = axis.x(), sn = axis.y();
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(6, 6);  // local = T * global
    for (int n = 0; n < 2; ++n) {
      T.block<3, 3>(3 * n, 3 * n) << c, sn, 0, -sn, c, 0, 0, 0, 1;
    }
    Ke.noalias() = T.transpose() * kl * T;
    Me.noalias() = T.transpose() * ml * T;
  } else {
    // Local DOFs per node (u, v, w, thx, thy, thz); node 2 at offset 6.
    Eigen::MatrixXd kl = Eigen::MatrixXd::Zero(12, 12), ml = Eigen::MatrixXd::Zero(12, 12);
    place<2>(kl, linearStiffness(s.E * s.A, l), {0, 6});
    place<2>(ml, linearMass(m, l, mass), {0, 6});
    // Torsion: inertia per length m * J_polar / A with J_polar = Iy + Iz (rho J_polar when
    // there is no added mass; added mass shares the section's radius of gyration).
    place<2>(kl, linearStiffness(s.G * s.J, l), {3, 9});
    place<2>(ml, linearMass(m * (s.Iy + s.Iz) / s.A, l, mass), {3, 9});
    // x-y plane: v' = +theta_z.
    place<4>(kl, bendingStiffness(s.E * s.Iz, l), {1, 5, 7, 11});
    place<4>(ml, bendingMass(m, l, mass), {1, 5, 7, 11});
    // x-z plane: w' = -theta_y, so the (w, -theta_y) pattern is the (v, theta_z) one:
    // S B S with S = diag(1, -1, 1, -1).
    const Eigen::Vector4d S(1, -1, 1, -1);
    place<4>(kl, Eigen::Matrix4d(S.asDiagonal() * bendingStiffness(s.E * s.Iy, l) * S.asDiagonal()),
             {2, 4, 8, 10});
    place<4>(ml, Eigen::Matrix4d(S.asDiagonal() * bendingMass(m, l, mass) * S.asDiagonal()),
             {2, 4, 8, 10});
    const Eigen::Matrix3d R = localFrame(axis);
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(12, 12);
    for (int b = 0; b < 4; ++b) T.block<3, 3>(3 * b, 3 * b) = R;
    Ke.noalias() = T.transpose() * kl * T;
    Me.noalias() = T.transpose() * ml * T;
  }
  // Remove the round-off asymmetry of the triple products.
  Ke = (0.5 * (Ke + Ke.transpose())).eval();
  Me = (0.5 * (Me + Me.transpose())).eval();
}

void barElement(int dim, const Eigen::Vector3d& xa, const Eigen::Vector3d& xb,
                const BeamSection& s, MassKind mass, Eigen::MatrixXd& Ke, Eigen::MatrixXd& Me) {
  const double l = lengthOf(xa, xb);
  const Eigen::VectorXd e = ((xb - xa) / l).head(dim);
  const Eigen::MatrixXd eet = e * e.transpose();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(dim, dim);
  const Eigen::Matrix2d k2 = linearStiffness(s.E * s.A, l);
  // Mass of a bar: the linear interpolation in every direction (isotropic, no transformation).
  const Eigen::Matrix2d m2 = linearMass(s.massPerLength(), l, mass);
  Ke.resize(2 * dim, 2 * dim);
  Me.resize(2 * dim, 2 * dim);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      Ke.block(i * dim, j * dim, dim, dim) = k2(i, j) * eet;
      Me.block(i * dim, j * dim, dim, dim) = m2(i, j) * I;
    }
}

const std::vector<Component>& componentsOf(int dim) {
  static const std::vector<Component> planar{Ux, Uy, Rz};
  static const std::vector<Component> spatial{Ux, Uy, Uz, Rx, Ry, Rz};
  return dim == 2 ? planar : spatial;
}

Assembler::Assembler(int dim, const Eigen::MatrixX3d& nodes) : dim_(dim), nodes_(nodes) {}

void Assembler::scatter(const Eigen::MatrixXd& Ke, const Eigen::MatrixXd& Me,
                        const std::vector<int>& idx) {
  for (int i = 0; i < static_cast<int>(idx.size()); ++i)
    for (int j = 0; j < static_cast<int>(idx.size()); ++j) {
      if (Ke(i, j) != 0) k_.emplace_back(idx[i], idx[j], Ke(i, j));
      if (Me(i, j) != 0) m_.emplace_back(idx[i], idx[j], Me(i, j));
    }
}

void Assembler::addBeam(int a, int b, const BeamSection& section, MassKind mass) {
  Eigen::MatrixXd Ke, Me;
  beamElement(dim_, nodes_.row(a).transpose(), nodes_.row(b).transpose(), section, mass, Ke, Me);
  const int p = dofsPerNode();
  std::vector<int> idx;
  for (int node : {a, b})
    for (int c = 0; c < p; ++c) idx.push_back(node * p + c);
  scatter(Ke, Me, idx);
  elements_.push_back({a, b, ElementKind::Beam});
}

void Assembler::addBar(int a, int b, const BeamSection& section, MassKind mass) {
  Eigen::MatrixXd Ke, Me;
  barElement(dim_, nodes_.row(a).transpose(), nodes_.row(b).transpose(), section, mass, Ke, Me);
  const int p = dofsPerNode();
  std::vector<int> idx;
  for (int node : {a, b})
    for (int c = 0; c < dim_; ++c) idx.push_back(node * p + c);  // translations come first
  scatter(Ke, Me, idx);
  elements_.push_back({a, b, ElementKind::Bar});
}

FeModel Assembler::finish(const std::string& name) const {
  FeModel model;
  model.dim = dim_;
  model.nodes = nodes_;
  model.name = name;
  model.elements = elements_;
  model.element_stiffness = true;  // every element's stiffness is scattered into K below
  const int p = dofsPerNode();
  const int nn = static_cast<int>(nodes_.rows());
  const int n = nn * p;
  const auto& comps = componentsOf(dim_);
  model.dof.setConstant(nn, 6, -1);
  for (int k = 0; k < nn; ++k)
    for (int c = 0; c < p; ++c) model.dof(k, comps[c]) = k * p + c;
  model.M.resize(n, n);
  model.K.resize(n, n);
  model.M.setFromTriplets(m_.begin(), m_.end());
  model.K.setFromTriplets(k_.begin(), k_.end());
  model.M.makeCompressed();
  model.K.makeCompressed();
  Eigen::MatrixX3d unit = Eigen::MatrixX3d::Zero(n, 3);
  for (int k = 0; k < nn; ++k)
    for (int c = 0; c < dim_; ++c) unit(k * p + c, c) = 1;
  model.rigid_load = model.M * unit;
  return model;
}

}  // namespace flextrack::detail
