#include "flextrack/modal.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/MatOp/SymShiftInvert.h>
#include <Spectra/SymGEigsShiftSolver.h>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace flextrack {
namespace {

// Rayleigh-Ritz in the span of `basis`: returns M-orthonormal Ritz vectors sorted by
// eigenvalue. Cleans up Spectra's output (degenerate rigid modes need not come M-orthogonal).
void rayleighRitz(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M,
                  const Eigen::MatrixXd& basis, Modes& out) {
  const Eigen::MatrixXd Kr = basis.transpose() * (K * basis);
  const Eigen::MatrixXd Mr = basis.transpose() * (M * basis);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (Kr + Kr.transpose()),
                                                               0.5 * (Mr + Mr.transpose()));
  if (es.info() != Eigen::Success) throw std::runtime_error("modal reduction: Rayleigh-Ritz step failed");
  out.lambda = es.eigenvalues();
  out.phi = basis * es.eigenvectors();  // eigenvectors are Mr-normalised -> phi^T M phi = I
}

}  // namespace

Modes lowestModes(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M,
                  int m, double rigid_tol) {
  const int n = static_cast<int>(K.rows());
  if (K.cols() != n || M.rows() != n || M.cols() != n)
    throw std::invalid_argument("lowestModes: K is " + std::to_string(K.rows()) + "x" + std::to_string(K.cols()) +
                                " and M is " + std::to_string(M.rows()) + "x" + std::to_string(M.cols()) +
                                ", expected two square matrices of one size");
  if (m < 1 || m > n)
    throw std::invalid_argument("modes: found " + std::to_string(m) + ", expected 1 <= modes <= " +
                                std::to_string(n) + " (the number of free DOFs)");
  Modes out;
  bool k_definite = false;  // K proved positive definite (dense inverted solve): no rigid modes
  // Scale of the spectrum for the shift and the rigid-mode threshold.
  double kmax = 0, mmax = 0;
  for (int i = 0; i < n; ++i) {
    kmax = std::max(kmax, std::abs(K.coeff(i, i)));
    mmax = std::max(mmax, std::abs(M.coeff(i, i)));
  }
  const double lambda_scale = mmax > 0 ? kmax / mmax : 1.0;

  if (n <= 600 || 3 * m > n) {
    // Small problem: dense generalized solve (all modes), keep the lowest m.
    const Eigen::MatrixXd Kd(K), Md(M);
    // K M-solve: eigenvalue errors are about eps * lambda_max, so when lambda_max / lambda_1
    // exceeds ~1e12 (a 5 mm element next to 4 m ones: tiny rotary masses on huge stiffnesses)
    // the lowest modes are lost in round-off and even read as rigid. When K is positive
    // definite (same test as the sparse branch), solve M x = nu K x instead (nu = 1/lambda):
    // its errors are eps * nu_max = eps / lambda_1, so the lowest modes keep full accuracy.
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(K);
    const bool k_pd = ldlt.info() == Eigen::Success && ldlt.vectorD().minCoeff() > 1e-13 * ldlt.vectorD().maxCoeff();
    bool done = false;
    if (k_pd) {
      // K = L L^T, C = L^-1 M L^-T, C y = nu y, x = L^-T y (x^T K x = 1, x^T M x = nu).
      const Eigen::LLT<Eigen::MatrixXd> llt(Kd);
      if (llt.info() == Eigen::Success) {
        Eigen::MatrixXd C = llt.matrixL().solve(Md);
        C = llt.matrixL().solve(C.transpose()).eval();
        C = 0.5 * (C + C.transpose()).eval();
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(C);  // nu ascending
        // Only the m largest nu are used; the smallest (the stiffest modes) may come out at
        // round-off, eps * nu_max, even slightly negative: that is expected and harmless.
        if (es.info() == Eigen::Success && es.eigenvalues()(n - m) > 0) {
          out.lambda.resize(m);
          out.phi.resize(n, m);
          for (int j = 0; j < m; ++j) {
            const double nu = es.eigenvalues()(n - 1 - j);  // largest nu = lowest lambda
            out.lambda(j) = 1.0 / nu;
            // phi = x / sqrt(nu): phi^T M phi = 1
            out.phi.col(j) = llt.matrixU().solve(es.eigenvectors().col(n - 1 - j)) / std::sqrt(nu);
          }
          done = true;
          k_definite = true;
        }
      }
    }
    if (!done) {
      Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kd, Md);
      if (es.info() != Eigen::Success)
        throw std::runtime_error("modal reduction: dense eigen-solve failed (is M positive definite?)");
      out.lambda = es.eigenvalues().head(m);
      out.phi = es.eigenvectors().leftCols(m);
    }
  } else {
    // Shift-and-invert Lanczos (Spectra) about sigma <= 0. First try sigma = 0 (a supported
    // structure: K is positive definite). A free structure has rigid-body modes, K is
    // singular and the factorisation of K fails or is useless: shift to sigma = -delta with
    // delta well below the first flexible eigenvalue but far above round-off of K
    // (eps * lambda_max), retried once with delta from the first pass.
    using OpType = Spectra::SymShiftInvert<double, Eigen::Sparse, Eigen::Sparse>;
    using BOpType = Spectra::SparseSymMatProd<double>;
    const int ncv = std::min(n, std::max(2 * m + 1, m + 20));
    auto solve = [&](double sigma, Eigen::MatrixXd& vecs, Eigen::VectorXd& vals) -> bool {
      try {
        OpType op(K, M);
        BOpType bop(M);
        Spectra::SymGEigsShiftSolver<OpType, BOpType, Spectra::GEigsMode::ShiftInvert> geigs(op, bop, m, ncv, sigma);
        geigs.init();
        geigs.compute(Spectra::SortRule::LargestMagn, 2000, 1e-12);
        if (geigs.info() != Spectra::CompInfo::Successful) return false;
        vals = geigs.eigenvalues();
        vecs = geigs.eigenvectors();
        return vals.allFinite() && vecs.allFinite();
      } catch (const std::exception&) {
        return false;
      }
    };
    Eigen::MatrixXd vecs;
    Eigen::VectorXd vals;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(K);
    const bool k_pd = ldlt.info() == Eigen::Success && ldlt.vectorD().minCoeff() > 1e-13 * ldlt.vectorD().maxCoeff();
    bool ok = false;
    if (k_pd) ok = solve(0.0, vecs, vals);
    if (!ok) {
      double delta = 1e-9 * lambda_scale;
      ok = solve(-delta, vecs, vals);
      if (ok) {
        // If no computed eigenvalue is well above delta the flexible ones cluster at the
        // shift and Lanczos separates them poorly: shift closer to zero.
        const bool clustered = std::none_of(vals.data(), vals.data() + vals.size(),
                                            [&](double v) { return v > 1e3 * delta; });
        if (clustered) {
          delta = std::max(1e-3 * vals.maxCoeff(), 1e-14 * lambda_scale);
          ok = solve(-delta, vecs, vals);
        }
      }
    }
    if (!ok) throw std::runtime_error("modal reduction: Spectra shift-invert Lanczos did not converge for " +
                                      std::to_string(m) + " modes of a " + std::to_string(n) + "-DOF model");
    rayleighRitz(K, M, vecs, out);
  }
  // Rigid-body modes: eigenvalues at the round-off level of K (eps * lambda_scale, times a
  // safety factor), or below rigid_tol^2 of the largest computed eigenvalue.
  const double rigid_abs = 1e-10 * lambda_scale;
  const double rigid_rel = rigid_tol * rigid_tol * out.lambda.maxCoeff();
  out.rigid = 0;
  // (The diagonal ratio lambda_scale can exceed the true lambda_1 by 1e14 when a 5 mm element
  // sits next to 4 m ones, 12 EI / l^3 being huge: a K known to be positive definite has no
  // rigid-body modes, whatever the thresholds say.)
  for (int i = 0; i < out.lambda.size() && !k_definite; ++i) {
    if (std::abs(out.lambda(i)) <= std::max(rigid_abs, rigid_rel) && out.lambda.maxCoeff() > 0) {
      out.rigid++;
      out.lambda(i) = 0;  // exact zero: a rigid mode has no strain energy
    }
  }
  for (int i = 0; i < out.lambda.size(); ++i) {
    if (out.lambda(i) < 0 && out.lambda(i) > -1e-8 * lambda_scale) out.lambda(i) = 0;
    if (out.lambda(i) < 0)
      throw std::invalid_argument("stiffness: eigenvalue " + std::to_string(out.lambda(i)) +
                                  " < 0, expected K positive semidefinite");
  }
  return out;
}

VehicleReduction reduceVehicle(const FeModel& vehicle, const std::vector<int>& b, int m2) {
  const int n2 = vehicle.numDofs();
  VehicleReduction red;
  red.b = b;
  std::vector<char> is_b(n2, 0);
  for (int d : b) {
    if (d < 0 || d >= n2) throw std::invalid_argument("vehicle: contact DOF " + std::to_string(d) + " out of range");
    if (is_b[d]) throw std::invalid_argument("vehicle: contact DOF " + std::to_string(d) + " listed twice (two wheels on one node?)");
    is_b[d] = 1;
  }
  for (int d = 0; d < n2; ++d)
    if (!is_b[d]) red.i.push_back(d);
  const int ni = static_cast<int>(red.i.size());
  const int nc = static_cast<int>(b.size());
  if (m2 < 0 || m2 > ni)
    throw std::invalid_argument("vehicle.modes: found " + std::to_string(m2) + ", expected 0 <= modes <= " +
                                std::to_string(ni) + " (the vehicle's internal DOFs)");
  red.phiTilde2 = Eigen::MatrixXd::Zero(n2, nc);
  red.phi2n = Eigen::MatrixXd::Zero(n2, m2);
  for (int c = 0; c < nc; ++c) red.phiTilde2(b[c], c) = 1.0;
  if (ni == 0) {
    red.phi2ib.resize(0, nc);
    red.phi2ii.resize(0, 0);
    red.lambda2.resize(0);
    return red;
  }
  // Partitions (Eqs. 26-27). Dense: the internal part of a vehicle model is small; a large
  // vehicle would use a sparse LDLT here (precompute only, not per step).
  const Eigen::MatrixXd K = Eigen::MatrixXd(vehicle.K);
  const Eigen::MatrixXd M = Eigen::MatrixXd(vehicle.M);
  Eigen::MatrixXd Kii(ni, ni), Kib(ni, nc), Mii(ni, ni);
  for (int r = 0; r < ni; ++r) {
    for (int c = 0; c < ni; ++c) {
      Kii(r, c) = K(red.i[r], red.i[c]);
      Mii(r, c) = M(red.i[r], red.i[c]);
    }
    for (int c = 0; c < nc; ++c) Kib(r, c) = K(red.i[r], b[c]);
  }
  Eigen::LDLT<Eigen::MatrixXd> ldlt(Kii);
  const double kscale = Kii.diagonal().cwiseAbs().maxCoeff();
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().cwiseAbs().minCoeff() > 1e-12 * kscale)) {
    throw std::invalid_argument(
        "vehicle: K_2ii (stiffness of the internal DOFs with the contact DOFs held) is singular, expected the "
        "vehicle to be restrained when its wheels are held (Eq. 25); a mechanism or an unconnected mass?");
  }
  red.phi2ib = -ldlt.solve(Kib);  // Eq. (25)
  if (m2 > 0) {
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kii, Mii);  // Eq. (24)
    if (es.info() != Eigen::Success)
      throw std::invalid_argument("vehicle: fixed-interface eigen-solve failed, expected M_2ii positive definite");
    red.lambda2 = es.eigenvalues().head(m2);
    red.phi2ii = es.eigenvectors().leftCols(m2);
  } else {
    red.lambda2.resize(0);
    red.phi2ii.resize(ni, 0);
  }
  // (m2 = 0: phi2n has no columns and no storage; Eigen's row() of it forms an offset from a
  // null pointer, which UBSan reports: skip it.)
  for (int r = 0; r < ni; ++r) {
    red.phiTilde2.row(red.i[r]) = red.phi2ib.row(r);
    if (m2 > 0) red.phi2n.row(red.i[r]) = red.phi2ii.row(r);
  }
  return red;
}

}  // namespace flextrack
