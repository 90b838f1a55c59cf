#pragma once
/// @file
/// Model reduction of the two bodies (paper, Sec. III-B-2).
///  - Body 1: lowest m1 M-normalised modes, Eqs. (19)-(20); a free structure's rigid-body
///    modes are kept (K singular: shift-and-invert about a negative shift).
///  - Body 2: boundary (contact) coordinates kept, Eq. (23); fixed-interface modes, Eq. (24);
///    constraint modes phi_2ib = -K_2ii^-1 K_2ib, Eq. (25).

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "flextrack/fe_model.hpp"

namespace flextrack {

/// Lowest eigenpairs of K x = lambda M x (M SPD, K symmetric PSD).
struct Modes {
  Eigen::VectorXd lambda;  ///< eigenvalues omega^2 [rad^2/s^2], ascending (rigid ones ~ 0)
  Eigen::MatrixXd phi;     ///< n x m, phi^T M phi = I
  int rigid = 0;           ///< number with omega below the rigid-mode threshold
  Eigen::VectorXd omega() const { return lambda.cwiseMax(0.0).cwiseSqrt(); }
};

/// Lowest m modes. Dense (Eigen GeneralizedSelfAdjointEigenSolver) for small n, else
/// Spectra's SymGEigsShiftSolver in shift-and-invert mode about `shift` (negative, so that
/// K - shift M is positive definite even with rigid-body modes). A mode counts as rigid when
/// omega < rigid_tol * omega_max_computed.
/// @throws std::invalid_argument if m < 1 or m > n; std::runtime_error if the solver fails.
Modes lowestModes(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M,
                  int m, double rigid_tol = 1e-6);

/// Body-2 reduction with boundary coordinates retained (Eqs. 23-25).
struct VehicleReduction {
  std::vector<int> b;        ///< body-2 DOF indices of the contact set (q_2b), wheel-major
  std::vector<int> i;        ///< the internal DOFs (q_2i), ascending
  Eigen::MatrixXd phi2ib;    ///< n_2i x n_c, Eq. (25)
  Eigen::MatrixXd phi2ii;    ///< n_2i x m_2, Eq. (24), phi2ii^T M_2ii phi2ii = I
  Eigen::VectorXd lambda2;   ///< m_2 fixed-interface eigenvalues
  /// phi~_2 = [phi2ib; I] and phi_2n = [phi2ii; 0] scattered to the body-2 DOF order (n_2 rows).
  Eigen::MatrixXd phiTilde2;  ///< n_2 x n_c
  Eigen::MatrixXd phi2n;      ///< n_2 x m_2
};

/// Reduce body 2 keeping the DOFs `b`. m2 <= n_2i; m2 = 0 keeps only the constraint modes
/// (a rigid vehicle or one whose internal dynamics are negligible). n_2i = 0 (point masses)
/// is allowed. @throws std::invalid_argument naming the vehicle if K_2ii is singular (the
/// vehicle must be restrained when its contact DOFs are held, READING_NOTES) or m2 > n_2i.
VehicleReduction reduceVehicle(const FeModel& vehicle, const std::vector<int>& b, int m2);

}  // namespace flextrack
