// Tests of fe_model.hpp: beam element matrices, beam generator, supports and helpers.
// Every check is against an independent computation (closed forms, Gauss quadrature of the
// shape functions, rigid-body kinematics); each tolerance is derived where it is used.
#include <boost/test/unit_test.hpp>

#include "common/fixtures.hpp"
#include "flextrack/fe/fe_model.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

using namespace flextrack;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

BeamSection section3d() {
  BeamSection s = testBeamSection();
  s.Iy = 5e-6;  // different from Iz so that the two bending planes are told apart
  s.J = 1.2e-5;
  s.G = 26e9;
  return s;
}

// Generalized eigenvalues of (K, M), ascending.
Eigen::VectorXd eigenvalues(const FeModel& m) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(m.K), Eigen::MatrixXd(m.M),
                                                                Eigen::EigenvaluesOnly);
  BOOST_REQUIRE(es.info() == Eigen::Success);
  return es.eigenvalues();
}

// Cubic Hermite shape functions on xi in [0, 1] for an element of length l, DOFs (v1, v1', v2, v2').
Eigen::Vector4d hermite(double xi, double l) {
  return {1 - 3 * xi * xi + 2 * xi * xi * xi, l * (xi - 2 * xi * xi + xi * xi * xi),
          3 * xi * xi - 2 * xi * xi * xi, l * (-xi * xi + xi * xi * xi)};
}
Eigen::Vector4d hermiteDdx2(double xi, double l) {
  return Eigen::Vector4d(-6 + 12 * xi, l * (-4 + 6 * xi), 6 - 12 * xi, l * (-2 + 6 * xi)) / (l * l);
}

// 4-point Gauss-Legendre on [0, 1]: exact for polynomials of degree <= 7 (the mass integrand
// H_i H_j is degree 6).
const double kGaussX[4] = {0.5 - 0.5 * 0.8611363115940526, 0.5 - 0.5 * 0.3399810435848563,
                           0.5 + 0.5 * 0.3399810435848563, 0.5 + 0.5 * 0.8611363115940526};
const double kGaussW[4] = {0.5 * 0.3478548451374538, 0.5 * 0.6521451548625461,
                           0.5 * 0.6521451548625461, 0.5 * 0.3478548451374538};

double relMaxDiff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

}  // namespace

BOOST_AUTO_TEST_CASE(planar_element_matches_quadrature_of_shape_functions) {
  // One free-free element along x: its global matrices are the element matrices.
  const BeamSection s = testBeamSection();
  const double l = 2.5, m = s.rho * s.A;
  const FeModel model = makeBeam(2, l, 1, s, MassKind::Consistent, BeamEnds::FreeFree);
  // Independent: interpolation u = linear, v = Hermite with v' = theta_z; M = int m N^T N,
  // K = int EA N_u'^T N_u' + EI N_v''^T N_v''.
  Eigen::MatrixXd Mq = Eigen::MatrixXd::Zero(6, 6), Kq = Eigen::MatrixXd::Zero(6, 6);
  for (int g = 0; g < 4; ++g) {
    const double xi = kGaussX[g], w = kGaussW[g] * l;
    Eigen::Matrix<double, 2, 6> N = Eigen::Matrix<double, 2, 6>::Zero();
    N(0, 0) = 1 - xi;
    N(0, 3) = xi;
    const Eigen::Vector4d H = hermite(xi, l), B = hermiteDdx2(xi, l);
    Eigen::Matrix<double, 1, 6> Bu = Eigen::Matrix<double, 1, 6>::Zero(), Bv = Bu;
    Bu(0) = -1 / l;
    Bu(3) = 1 / l;
    const int iv[4] = {1, 2, 4, 5};
    for (int k = 0; k < 4; ++k) {
      N(1, iv[k]) = H(k);
      Bv(iv[k]) = B(k);
    }
    Mq += w * m * N.transpose() * N;
    Kq += w * (s.E * s.A * Bu.transpose() * Bu + s.E * s.Iz * Bv.transpose() * Bv);
  }
  // Both are sums of O(10) terms of the size of the largest entry: 1e-13 relative is ~500 eps.
  BOOST_TEST(relMaxDiff(Eigen::MatrixXd(model.M), Mq) < 1e-13);
  BOOST_TEST(relMaxDiff(Eigen::MatrixXd(model.K), Kq) < 1e-13);
}

BOOST_AUTO_TEST_CASE(spatial_element_matches_quadrature_with_sign_convention) {
  // Element along x: v' = +theta_z, w' = -theta_y, twist linear (fe_model.hpp, and the
  // reading notes on Eq. 71).
  const BeamSection s = section3d();
  const double l = 1.7, m = s.rho * s.A, Ip = s.rho * (s.Iy + s.Iz);
  const FeModel model = makeBeam(3, l, 1, s, MassKind::Consistent, BeamEnds::FreeFree);
  Eigen::MatrixXd Mq = Eigen::MatrixXd::Zero(12, 12), Kq = Eigen::MatrixXd::Zero(12, 12);
  for (int g = 0; g < 4; ++g) {
    const double xi = kGaussX[g], w = kGaussW[g] * l;
    // Rows: u, v, w, twist; columns: (Ux Uy Uz Rx Ry Rz) of node a then node b.
    Eigen::Matrix<double, 4, 12> N = Eigen::Matrix<double, 4, 12>::Zero();
    Eigen::Matrix<double, 4, 12> B = Eigen::Matrix<double, 4, 12>::Zero();  // u', v'', w'', twist'
    N(0, 0) = 1 - xi, N(0, 6) = xi, B(0, 0) = -1 / l, B(0, 6) = 1 / l;
    N(3, 3) = 1 - xi, N(3, 9) = xi, B(3, 3) = -1 / l, B(3, 9) = 1 / l;
    const Eigen::Vector4d H = hermite(xi, l), H2 = hermiteDdx2(xi, l);
    const int v_dof[4] = {1, 5, 7, 11};
    const int w_dof[4] = {2, 4, 8, 10};
    const double w_sign[4] = {1, -1, 1, -1};  // w = H1 w1 + H2 (-theta_y1) + ...
    for (int k = 0; k < 4; ++k) {
      N(1, v_dof[k]) = H(k), B(1, v_dof[k]) = H2(k);
      N(2, w_dof[k]) = w_sign[k] * H(k), B(2, w_dof[k]) = w_sign[k] * H2(k);
    }
    const Eigen::Vector4d mass(m, m, m, Ip), stiff(s.E * s.A, s.E * s.Iz, s.E * s.Iy, s.G * s.J);
    Mq += w * N.transpose() * mass.asDiagonal() * N;
    Kq += w * B.transpose() * stiff.asDiagonal() * B;
  }
  BOOST_TEST(relMaxDiff(Eigen::MatrixXd(model.M), Mq) < 1e-13);  // as in the planar case
  BOOST_TEST(relMaxDiff(Eigen::MatrixXd(model.K), Kq) < 1e-13);
}

BOOST_AUTO_TEST_CASE(pinned_beam_frequencies_converge_as_h4) {
  // Closed form omega_n = (n pi / L)^2 sqrt(EI / (rho A)). For Hermite elements with
  // consistent mass the leading frequency error is omega_h / omega - 1 = (k h)^4 / 1440 with
  // k = n pi / L (Rayleigh-Ritz: from above). The next term is O((k h)^6), i.e. a relative
  // change of that leading term of order (k h)^2 <= (3 pi / 20)^2 = 0.22 times a small
  // coefficient (~0.03 observed), so 5% of the leading term covers it. Round-off: the dense
  // solver gives eigenvalues to ~eps lambda_max absolute; 100 eps lambda_max / lambda_n is
  // added (relative error of omega is half that of lambda).
  const int N = 20;
  const FeModel beam = testBeam2d(N);
  const BeamSection s = testBeamSection();
  const double L = 10;
  const Eigen::VectorXd lambda = eigenvalues(beam);
  for (int n = 1; n <= 3; ++n) {
    const double exact = std::pow(n * M_PI / L, 2) * std::sqrt(s.E * s.Iz / (s.rho * s.A));
    const double omega = std::sqrt(lambda(n - 1));
    const double kh = n * M_PI / N;
    const double leading = std::pow(kh, 4) / 1440;
    const double roundoff = 100 * kEps * lambda(lambda.size() - 1) / lambda(n - 1);
    BOOST_TEST_CONTEXT("mode " << n << " omega " << omega << " exact " << exact) {
      BOOST_TEST(std::abs(omega / exact - 1 - leading) <= 0.05 * leading + roundoff);
    }
  }
}

BOOST_AUTO_TEST_CASE(lumped_beam_frequencies_converge_as_h2_from_below) {
  // HRZ lumping: the error is O(h^2). Halving h divides it by 4 up to the next order,
  // a relative O((k h)^2) = (pi/20)^2 = 2.5% change: ratio in [3.9, 4.1].
  const BeamSection s = testBeamSection();
  const double exact = std::pow(M_PI / 10, 2) * std::sqrt(s.E * s.Iz / (s.rho * s.A));
  double err[2];
  for (int k = 0; k < 2; ++k) {
    const FeModel b = makeBeam(2, 10, 20 << k, s, MassKind::Lumped, BeamEnds::PinnedPinned);
    err[k] = std::sqrt(eigenvalues(b)(0)) / exact - 1;
    BOOST_TEST(err[k] < 0);  // lumped rotary inertia below consistent: frequency from below
  }
  BOOST_TEST(err[0] / err[1] > 3.9);
  BOOST_TEST(err[0] / err[1] < 4.1);
}

BOOST_AUTO_TEST_CASE(lumped_mass_is_diagonal_positive_hrz) {
  const BeamSection s = section3d();
  const double L = 6, h = L / 6, m = s.rho * s.A, Ip = s.rho * (s.Iy + s.Iz);
  for (int dim : {2, 3}) {
    const FeModel b = makeBeam(dim, L, 6, s, MassKind::Lumped, BeamEnds::FreeFree);
    const Eigen::MatrixXd M(b.M);
    BOOST_TEST((M - Eigen::MatrixXd(M.diagonal().asDiagonal())).cwiseAbs().maxCoeff() == 0.0);
    BOOST_TEST(M.diagonal().minCoeff() > 0);
    // HRZ by hand at an interior node (two elements meet): translations m h, bending
    // rotations 2 m h^3 / 78, torsion Ip h. Sums of two terms: exact to 2 eps.
    const int k = 3;
    for (int c = 0; c < dim; ++c) BOOST_TEST(M(b.dof(k, c), b.dof(k, c)) == m * h, boost::test_tools::tolerance(4 * kEps));
    BOOST_TEST(M(b.dof(k, Rz), b.dof(k, Rz)) == 2 * m * h * h * h / 78, boost::test_tools::tolerance(4 * kEps));
    if (dim == 3) {
      BOOST_TEST(M(b.dof(k, Ry), b.dof(k, Ry)) == 2 * m * h * h * h / 78, boost::test_tools::tolerance(4 * kEps));
      BOOST_TEST(M(b.dof(k, Rx), b.dof(k, Rx)) == Ip * h, boost::test_tools::tolerance(4 * kEps));
    }
  }
  // Skewed 3D member: translations stay diagonal (isotropic), rotations form a positive
  // definite 3x3 block per node, no translation-rotation coupling.
  const FeModel b = makeBeam(3, L, 6, s, MassKind::Lumped, BeamEnds::FreeFree, Eigen::Vector3d::Zero(),
                             Eigen::Vector3d(1, 2, -0.5));
  const Eigen::MatrixXd M(b.M);
  for (int k = 0; k < b.numNodes(); ++k) {
    Eigen::Matrix3d rot;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        rot(i, j) = M(b.dof(k, 3 + i), b.dof(k, 3 + j));
        // translations: diagonal to round-off of R^T (aI) R, 4 eps of m h
        if (i != j) BOOST_TEST(std::abs(M(b.dof(k, i), b.dof(k, j))) < 4 * kEps * m * h);
        BOOST_TEST(M(b.dof(k, i), b.dof(k, 3 + j)) == 0.0);
      }
    }
    BOOST_TEST(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(rot).eigenvalues().minCoeff() > 0);
  }
}

BOOST_AUTO_TEST_CASE(total_mass_is_rho_a_l) {
  // r^T M r for a rigid unit translation r is the mass of the body: rho A L + added mass L.
  // A sum of ~100 positive terms: relative round-off <= 100 eps; 1e-13 allows it.
  BeamSection s = section3d();
  s.added_mass_per_length = 3.5;
  const double L = 7.3, expected = (s.rho * s.A + 3.5) * L;
  for (int dim : {2, 3})
    for (MassKind mk : {MassKind::Consistent, MassKind::Lumped})
      for (const Eigen::Vector3d& dir : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.3, -0.8, dim == 3 ? 0.5 : 0)}) {
        const FeModel b = makeBeam(dim, L, 9, s, mk, BeamEnds::FreeFree, Eigen::Vector3d(1, 2, 0), dir);
        for (int c = 0; c < dim; ++c) {
          Eigen::VectorXd r = Eigen::VectorXd::Zero(b.numDofs());
          for (int k = 0; k < b.numNodes(); ++k) r(b.dof(k, c)) = 1;
          BOOST_TEST(r.dot(b.M * r) == expected, boost::test_tools::tolerance(1e-13));
          // rigid_load is M r of the unsupported model: the same here (free-free)
          BOOST_TEST(b.rigid_load.col(c).sum() == expected, boost::test_tools::tolerance(1e-13));
        }
      }
}

BOOST_AUTO_TEST_CASE(cantilever_tip_load_is_exact) {
  // Hermite elements reproduce the cubic deflection of a tip-loaded cantilever exactly:
  // tip deflection P L^3 / (3 EI), tip rotation P L^2 / (2 EI), axial P L / (EA).
  // Round-off of the dense solve: relative error <= kappa(K) eps (kappa from the eigenvalues
  // of K), times 10 for the accumulation in the factorization.
  const BeamSection s = testBeamSection();
  const double L = 4, P = 1e3;
  const FeModel b = makeBeam(2, L, 10, s, MassKind::Consistent, BeamEnds::ClampedFree);
  const Eigen::MatrixXd K(b.K);
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K).eigenvalues();
  const double tol = 10 * kEps * ev.maxCoeff() / ev.minCoeff();
  Eigen::VectorXd F = Eigen::VectorXd::Zero(b.numDofs());
  F(b.dof(10, Uy)) = P;
  F(b.dof(10, Ux)) = P;
  const Eigen::VectorXd u = K.ldlt().solve(F);
  BOOST_TEST(u(b.dof(10, Uy)) == P * L * L * L / (3 * s.E * s.Iz), boost::test_tools::tolerance(tol));
  BOOST_TEST(u(b.dof(10, Rz)) == P * L * L / (2 * s.E * s.Iz), boost::test_tools::tolerance(tol));
  BOOST_TEST(u(b.dof(10, Ux)) == P * L / (s.E * s.A), boost::test_tools::tolerance(tol));
  // midpoint: v(x) = P x^2 (3L - x) / (6 EI) at x = L/2 (node 5)
  BOOST_TEST(u(b.dof(5, Uy)) == P * 0.25 * L * L * 2.5 * L / (6 * s.E * s.Iz), boost::test_tools::tolerance(tol));
}

BOOST_AUTO_TEST_CASE(skewed_spatial_cantilever_follows_local_frame) {
  // Skewed axis d; local frame by the documented convention: y = z x d / |z x d|, z = d x y.
  // Loads along local y, local z, the axis, and a torque about the axis; expected tip
  // motions: P L^3/(3 E Iz) along y with rotation +P L^2/(2 E Iz) about z; P L^3/(3 E Iy)
  // along z with rotation -P L^2/(2 E Iy) about y (w' = -theta_y); P L/(EA); T L/(GJ).
  const BeamSection s = section3d();
  const double L = 3, P = 500, T = 200;
  const Eigen::Vector3d d = Eigen::Vector3d(1, 2, -0.7).normalized();
  const Eigen::Vector3d ey = Eigen::Vector3d::UnitZ().cross(d).normalized(), ez = d.cross(ey);
  const FeModel b = makeBeam(3, L, 8, s, MassKind::Consistent, BeamEnds::ClampedFree,
                             Eigen::Vector3d(0.5, -1, 2), d);
  const Eigen::MatrixXd K(b.K);
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K).eigenvalues();
  const double tol = 10 * kEps * ev.maxCoeff() / ev.minCoeff();  // as in the planar case
  auto tip = [&](const Eigen::Vector3d& f, const Eigen::Vector3d& moment) {
    Eigen::VectorXd F = Eigen::VectorXd::Zero(b.numDofs());
    for (int c = 0; c < 3; ++c) {
      F(b.dof(8, c)) = f(c);
      F(b.dof(8, 3 + c)) = moment(c);
    }
    const Eigen::VectorXd u = K.ldlt().solve(F);
    Eigen::Matrix<double, 6, 1> out;
    for (int c = 0; c < 6; ++c) out(c) = u(b.dof(8, c));
    return out;
  };
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  auto check = [&](const Eigen::Matrix<double, 6, 1>& got, const Eigen::Vector3d& disp, const Eigen::Vector3d& rot) {
    const double scale = std::max(disp.norm(), rot.norm() * L);
    BOOST_TEST((got.head<3>() - disp).norm() <= tol * scale);
    BOOST_TEST((got.tail<3>() - rot).norm() * L <= tol * scale);
  };
  check(tip(P * ey, zero), P * L * L * L / (3 * s.E * s.Iz) * ey, P * L * L / (2 * s.E * s.Iz) * ez);
  check(tip(P * ez, zero), P * L * L * L / (3 * s.E * s.Iy) * ez, -P * L * L / (2 * s.E * s.Iy) * ey);
  check(tip(P * d, zero), P * L / (s.E * s.A) * d, zero);
  check(tip(zero, T * d), zero, T * L / (s.G * s.J) * d);
}

BOOST_AUTO_TEST_CASE(free_free_beams_have_exact_rigid_body_modes) {
  // K r = 0 for r = rigid translation or rotation (u = w x (x - x0), theta = w). Round-off:
  // each entry of K r is a sum of a few terms of size |K|_max |r|_max that cancel: 100 eps.
  // Eigenvalue count: rigid eigenvalues are round-off, |lambda| <= 1000 eps lambda_max; the
  // first flexible one is (4.730 / L)^4 EI / (rho A) to 1e-3 (4 elements per wavelength and
  // more: (k h)^4 / 720 < 1e-4).
  const BeamSection s = section3d();
  const double L = 5;
  for (int dim : {2, 3}) {
    const Eigen::Vector3d dir = dim == 2 ? Eigen::Vector3d(0.6, 0.8, 0) : Eigen::Vector3d(0.2, -0.4, 0.9);
    const FeModel b = makeBeam(dim, L, 12, s, MassKind::Consistent, BeamEnds::FreeFree, Eigen::Vector3d(1, 1, 0), dir);
    const Eigen::MatrixXd K(b.K);
    const int nrigid = dim == 2 ? 3 : 6;
    for (int mode = 0; mode < nrigid; ++mode) {
      Eigen::VectorXd r = Eigen::VectorXd::Zero(b.numDofs());
      for (int k = 0; k < b.numNodes(); ++k) {
        const Eigen::Vector3d x = b.nodes.row(k).transpose();
        Eigen::Vector3d u = Eigen::Vector3d::Zero(), th = Eigen::Vector3d::Zero();
        if (dim == 2) {
          if (mode < 2) u(mode) = 1;
          else th = Eigen::Vector3d::UnitZ(), u = th.cross(x);
        } else {
          if (mode < 3) u(mode) = 1;
          else th = Eigen::Vector3d::Unit(mode - 3), u = th.cross(x);
        }
        for (int c = 0; c < 6; ++c)
          if (b.dof(k, c) >= 0) r(b.dof(k, c)) = c < 3 ? u(c) : th(c - 3);
      }
      BOOST_TEST((K * r).cwiseAbs().maxCoeff() <= 100 * kEps * K.cwiseAbs().maxCoeff() * r.cwiseAbs().maxCoeff());
    }
    const Eigen::VectorXd lambda = eigenvalues(b);
    const double lmax = lambda(lambda.size() - 1);
    for (int i = 0; i < nrigid; ++i) BOOST_TEST(std::abs(lambda(i)) <= 1000 * kEps * lmax);
    const double I = dim == 2 ? s.Iz : std::min(s.Iy, s.Iz);
    const double flex = std::pow(4.730040745 / L, 4) * s.E * I / (s.rho * s.A);
    BOOST_TEST(lambda(nrigid) == flex, boost::test_tools::tolerance(1e-3));
  }
}

BOOST_AUTO_TEST_CASE(skewed_spatial_beam_has_the_frequencies_of_one_along_x) {
  // The spectrum is invariant under a rigid rotation of the whole beam. Tolerance: eigenvalue
  // round-off 1000 eps lambda_max absolute, relative to lambda_i.
  const BeamSection s = section3d();
  for (BeamEnds ends : {BeamEnds::FreeFree, BeamEnds::ClampedFree, BeamEnds::ClampedClamped})
    for (MassKind mk : {MassKind::Consistent, MassKind::Lumped}) {
      const Eigen::VectorXd a = eigenvalues(makeBeam(3, 6, 10, s, mk, ends));
      const Eigen::VectorXd b = eigenvalues(makeBeam(3, 6, 10, s, mk, ends, Eigen::Vector3d(3, -2, 1),
                                                     Eigen::Vector3d(-0.3, 0.5, 0.81)));
      BOOST_REQUIRE_EQUAL(a.size(), b.size());
      const double lmax = a(a.size() - 1);
      const int first = ends == BeamEnds::FreeFree ? 6 : 0;
      for (int i = first; i < first + 20; ++i)
        BOOST_TEST(std::abs(a(i) - b(i)) <= 1000 * kEps * lmax, "eigenvalue " << i << ": " << a(i) << " vs " << b(i));
    }
  // Pinned 3D beam along y: frequencies of both bending planes, (pi/L)^2 sqrt(EI/(rho A))
  // with Iy and Iz, 20 elements: error (pi/20)^4/1440 = 4.2e-7 plus round-off, within 1e-6.
  const FeModel py = makeBeam(3, 10, 20, s, MassKind::Consistent, BeamEnds::PinnedPinned,
                              Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY());
  const Eigen::VectorXd l = eigenvalues(py);
  BOOST_TEST(l(0) > 0);  // no rigid mode left: torsion is restrained at node 0
  const double k2 = std::pow(M_PI / 10, 2);
  BOOST_TEST(std::sqrt(l(0)) == k2 * std::sqrt(s.E * s.Iy / (s.rho * s.A)), boost::test_tools::tolerance(1e-6));
  BOOST_TEST(std::sqrt(l(1)) == k2 * std::sqrt(s.E * s.Iz / (s.rho * s.A)), boost::test_tools::tolerance(1e-6));
}

BOOST_AUTO_TEST_CASE(pinned_supports_are_the_documented_dofs) {
  const FeModel b2 = testBeam2d(4);
  BOOST_TEST(b2.numDofs() == 5 * 3 - 3);
  BOOST_TEST(b2.dof(0, Ux) == -1);
  BOOST_TEST(b2.dof(0, Uy) == -1);
  BOOST_TEST(b2.dof(0, Rz) >= 0);
  BOOST_TEST(b2.dof(4, Ux) >= 0);  // roller
  BOOST_TEST(b2.dof(4, Uy) == -1);
  // Along -y: the roller frees Uy (the axis) at the last node and fixes Ux.
  const FeModel by = makeBeam(2, 10, 4, testBeamSection(), MassKind::Consistent, BeamEnds::PinnedPinned,
                              Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitY());
  BOOST_TEST(by.dof(0, Ux) == -1);
  BOOST_TEST(by.dof(0, Uy) == -1);
  BOOST_TEST(by.dof(4, Ux) == -1);
  BOOST_TEST(by.dof(4, Uy) >= 0);
  BOOST_TEST(by.nodes(4, 1) == -10.0);
  const FeModel b3 = makeBeam(3, 10, 4, section3d(), MassKind::Consistent, BeamEnds::PinnedPinned);
  BOOST_TEST(b3.numDofs() == 5 * 6 - 6);
  for (int c : {Ux, Uy, Uz, Rx}) BOOST_TEST(b3.dof(0, c) == -1);
  for (int c : {Ry, Rz}) BOOST_TEST(b3.dof(0, c) >= 0);
  for (int c : {Uy, Uz}) BOOST_TEST(b3.dof(4, c) == -1);
  for (int c : {Ux, Rx, Ry, Rz}) BOOST_TEST(b3.dof(4, c) >= 0);
}

BOOST_AUTO_TEST_CASE(self_weight_deflection_of_pinned_beam_is_exact_at_nodes) {
  // Work-equivalent loads on Hermite elements give exact nodal deflections for any load:
  // midspan 5 w L^4 / (384 EI), w = rho A g. This needs the consistent-mass share of the
  // supported DOFs (rigid_load); M alone would lose it. Tolerance: kappa(K) eps as above.
  const BeamSection s = testBeamSection();
  const double g = 9.81, L = 10, w = s.rho * s.A * g;
  const FeModel b = testBeam2d(20);
  const Eigen::VectorXd F = gravityLoad(b, Eigen::Vector3d(0, -g, 0));
  const Eigen::MatrixXd K(b.K);
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K).eigenvalues();
  const double tol = 10 * kEps * ev.maxCoeff() / ev.minCoeff();
  const Eigen::VectorXd u = K.ldlt().solve(F);
  BOOST_TEST(u(b.dof(10, Uy)) == -5 * w * std::pow(L, 4) / (384 * s.E * s.Iz), boost::test_tools::tolerance(tol));
  // end slope w L^3 / (24 EI)
  BOOST_TEST(u(b.dof(0, Rz)) == -w * std::pow(L, 3) / (24 * s.E * s.Iz), boost::test_tools::tolerance(tol));

  // 3D, beam along x, weight along -z bends about y: 5 w L^4 / (384 E Iy).
  const BeamSection s3 = section3d();
  const FeModel b3 = makeBeam(3, L, 20, s3, MassKind::Consistent, BeamEnds::PinnedPinned);
  const Eigen::MatrixXd K3(b3.K);
  const Eigen::VectorXd ev3 = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K3).eigenvalues();
  const Eigen::VectorXd u3 = K3.ldlt().solve(gravityLoad(b3, Eigen::Vector3d(0, 0, -g)));
  BOOST_TEST(u3(b3.dof(10, Uz)) == -5 * w * std::pow(L, 4) / (384 * s3.E * s3.Iy),
             boost::test_tools::tolerance(10 * kEps * ev3.maxCoeff() / ev3.minCoeff()));

  // Without rigid_load gravityLoad falls back to M r; on a free-free model both agree.
  FeModel ff = makeBeam(2, L, 7, s, MassKind::Consistent, BeamEnds::FreeFree);
  const Eigen::VectorXd a = gravityLoad(ff, Eigen::Vector3d(1, -g, 0));
  ff.rigid_load.resize(0, 3);
  const Eigen::VectorXd c = gravityLoad(ff, Eigen::Vector3d(1, -g, 0));
  BOOST_TEST((a - c).cwiseAbs().maxCoeff() <= 10 * kEps * a.cwiseAbs().maxCoeff());
  BOOST_CHECK_THROW(gravityLoad(ff, Eigen::Vector3d(0, 0, 1)), std::invalid_argument);
  BOOST_CHECK_THROW(gravityLoad(ff, Eigen::Vector3d(NAN, 0, 0)), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(apply_supports_matches_generated_supports) {
  const BeamSection s = testBeamSection();
  FeModel free = makeBeam(2, 5, 6, s, MassKind::Consistent, BeamEnds::FreeFree);
  const FeModel clamped = makeBeam(2, 5, 6, s, MassKind::Consistent, BeamEnds::ClampedFree);
  free.D = Eigen::SparseMatrix<double>(0.01 * free.K);
  applySupports(free, {Support{0, {true, true, false, false, false, true}}});
  BOOST_TEST(free.numDofs() == clamped.numDofs());
  BOOST_TEST((Eigen::MatrixXd(free.K) - Eigen::MatrixXd(clamped.K)).cwiseAbs().maxCoeff() == 0.0);
  BOOST_TEST((Eigen::MatrixXd(free.M) - Eigen::MatrixXd(clamped.M)).cwiseAbs().maxCoeff() == 0.0);
  BOOST_TEST((Eigen::MatrixXd(*free.D) - 0.01 * Eigen::MatrixXd(clamped.K)).cwiseAbs().maxCoeff() == 0.0);
  BOOST_TEST((free.dof - clamped.dof).cwiseAbs().maxCoeff() == 0);
  BOOST_TEST(free.rigid_load.rows() == free.numDofs());
  BOOST_CHECK_THROW(applySupports(free, {Support{7, {}}}), std::invalid_argument);
  BOOST_CHECK_THROW(applySupports(free, {Support{-1, {}}}), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(nodal_mass_translational_dofs_and_point_masses) {
  FeModel b = testBeam2d(4);
  const double before = b.M.coeff(b.dof(2, Uy), b.dof(2, Uy));
  const double rz = b.M.coeff(b.dof(2, Rz), b.dof(2, Rz));
  addNodalMass(b, 2, 50.0, 3.0);
  BOOST_TEST(b.M.coeff(b.dof(2, Uy), b.dof(2, Uy)) == before + 50.0);
  BOOST_TEST(b.M.coeff(b.dof(2, Rz), b.dof(2, Rz)) == rz + 3.0);
  const Eigen::VectorXd F = gravityLoad(b, Eigen::Vector3d(0, -1, 0));
  // total vertical load on free DOFs = weight share away from the supports + 50 (ends lose
  // half an element each, plus the consistent share kept by rigid_load).
  FeModel ref = testBeam2d(4);
  const Eigen::VectorXd F0 = gravityLoad(ref, Eigen::Vector3d(0, -1, 0));
  BOOST_TEST(F(b.dof(2, Uy)) - F0(ref.dof(2, Uy)) == -50.0, boost::test_tools::tolerance(1e-14));
  addNodalMass(b, 0, 10.0);  // fixed translations at node 0: nothing to add there
  BOOST_CHECK_THROW(addNodalMass(b, 5, 1.0), std::invalid_argument);
  BOOST_CHECK_THROW(addNodalMass(b, 1, -1.0), std::invalid_argument);

  const std::vector<int> t = translationalDofs(b, {1, 3});
  BOOST_TEST(t == (std::vector<int>{b.dof(1, Ux), b.dof(1, Uy), b.dof(3, Ux), b.dof(3, Uy)}));
  BOOST_CHECK_THROW(translationalDofs(b, {0}), std::invalid_argument);  // pinned node
  BOOST_CHECK_THROW(translationalDofs(b, {9}), std::invalid_argument);

  const FeModel p = makePointMass(3, 7.5, Eigen::Vector3d(1, 2, 3));
  BOOST_TEST(p.numDofs() == 3);
  BOOST_TEST((Eigen::MatrixXd(p.M) - 7.5 * Eigen::MatrixXd::Identity(3, 3)).norm() == 0.0);
  BOOST_TEST(p.K.rows() == 3);
  BOOST_TEST(p.K.nonZeros() == 0);
  BOOST_TEST(translationalDofs(p, {0}) == (std::vector<int>{0, 1, 2}));
  BOOST_TEST((gravityLoad(p, Eigen::Vector3d(0, 0, -9.81)) - Eigen::Vector3d(0, 0, -7.5 * 9.81)).norm() == 0.0);
  BOOST_CHECK_THROW(makePointMass(2, 1.0, Eigen::Vector3d(0, 0, 1)), std::invalid_argument);
  BOOST_CHECK_THROW(makePointMass(3, 0.0, Eigen::Vector3d::Zero()), std::invalid_argument);
  BOOST_CHECK_THROW(makePointMass(4, 1.0, Eigen::Vector3d::Zero()), std::invalid_argument);

  Eigen::MatrixX3d pos(2, 3);
  pos << 0, 0, 0, 2, 0, 0;
  const FeModel w = makeWheelSet(2, Eigen::Vector2d(3, 4), pos);
  BOOST_TEST(w.numDofs() == 4);
  BOOST_TEST(w.dof(1, Uy) == 3);
  BOOST_TEST(w.M.coeff(3, 3) == 4.0);
  BOOST_TEST(w.M.coeff(0, 0) == 3.0);
  BOOST_CHECK_THROW(makeWheelSet(2, Eigen::Vector3d(1, 1, 1), pos), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(make_beam_rejects_bad_input) {
  const BeamSection s = section3d();
  BOOST_CHECK_THROW(makeBeam(2, 0, 4, s, MassKind::Consistent, BeamEnds::FreeFree), std::invalid_argument);
  BOOST_CHECK_THROW(makeBeam(2, 1, 0, s, MassKind::Consistent, BeamEnds::FreeFree), std::invalid_argument);
  BOOST_CHECK_THROW(makeBeam(1, 1, 2, s, MassKind::Consistent, BeamEnds::FreeFree), std::invalid_argument);
  BeamSection bad = s;
  bad.E = -1;
  BOOST_CHECK_THROW(makeBeam(2, 1, 2, bad, MassKind::Consistent, BeamEnds::FreeFree), std::invalid_argument);
  bad = s;
  bad.J = 0;  // needed in 3D only
  BOOST_CHECK_NO_THROW(makeBeam(2, 1, 2, bad, MassKind::Consistent, BeamEnds::FreeFree));
  BOOST_CHECK_THROW(makeBeam(3, 1, 2, bad, MassKind::Consistent, BeamEnds::FreeFree), std::invalid_argument);
  BOOST_CHECK_THROW(makeBeam(2, 1, 2, s, MassKind::Consistent, BeamEnds::FreeFree, Eigen::Vector3d::Zero(),
                             Eigen::Vector3d(1, 0, 1)),
                    std::invalid_argument);
  BOOST_CHECK_THROW(makeBeam(3, 1, 2, s, MassKind::Consistent, BeamEnds::FreeFree, Eigen::Vector3d::Zero(),
                             Eigen::Vector3d::Zero()),
                    std::invalid_argument);
  BOOST_CHECK_THROW(makeBeam(3, 1, 2, s, MassKind::Consistent, BeamEnds::PinnedPinned, Eigen::Vector3d::Zero(),
                             Eigen::Vector3d(1, 1, 0)),
                    std::invalid_argument);
  try {
    makeBeam(2, -3, 4, s, MassKind::Consistent, BeamEnds::FreeFree);
  } catch (const std::invalid_argument& e) {
    BOOST_TEST(std::string(e.what()).find("-3") != std::string::npos);  // names the value
  }
  // Repeated calls give identical matrices.
  const FeModel a = makeBeam(3, 2, 3, s, MassKind::Lumped, BeamEnds::FreeFree, Eigen::Vector3d::Zero(),
                             Eigen::Vector3d(1, 1, 1));
  const FeModel b = makeBeam(3, 2, 3, s, MassKind::Lumped, BeamEnds::FreeFree, Eigen::Vector3d::Zero(),
                             Eigen::Vector3d(1, 1, 1));
  BOOST_TEST((Eigen::MatrixXd(a.K) - Eigen::MatrixXd(b.K)).norm() == 0.0);
}
