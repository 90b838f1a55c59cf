// SparseCholesky (CHOLMOD supernodal, when compiled in, and Eigen's SimplicialLLT, always: each
// test runs on every backend this build has) and the sparse eigen-solve of lowestModes that
// runs on it, checked against dense Eigen computations.
#include <boost/test/unit_test.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "common/fixtures.hpp"
#include "flextrack/reduction/modal.hpp"
#include "flextrack/linalg/sparse_cholesky.hpp"

using namespace flextrack;
using SpMat = Eigen::SparseMatrix<double>;
namespace {
constexpr double kEps = std::numeric_limits<double>::epsilon();


// Round-off of a Rayleigh quotient p^T K p (lowestModes' Rayleigh-Ritz step forms it):
// w eps |p|^T |K| |p|, w the most nonzeros in a row of K.
double rayleighRoundOff(const SpMat& K, const Eigen::VectorXd& p) {
  int w = 1;
  for (int c = 0; c < K.outerSize(); ++c) w = std::max(w, static_cast<int>(K.col(c).nonZeros()));
  return w * kEps * p.cwiseAbs().dot(K.cwiseAbs() * p.cwiseAbs());
}

SpMat lower(const SpMat& A) { return SpMat(A.triangularView<Eigen::Lower>()); }

std::vector<SparseCholesky::Backend> backends() {
  std::vector<SparseCholesky::Backend> out = {SparseCholesky::Backend::Simplicial};
  if (SparseCholesky::available(SparseCholesky::Backend::Cholmod)) out.push_back(SparseCholesky::Backend::Cholmod);
  return out;
}

/// FLEXTRACK_SPARSE_CHOLESKY for the scope (lowestModes constructs its own SparseCholesky).
struct BackendEnv {
  explicit BackendEnv(SparseCholesky::Backend b) {
    setenv("FLEXTRACK_SPARSE_CHOLESKY", b == SparseCholesky::Backend::Cholmod ? "cholmod" : "simplicial", 1);
  }
  ~BackendEnv() { unsetenv("FLEXTRACK_SPARSE_CHOLESKY"); }
};
}  // namespace

BOOST_AUTO_TEST_CASE(solve_matches_a_dense_cholesky) {
  for (SparseCholesky::Backend be : backends()) {
    const FeModel t = supportedBoxTruss(6);
    const SpMat A = t.K + 1e3 * t.M;
    SparseCholesky chol(be);
    BOOST_TEST_MESSAGE("backend: " << SparseCholesky::name(be));
    BOOST_TEST((chol.backendUsed() == be));
    BOOST_TEST(chol.factorize(lower(A)));
    BOOST_TEST(chol.failedColumn() == -1);
    BOOST_TEST(chol.factorNonZeros() > 0);
    Eigen::VectorXd b(A.rows());
    for (int i = 0; i < b.size(); ++i) b(i) = std::cos(0.7 * i) + 0.2;
    Eigen::VectorXd x = b;
    chol.solveInPlace(x);
    const Eigen::MatrixXd Ad(A);
    const Eigen::VectorXd xd = Ad.llt().solve(b);
    // Both are backward stable: ||x - xd|| <= 2 c n eps cond(A) ||x||; with cond from the dense
    // eigenvalues and c = 4 (a generous constant of the Cholesky backward-error bound).
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Ad).eigenvalues();
    const double cond = ev.maxCoeff() / ev.minCoeff();
    BOOST_TEST((x - xd).norm() <= 8 * A.rows() * kEps * cond * xd.norm());
    // Repeated solves give the same result (workspace reuse).
    Eigen::VectorXd x2 = b;
    chol.solveInPlace(x2);
    BOOST_TEST((x2 - x).norm() == 0.0);
  }
}

BOOST_AUTO_TEST_CASE(a_block_solve_matches_the_column_solves_and_a_dense_cholesky) {
  for (SparseCholesky::Backend be : backends()) {
    const FeModel t = supportedBoxTruss(6);
    const SpMat A = t.K + 1e3 * t.M;
    SparseCholesky chol(be);
    BOOST_TEST_MESSAGE("backend: " << SparseCholesky::name(be));
    BOOST_REQUIRE(chol.factorize(lower(A)));
    const int n = static_cast<int>(A.rows()), p = 5;
    Eigen::MatrixXd B(n, p);
    for (int j = 0; j < p; ++j)
      for (int i = 0; i < n; ++i) B(i, j) = std::cos(0.7 * i + 1.3 * j) + 0.1 * j;
    Eigen::MatrixXd X = B;
    chol.solveBlockInPlace(X);
    const Eigen::MatrixXd Ad(A);
    const Eigen::MatrixXd Xd = Ad.llt().solve(B);
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Ad).eigenvalues();
    const double cond = ev.maxCoeff() / ev.minCoeff();
    for (int j = 0; j < p; ++j) {
      // Against the dense Cholesky: the backward-error bound of the test above, per column.
      BOOST_TEST((X.col(j) - Xd.col(j)).norm() <= 8 * n * kEps * cond * Xd.col(j).norm());
      // Against the single-vector solve after the block one (CHOLMOD reallocates its workspace
      // from p columns to 1): the same triangular solves, so the same result up to the order of
      // the BLAS-3 kernel's sums, again within the backward-error bound.
      Eigen::VectorXd x = B.col(j);
      chol.solveInPlace(x);
      BOOST_TEST((X.col(j) - x).norm() <= 8 * n * kEps * cond * x.norm());
    }
    // A block inside a larger matrix (leading dimension > n) leaves the rest untouched.
    Eigen::MatrixXd big = Eigen::MatrixXd::Constant(n + 3, p, 7.0);
    big.topRows(n) = B;
    chol.solveBlockInPlace(big.topRows(n));
    BOOST_TEST((big.topRows(n) - X).norm() <= 8 * n * kEps * cond * X.norm());
    BOOST_TEST((big.bottomRows(3).array() == 7.0).all());
  }
}

BOOST_AUTO_TEST_CASE(an_indefinite_matrix_is_a_failed_factorisation) {
  for (SparseCholesky::Backend be : backends()) {
    BOOST_TEST_MESSAGE("backend: " << SparseCholesky::name(be));
    const FeModel t = supportedBoxTruss(4);
    SpMat A = t.K;
    // A negative diagonal entry, far beyond round-off: not positive definite.
    A.coeffRef(7, 7) = -std::abs(A.coeff(7, 7));
    SparseCholesky chol(be);
    BOOST_TEST(!chol.factorize(lower(A)));
    BOOST_TEST(!chol.ok());
    BOOST_TEST(chol.failedColumn() >= -1);
    BOOST_TEST(chol.failedColumn() < A.rows());
    Eigen::VectorXd b = Eigen::VectorXd::Ones(A.rows());
    BOOST_CHECK_THROW(chol.solveInPlace(b), std::logic_error);
    // The free (unsupported) truss: K singular, a failed factorisation too.
    const FeModel free = makeBoxTruss(4, 1.0, 1.0, testBeamSection(), testBeamSection(), MassKind::Consistent);
    BOOST_TEST(!chol.factorize(lower(free.K)));
    // ... and the same object factorises a good matrix afterwards.
    BOOST_TEST(chol.factorize(lower(SpMat(t.K + t.M))));
  }
}

BOOST_AUTO_TEST_CASE(the_backend_is_chosen_at_run_time) {
  {
    const BackendEnv env(SparseCholesky::Backend::Simplicial);
    BOOST_TEST((SparseCholesky().backendUsed() == SparseCholesky::Backend::Simplicial));
    BOOST_TEST(std::string(SparseCholesky::backend()) == "Eigen SimplicialLLT (AMD)");
  }
  setenv("FLEXTRACK_SPARSE_CHOLESKY", "umfpack", 1);
  try {
    SparseCholesky s;
    BOOST_FAIL("FLEXTRACK_SPARSE_CHOLESKY=umfpack accepted");
  } catch (const std::invalid_argument& e) {
    BOOST_TEST(std::string(e.what()).find("\"umfpack\", expected \"cholmod\" or \"simplicial\"") != std::string::npos);
  }
  unsetenv("FLEXTRACK_SPARSE_CHOLESKY");
  BOOST_TEST((SparseCholesky().backendUsed() == SparseCholesky::Backend::Cholmod) ==
             SparseCholesky::available(SparseCholesky::Backend::Cholmod));
}

BOOST_AUTO_TEST_CASE(lower_combination_is_the_restricted_lower_triangle) {
  const FeModel t = supportedBoxTruss(3);
  const int n = t.numDofs();
  std::vector<int> keep(n);
  int k = 0;
  for (int i = 0; i < n; ++i) keep[i] = (i % 5 == 2) ? -1 : k++;
  const SpMat C = lowerCombination(t.K, 1.0, t.M, -2.5, keep);
  const Eigen::MatrixXd full = Eigen::MatrixXd(t.K) - 2.5 * Eigen::MatrixXd(t.M);
  BOOST_TEST(C.rows() == k);
  double worst = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (keep[i] < 0 || keep[j] < 0) continue;
      const double want = keep[i] >= keep[j] ? full(i, j) : 0.0;
      // One addition per entry: exact, or one rounding of the sum.
      worst = std::max(worst, std::abs(C.coeff(keep[i], keep[j]) - want) / (std::abs(full(i, j)) + 1e-300));
    }
  BOOST_TEST(worst <= kEps);
}

namespace {
// Dense reference: M x = nu K x through K's dense Cholesky (supported: K positive definite),
// eigenvalues lambda = 1 / nu ascending. Its error for mode j is about n eps nu_max / nu_j =
// n eps lambda_j / lambda_1 relative (the standard symmetric eigenvalue bound on C).
Eigen::VectorXd denseLowest(const FeModel& t, int m) {
  const Eigen::MatrixXd K(t.K), M(t.M);
  const Eigen::LLT<Eigen::MatrixXd> llt(K);
  BOOST_REQUIRE(llt.info() == Eigen::Success);
  Eigen::MatrixXd C = llt.matrixL().solve(M);
  C = llt.matrixL().solve(C.transpose()).eval();
  const Eigen::VectorXd nu = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (C + C.transpose()),
                                                                            Eigen::EigenvaluesOnly)
                                 .eigenvalues();
  Eigen::VectorXd lam(m);
  for (int j = 0; j < m; ++j) lam(j) = 1.0 / nu(nu.size() - 1 - j);
  return lam;
}
}  // namespace

BOOST_AUTO_TEST_CASE(sparse_eigen_solve_matches_a_dense_one) {
  for (SparseCholesky::Backend be : backends()) {
    const BackendEnv env(be);
    BOOST_TEST_MESSAGE("backend: " << SparseCholesky::name(be));
    // 40 bays: 812 DOFs, above lowestModes' dense limit (600), so the Lanczos path runs.
    const FeModel t = supportedBoxTruss(40);
    BOOST_REQUIRE(t.numDofs() > 600);
    const int m = 12;
    const Modes modes = lowestModes(t.K, t.M, m, Eigen::MatrixXd(t.numDofs(), 0));
    const Eigen::VectorXd ref = denseLowest(t, m);
    const int n = t.numDofs();
    for (int j = 0; j < m; ++j) {
      // Lanczos stops at a relative Ritz residual of 1e-12 on 1/lambda (its eigenvalue error is
      // at most that); the Rayleigh-Ritz step then forms phi^T K phi, with the round-off
      // rayleighRoundOff (relative to lambda_j); the dense reference errs by n eps lambda_j /
      // lambda_1 (above), with a factor 4 for the two triangular solves.
      const double tol = 1e-12 + rayleighRoundOff(t.K, modes.phi.col(j)) / ref(j) + 4 * n * kEps * ref(j) / ref(0);
      BOOST_TEST_MESSAGE("mode " << j << ": rel diff " << std::abs(modes.lambda(j) - ref(j)) / ref(j) << " tol " << tol);
      BOOST_TEST(std::abs(modes.lambda(j) - ref(j)) <= tol * ref(j),
                 "mode " << j << ": " << modes.lambda(j) << " vs dense " << ref(j) << " (tol " << tol << ")");
    }
    // Residual of the defining equation, relative to ||K phi|| (Spectra's test): round-off of the
    // Lanczos tolerance, 1e-12, times the condition of the mode (lambda_j / lambda_1).
    for (int j = 0; j < m; ++j) {
      const Eigen::VectorXd p = modes.phi.col(j);
      const Eigen::VectorXd Kp = t.K * p;
      const double res = (Kp - modes.lambda(j) * (t.M * p)).norm() / Kp.norm();
      BOOST_TEST(res <= 1e-6, "mode " << j << " residual " << res);
    }
  }
}

BOOST_AUTO_TEST_CASE(a_free_structure_goes_through_the_held_dof_factorisation) {
  for (SparseCholesky::Backend be : backends()) {
    const BackendEnv env(be);
    BOOST_TEST_MESSAGE("backend: " << SparseCholesky::name(be));
    // The free box truss (6 rigid modes from the geometry): K_ff with 6 held DOFs is factorised,
    // positive definite. Its flexible modes agree with the dense solve of lowestModes on the
    // same model at a size where that one runs (<= 600 DOFs), by the same tolerance.
    const FeModel t = makeBoxTruss(40, 1.0, 1.0, testBeamSection(), testBeamSection(), MassKind::Consistent);
    BOOST_REQUIRE(t.numDofs() > 600);
    const Modes sparse = lowestModes(t, 14);
    BOOST_TEST(sparse.rigid == 6);
    BOOST_TEST(sparse.zero_energy == 0);
    // Dense reference: the generalized problem on the full model, rigid eigenvalues ~0 first.
    const Eigen::MatrixXd K(t.K), M(t.M);
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, M, Eigen::EigenvaluesOnly);
    const Eigen::VectorXd ev = es.eigenvalues();
    const int n = t.numDofs();
    for (int j = 6; j < 14; ++j) {
      // K-M solve (no Cholesky of a singular K): error n eps lambda_max relative to lambda_j.
      const double tol = 1e-12 + rayleighRoundOff(t.K, sparse.phi.col(j)) / ev(j) + 4 * n * kEps * ev(n - 1) / ev(j);
      BOOST_TEST_MESSAGE("free mode " << j << ": rel diff " << std::abs(sparse.lambda(j) - ev(j)) / ev(j) << " tol " << tol);
      BOOST_TEST(std::abs(sparse.lambda(j) - ev(j)) <= tol * ev(j),
                 "mode " << j << ": " << sparse.lambda(j) << " vs " << ev(j) << " tol " << tol);
    }
  }
}
