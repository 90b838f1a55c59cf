#pragma once
/// @file
/// Model reduction of the two bodies (paper, Sec. III-B-2).
///  - Body 1: lowest m1 M-normalised modes, Eqs. (19)-(20); a free structure's rigid-body
///    modes (counted from the geometry, rigid_body.hpp) are kept and the flexible modes are
///    computed on their M-orthogonal complement.
///  - Body 2: boundary (contact) coordinates kept, Eq. (23); fixed-interface modes, Eq. (24);
///    constraint modes phi_2ib = -K_2ii^-1 K_2ib, Eq. (25).

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <string>
#include <vector>

#include "flextrack/fe/fe_model.hpp"
#include "flextrack/reduction/mode_check.hpp"

namespace flextrack {

/// Lowest eigenpairs of K x = lambda M x (M SPD, K symmetric PSD).
struct Modes {
  Eigen::VectorXd lambda;  ///< eigenvalues omega^2 [rad^2/s^2], ascending (rigid ones exactly 0)
  Eigen::MatrixXd phi;     ///< n x m, phi^T M phi = I
  /// The first `rigid` columns of phi span rigid-body motions (lambda exactly 0): the count
  /// given to lowestModes (from the geometry, rigidBodyModes), never read off the eigenvalues.
  int rigid = 0;
  /// Modes after the rigid ones (set to lambda = 0) that are not rigid motions but have zero
  /// energy, a mechanism. When the element data say what K is made of
  /// (FeModel::element_stiffness): every element moves rigidly under them (their energy being
  /// within the round-off of the eigen-solve or of K's entries). Otherwise: their strain energy
  /// phi^T K phi (evaluated exactly) is within the round-off of K's entries,
  /// lambda_roundoff / w (docs/theory.md, "Body reductions": mechanisms and round-off).
  int zero_energy = 0;
  /// Per mode, how far two estimates of its lambda disagree [rad^2/s^2]: the eigenvalue of the
  /// factorised shift-invert operator (the Lanczos Ritz value 1 / theta + sigma) and the
  /// Rayleigh quotient phi^T K phi of the final Rayleigh-Ritz step, which is stored in lambda.
  /// In a well-conditioned model they agree to round-off; on the lowest modes of a long,
  /// slender one both carry the round-off of K in double precision (about eps times the top
  /// of the spectrum) and spread apart: lambda_spread(j) / lambda(j) measures (from below)
  /// how little the model knows mode j (modeRoundoffNotes, plausibility.hpp). 0 for the rigid
  /// modes; empty when not measured (the dense solve of a small model, n <= 600, which is
  /// backward stable; modal input; modes read back).
  Eigen::VectorXd lambda_spread;
  /// Per mode, the round-off floor of its Rayleigh quotient phi^T K phi [rad^2/s^2] in double
  /// precision: w eps || phi o (|K| |phi|) ||_2 (w the most nonzeros of a column of K; 0 for
  /// the rigid modes). The zero-energy test evaluates phi^T K phi exactly instead and takes
  /// this over w, the round-off of K's entries (mechanism_check.cpp). Every evaluation of K phi in double precision cancels
  /// to about this level, so lambda_roundoff(j) / lambda(j) bounds how well the model knows
  /// mode j. Measured on pinned beams against the closed form (tests/reduction/mode_roundoff_test.cpp):
  /// 4.6x to 550x the actual error of lambda_1 while below 1 % (the large factors on slender
  /// beams), and of the error's order beyond (0.27x to 2.1x on deep beams with very short
  /// elements, whose lambda_1 was off by 27 % and 138 %), while lambda_spread fell 3.7x to 550x
  /// below the error there. Empty when not known (modal input).
  Eigen::VectorXd lambda_roundoff;
  std::string rigid_source;  ///< how `rigid` was found, for reports
  /// Index of the first flexible mode (== lambda.size() if none was computed).
  int firstFlexible() const { return rigid + zero_energy; }
  Eigen::VectorXd omega() const { return lambda.cwiseMax(0.0).cwiseSqrt(); }
};

/// A structure given by its modes instead of K and M (modal input, scene structure type
/// "modal", scene_modal.cpp): what the reduced model needs of body 1. The rows of phi are the
/// DOFs of a partial mesh (rail nodes, probes, loaded nodes), M-normalised.
struct GivenModes {
  Modes modes;                        ///< lambda ascending, phi (n_rows x m), rigid count
  Eigen::MatrixXd rigid_projections;  ///< m x 6, phi^T M r (as ReducedModel::phi1MRigid)
  Eigen::MatrixXd gravity_load;       ///< m x 3, phi^T F_k: F_k the load of +1 m/s^2 along axis k
};

/// Lowest m modes when the rigid-body modes are known: `rigid` (n x r, any basis of them,
/// K rigid = 0 to round-off) are returned first with lambda = 0, and the m - r flexible modes
/// are computed on their M-orthogonal complement (deflated, so nothing is classified by a
/// threshold and the lowest flexible modes keep their accuracy on fine meshes). Dense
/// (Eigen) for small n, else a block shift-and-invert Lanczos (Spectra's single-vector one as
/// its fallback, or with FLEXTRACK_EIGENSOLVER=spectra; docs/theory.md) about 0 with r DOFs held to
/// make the factorised block nonsingular (docs/theory.md, "Rigid-body modes"). Modes beyond
/// the rigid ones with zero energy are counted in zero_energy (a mechanism).
/// @param m number of modes, 1 <= m <= n; r > m returns m rigid modes.
/// @param geometry the model K belongs to, or null: when its K holds its elements' stiffness
///   (FeModel::element_stiffness, n DOFs), a mode whose energy K's entries cannot resolve is a
///   mechanism only if every element moves rigidly under it; otherwise its lambda is its exact
///   Rayleigh quotient (docs/theory.md, "Body reductions").
/// @throws std::invalid_argument if m < 1 or m > n, the sizes disagree, K has a negative
///   eigenvalue beyond round-off, or (with geometry) a mode deforms the elements but K's
///   entries give it no positive energy; std::runtime_error if the solver fails.
Modes lowestModes(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M, int m,
                  const Eigen::Ref<const Eigen::MatrixXd>& rigid, const FeModel* geometry = nullptr);

/// Lowest m modes of a body: lowestModes(K, M, m, rigidBodyModes(model).basis, &model), with
/// Modes::rigid_source telling how the rigid count was found.
Modes lowestModes(const FeModel& model, int m);

/// A 64-bit fingerprint of K and M (sizes, sparsity pattern and values, bit for bit), to tell
/// whether modes solved earlier belong to these matrices. One pass over their nonzeros.
std::uint64_t matrixFingerprint(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M);

/// The lowest modes of a structure solved before its ReducedModel is built (the scene reader's
/// mechanism check solves them anyway; ModelSpec::structure_solved), with the fingerprint of
/// the K and M they were solved for: at 1e6 DOFs a second solve costs a factorisation and a
/// Lanczos run (docs/benchmarks.md).
struct SolvedModes {
  Modes modes;                   ///< lowestModes(model, k) for some k
  std::uint64_t fingerprint = 0; ///< matrixFingerprint(model.K, model.M)
};

/// The first m of `modes` (m <= modes.lambda.size()): what lowestModes(model, m) returns but
/// for the solver's tolerance (the Lanczos ran for more vectors).
Modes leadingModes(const Modes& modes, int m);

/// Body-2 reduction with boundary coordinates retained (Eqs. 23-25).
struct VehicleReduction {
  /// body-2 DOF index of each contact coordinate (q_2b), wheel-major; -1 for a wheel component
  /// left free (Wheel::constrained): that DOF is internal and its columns of phi2ib, phi~2 are 0
  std::vector<int> b;
  std::vector<int> i;        ///< the internal DOFs (q_2i), ascending
  Eigen::MatrixXd phi2ib;    ///< n_2i x n_c, Eq. (25)
  Eigen::MatrixXd phi2ii;    ///< n_2i x m_2, Eq. (24), phi2ii^T M_2ii phi2ii = I
  Eigen::VectorXd lambda2;   ///< m_2 fixed-interface eigenvalues
  /// phi~_2 = [phi2ib; I] and phi_2n = [phi2ii; 0] scattered to the body-2 DOF order (n_2 rows).
  Eigen::MatrixXd phiTilde2;  ///< n_2 x n_c
  Eigen::MatrixXd phi2n;      ///< n_2 x m_2
};

/// Reduce body 2 keeping the DOFs `b` (an entry -1: a contact coordinate that is not
/// constrained, kept as a zero column so that the n_c layout stays wheel-major). m2 <= n_2i; m2 = 0 keeps only the constraint modes
/// (a rigid vehicle or one whose internal dynamics are negligible). n_2i = 0 (point masses)
/// is allowed. @throws std::invalid_argument naming the vehicle if K_2ii is singular (the
/// vehicle must be restrained when its contact DOFs are held, docs/theory.md "Body reductions") or m2 > n_2i.
VehicleReduction reduceVehicle(const FeModel& vehicle, const std::vector<int>& b, int m2);

}  // namespace flextrack
