// The block shift-invert Lanczos of the body-1 eigen-solve (lib/src/linalg/block_lanczos.hpp): its
// block sparse product against Eigen's, its eigenpairs against a dense solve (independent) and
// against Spectra's single-vector Lanczos (the path it replaces), with and without restarts,
// for several block sizes; and the residual of the defining equation K x = lambda M x.
#include <boost/test/unit_test.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "linalg/block_lanczos.hpp"
#include "common/fixtures.hpp"
#include "flextrack/reduction/modal.hpp"
#include "flextrack/linalg/sparse_cholesky.hpp"

using namespace flextrack;
using SpMat = Eigen::SparseMatrix<double>;
namespace {
constexpr double kEps = std::numeric_limits<double>::epsilon();


// All eigenvalues of K x = lambda M x, ascending, by the dense K-M solve: errors of order
// n eps lambda_max (the tests below compare the lowest ones only where that is small).
Eigen::VectorXd denseEigenvalues(const FeModel& t) {
  const Eigen::MatrixXd K(t.K), M(t.M);
  return Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>(K, M, Eigen::EigenvaluesOnly).eigenvalues();
}

/// An environment variable for the scope.
struct Env {
  Env(const char* name, const char* value) : name_(name) { setenv(name, value, 1); }
  ~Env() { unsetenv(name_); }
  const char* name_;
};
}  // namespace

BOOST_AUTO_TEST_CASE(the_block_product_is_the_sparse_product) {
  const FeModel t = supportedBoxTruss(6);
  const int n = t.numDofs(), p = 7;
  Eigen::MatrixXd X(n, p);
  for (int j = 0; j < p; ++j)
    for (int i = 0; i < n; ++i) X(i, j) = std::sin(0.3 * i + 2.1 * j) - 0.2;
  Eigen::MatrixXd Y = Eigen::MatrixXd::Constant(n, p, 99.0);  // overwritten, not accumulated
  sparseTimesBlock(t.K, X, Y);
  const Eigen::MatrixXd ref = t.K * X;
  // Each entry is a sum of at most w products; orders may differ: w eps (|K| |X|)_ij.
  int w = 1;
  for (int c = 0; c < t.K.outerSize(); ++c) w = std::max(w, static_cast<int>(t.K.col(c).nonZeros()));
  const Eigen::MatrixXd bound = w * kEps * (SpMat(t.K.cwiseAbs()) * X.cwiseAbs());
  BOOST_TEST(((Y - ref).cwiseAbs().array() <= bound.array()).all());
}

// blockLanczos on Op = K^-1 M (sigma = 0; K positive definite on the supported truss):
// theta = 1 / lambda against the dense eigenvalues, for block sizes 1, 3, 8 and a basis so
// small that the thick restart must run.
BOOST_AUTO_TEST_CASE(block_lanczos_finds_the_dense_eigenvalues) {
  const FeModel t = supportedBoxTruss(40);  // 812 DOFs
  const int n = t.numDofs(), nev = 12;
  const Eigen::VectorXd ev = denseEigenvalues(t);
  SparseCholesky chol;
  BOOST_REQUIRE(chol.factorize(SpMat(t.K.triangularView<Eigen::Lower>())));
  auto op = [&chol](Eigen::MatrixXd& MV, Eigen::MatrixXd& W) {
    W = MV;
    chol.solveBlockInPlace(W);
  };
  struct Case {
    int p, ncv;
    bool restarts;
  };
  for (const Case c : {Case{1, 2 * nev + 1, false}, Case{3, 2 * nev + 3, false}, Case{8, 3 * nev + 8, false},
                       Case{4, nev + 8, true}}) {
    const Eigen::MatrixXd start = startBlock(n, c.p);
    const BlockLanczosResult r = blockLanczos(t.M, op, start, nev, c.ncv, 1e-12, 200);
    BOOST_TEST_MESSAGE("p " << c.p << " ncv " << c.ncv << ": " << r.solves << " solves, " << r.restarts
                            << " restarts, max residual " << r.max_residual);
    BOOST_REQUIRE(r.converged);
    BOOST_TEST(r.max_residual <= 1e-12);
    if (c.restarts) BOOST_TEST(r.restarts > 0);
    BOOST_REQUIRE(r.theta.size() == nev);
    BOOST_REQUIRE(r.vectors.cols() == nev);
    // M-orthonormal Ritz vectors (Q is, to the 1e-10 check of each block's orthonormalisation;
    // round-off of the n-term products is ~n eps = 2e-13).
    const Eigen::MatrixXd G = r.vectors.transpose() * (t.M * r.vectors) - Eigen::MatrixXd::Identity(nev, nev);
    BOOST_TEST(G.cwiseAbs().maxCoeff() <= 1e-10);
    for (int j = 0; j < nev; ++j) {
      // Ritz value: within the residual (1e-12 theta) of an eigenvalue of Op; the dense K-M
      // solve errs by about n eps lambda_max relative to lambda_j (factor 4 for its two
      // triangular solves, as in sparse_cholesky_test).
      const double lam = 1.0 / r.theta(j);
      const double tol = 1e-12 + 4 * n * kEps * ev(n - 1) / ev(j);
      BOOST_TEST(std::abs(lam - ev(j)) <= tol * ev(j), "p " << c.p << " mode " << j << ": " << lam << " vs " << ev(j));
      // Residual of K x = lambda M x for the Ritz pair, relative to ||K x||: the operator
      // residual is M-norm 1e-12 theta; through K (norm ||K||) it becomes at most
      // 1e-12 ||K|| / lambda_j relative, i.e. the condition lambda_max / lambda_j times 1e-12.
      const Eigen::VectorXd x = r.vectors.col(j);
      const Eigen::VectorXd Kx = t.K * x;
      const double res = (Kx - lam * (t.M * x)).norm() / Kx.norm();
      BOOST_TEST(res <= 1e-12 * ev(n - 1) / ev(j), "p " << c.p << " mode " << j << " residual " << res);
    }
  }
}

// lowestModes with the block method (the default) against Spectra's path on the same model:
// the same eigenvalues and the same mode subspace; and a free structure (6 rigid modes,
// deflated, 6 held DOFs) against the dense solve.
BOOST_AUTO_TEST_CASE(lowest_modes_block_and_spectra_agree) {
  const FeModel t = supportedBoxTruss(60);  // 1212 DOFs
  const int n = t.numDofs(), m = 20;
  const Eigen::VectorXd ev = denseEigenvalues(t);
  Modes spectra, block;
  {
    const Env env("FLEXTRACK_EIGENSOLVER", "spectra");
    spectra = lowestModes(t.K, t.M, m, Eigen::MatrixXd(n, 0));
    BOOST_TEST(!lastSparseSolve().block);
  }
  const Eigen::VectorXd spectra_ritz = lastSparseSolve().ritz_lambda;
  BOOST_REQUIRE(spectra_ritz.size() == m);
  {
  }
  for (const char* p : {"1", "5", "8"}) {
    const Env bs("FLEXTRACK_LANCZOS_BLOCK", p);
    lastSparseSolve() = SparseSolveInfo{};
    block = lowestModes(t.K, t.M, m, Eigen::MatrixXd(n, 0));
    BOOST_TEST_MESSAGE("p " << p << ": " << lastSparseSolve().solves << " solves, " << lastSparseSolve().restarts
                            << " restarts");
    BOOST_TEST(lastSparseSolve().block);  // not the Spectra fallback
    // The two Lanczos' Ritz values: each within 1e-12 relative of an eigenvalue (its
    // convergence test), so within 2e-12 of each other; 1e-11 for the round-off of 1 / theta.
    const Eigen::VectorXd ritz = lastSparseSolve().ritz_lambda;
    BOOST_REQUIRE(ritz.size() == m);
    for (int j = 0; j < m; ++j)
      BOOST_TEST(std::abs(ritz(j) - spectra_ritz(j)) <= 1e-11 * spectra_ritz(j),
                 "p " << p << " Ritz value " << j << ": block " << ritz(j) << " spectra " << spectra_ritz(j));
    for (int j = 0; j < m; ++j) {
      // Both converge to 1e-12 relative on 1/lambda; the Rayleigh-Ritz step leaves round-off
      // of w eps |phi|^T |K| |phi| / lambda (<= 1e-11 here, printed by sparse_cholesky_test).
      const double d = std::abs(block.lambda(j) - spectra.lambda(j)) / spectra.lambda(j);
      BOOST_TEST(d <= 1e-10, "p " << p << " mode " << j << ": block " << block.lambda(j) << " spectra "
                                   << spectra.lambda(j) << " (dense " << ev(j) << ")");
    }
    // Same subspace: the singular values of block.phi^T M spectra.phi (m x m) are the cosines
    // of the principal angles. Each basis is within sin(angle) <= r / gap of the exact one
    // (Davis-Kahan), r = 1e-12 theta_1 the largest residual, gap = theta_m - theta_{m+1}
    // relative to theta_1 here ~ (1/ev(m-1) - 1/ev(m)) ev(0); cos >= 1 - (2 r / gap)^2 / 2,
    // plus the orthonormality round-off 1e-10.
    const double gap = (1.0 / ev(m - 1) - 1.0 / ev(m)) * ev(0);
    const double sin_bound = 2 * 1e-12 / gap;
    const Eigen::MatrixXd C = block.phi.transpose() * (t.M * spectra.phi);
    const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(C).singularValues();
    BOOST_TEST_MESSAGE("p " << p << ": smallest cosine 1 - " << 1 - s.minCoeff() << " (gap " << gap << ")");
    BOOST_TEST(s.minCoeff() >= 1 - 0.5 * sin_bound * sin_bound - 1e-10);
  }
  // A free truss: the rigid modes are deflated and K_ff has 6 held DOFs.
  const FeModel f = makeBoxTruss(40, 1.0, 1.0, testBeamSection(), testBeamSection(), MassKind::Consistent);
  lastSparseSolve() = SparseSolveInfo{};
  const Modes fm = lowestModes(f, 14);
  BOOST_TEST(lastSparseSolve().block);
  BOOST_TEST(fm.rigid == 6);
  const Eigen::VectorXd fev = denseEigenvalues(f);
  const int nf = f.numDofs();
  for (int j = 6; j < 14; ++j) {
    // As sparse_cholesky_test's free truss: the dense K-M solve errs by n eps lambda_max.
    const double tol = 1e-12 + 4 * nf * kEps * fev(nf - 1) / fev(j);
    BOOST_TEST(std::abs(fm.lambda(j) - fev(j)) <= tol * fev(j), "free mode " << j << ": " << fm.lambda(j) << " vs "
                                                                              << fev(j));
  }
}

BOOST_AUTO_TEST_CASE(a_bad_method_or_block_size_is_an_error_naming_the_variable) {
  {
    const Env env("FLEXTRACK_EIGENSOLVER", "arpack");
    BOOST_CHECK_EXCEPTION(eigenMethod(), std::invalid_argument, [](const std::invalid_argument& e) {
      return std::string(e.what()).find("FLEXTRACK_EIGENSOLVER: found \"arpack\"") != std::string::npos;
    });
  }
  for (const char* v : {"0", "65", "4x"}) {
    const Env env("FLEXTRACK_LANCZOS_BLOCK", v);
    BOOST_CHECK_EXCEPTION(lanczosBlockSize(), std::invalid_argument, [v](const std::invalid_argument& e) {
      return std::string(e.what()).find(std::string("FLEXTRACK_LANCZOS_BLOCK: found \"") + v + "\"") !=
             std::string::npos;
    });
  }
  BOOST_TEST(lanczosBlockSize() == 4);
  BOOST_TEST((eigenMethod() == EigenMethod::Block));
}
