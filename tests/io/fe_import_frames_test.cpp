// NASTRAN local coordinate systems (CORD1R/C/S, CORD2R/C/S; GRID CP and CD) in the DMIG reader
// (lib/src/io/nastran_coords.cpp, the rotation in fe_labelled.cpp):
//   - positions and DOF axes of grids in chained rectangular, cylindrical and spherical systems
//     against values worked out by hand (rational rotations: cos = 0.8, sin = 0.6),
//   - the planar beam and the 3D box truss written in local systems (positions in CP, K, M and
//     the PAX load along the CD axes) against the built-in models they came from: matrices,
//     modes, crossing,
//   - bad systems: an undefined RID, a cycle, coincident or colinear points, a grid on the axis
//     of its cylindrical CD, a missing continuation, a duplicate id, a CORD1 system as a RID,
//     a rotated grid without all its components; each error names the file, line and card.

#include <boost/test/unit_test.hpp>

#include <Eigen/Geometry>
#include <cstring>

#include "io/nastran_coords.hpp"
#include "common/fe_import_common.hpp"

using namespace fe_import;
using flextrack::detail::NastranGrid;
using flextrack::detail::readNastranGrids;

namespace {

std::map<long long, NastranGrid> grids(const std::string& name, const std::string& text) {
  const std::string path = tempDir() + name;
  writeFile(path, text);
  return readNastranGrids({path});
}

std::string gridsError(const std::string& name, const std::string& text) {
  try {
    grids(name, text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// Exact to the round-off of a few products and normalisations of short decimals (0.8, 0.6):
// 1e-15 of the coordinates (|x| <= 13 here).
constexpr double kTight = 1e-14;

void checkVector(const Eigen::Vector3d& got, const Eigen::Vector3d& expected, const std::string& what) {
  BOOST_TEST_MESSAGE(what << ": " << got.transpose() << " (expected " << expected.transpose() << ")");
  BOOST_TEST((got - expected).norm() <= kTight, what);
}

}  // namespace

// System 1: rectangular, origin (1, 2, 0), x axis along (4, 3, 0): e_x = (0.8, 0.6, 0),
// e_y = (-0.6, 0.8, 0), e_z = (0, 0, 1). System 2: cylindrical on system 1 (RID 1, the same
// axes). System 3: spherical with RID 2, its points in cylindrical coordinates: A = origin of
// 2, B = (0, 0, 1) on its z axis, C = (R 1, theta 90, Z 0) = e_y of 1, so e_x3 = (-0.6, 0.8, 0),
// e_y3 = e_z x e_x3 = (-0.8, -0.6, 0). System 4: CORD1C by grids 21 (0, 0, 0), 22 (0, 0, 2),
// 23 (0, 3, 0): e_x = (0, 1, 0), e_y = (-1, 0, 0), e_z = (0, 0, 1); system 5 on the same card
// (cylindrical too) by 23, 21, 22: origin (0, 3, 0), e_z = (0, -1, 0), e_y = e_z x (0, -3, 2) /
// 2 = (-1, 0, 0), e_x = (0, 0, 1).
BOOST_AUTO_TEST_CASE(positions_and_axes_in_chained_systems) {
  const auto g = grids("frames.bdf",
                       "$ coordinate systems worked out by hand (fe_import_frames_test)\n"
                       "BEGIN BULK\n"
                       "GRID    11      1       5.      10.     2.\n"
                       "CORD2S  3       2       0.      0.      0.      0.      0.      1.\n"
                       "        1.      90.     0.\n"
                       "GRID,12,2,5.,90.,1.,2\n"
                       "CORD2C* 2               1               0.              0.\n"
                       "*       0.              0.              0.              1.\n"
                       "*       1.              0.              0.\n"
                       "CORD2R  1               1.      2.      0.      1.      2.      1.\n"
                       "+       5.      5.      0.\n"
                       "GRID    13      3       2.      90.     90.     3\n"
                       "GRID    21              0.      0.      0.\n"
                       "GRID    22              0.      0.      2.\n"
                       "GRID    23              0.      3.      0.\n"
                       "CORD1C  4       21      22      23      5       23      21      22\n"
                       "GRID    14      4       1.      90.     3.      4\n"
                       "GRID    15      5       2.      90.     1.      1\n"
                       "ENDDATA\n");
  // 11 in 1: (1, 2, 0) + 5 e_x + 10 e_y + 2 e_z.
  checkVector(g.at(11).x, {-1, 13, 2}, "GRID 11 (CP 1)");
  BOOST_TEST(g.at(11).cd == 0);
  BOOST_TEST((g.at(11).axes - Eigen::Matrix3d::Identity()).norm() == 0);
  // 12 in 2 at (R 5, theta 90, Z 1): (1, 2, 0) + 5 e_y + e_z; CD 2: u_r = e_y, u_theta = -e_x.
  checkVector(g.at(12).x, {-2, 6, 1}, "GRID 12 (CP 2)");
  checkVector(g.at(12).axes.col(0), {-0.6, 0.8, 0}, "GRID 12 u_r");
  checkVector(g.at(12).axes.col(1), {-0.8, -0.6, 0}, "GRID 12 u_theta");
  checkVector(g.at(12).axes.col(2), {0, 0, 1}, "GRID 12 u_z");
  // 13 in 3 at (R 2, theta 90, phi 90): (1, 2, 0) + 2 e_y3; CD 3 there: u_r = e_y3,
  // u_theta = (cos theta cos phi, cos theta sin phi, -sin theta) = -e_z, u_phi = -e_x3.
  checkVector(g.at(13).x, {-0.6, 0.8, 0}, "GRID 13 (CP 3)");
  checkVector(g.at(13).axes.col(0), {-0.8, -0.6, 0}, "GRID 13 u_r");
  checkVector(g.at(13).axes.col(1), {0, 0, -1}, "GRID 13 u_theta");
  checkVector(g.at(13).axes.col(2), {0.6, -0.8, 0}, "GRID 13 u_phi");
  // 14 in 4 at (R 1, theta 90, Z 3): e_y + 3 e_z = (-1, 0, 3); u_r = e_y, u_theta = -e_x.
  checkVector(g.at(14).x, {-1, 0, 3}, "GRID 14 (CP 4)");
  checkVector(g.at(14).axes.col(0), {-1, 0, 0}, "GRID 14 u_r");
  checkVector(g.at(14).axes.col(1), {0, -1, 0}, "GRID 14 u_theta");
  // 15 in 5 (cylindrical: the card is a CORD1C) at (R 2, theta 90, Z 1): (0, 3, 0) + 2 e_y +
  // e_z; CD 1: system 1's axes.
  checkVector(g.at(15).x, {-2, 2, 0}, "GRID 15 (CP 5)");
  checkVector(g.at(15).axes.col(0), {0.8, 0.6, 0}, "GRID 15 e_x of CD 1");
  checkVector(g.at(15).axes.col(1), {-0.6, 0.8, 0}, "GRID 15 e_y of CD 1");
}

// A spherical position off the axes: (R 2, theta 60, phi 30) in the basic-aligned system 6 at
// the origin: 2 (sin 60 cos 30, sin 60 sin 30, cos 60) = (1.5, sqrt(3) / 2, 1).
BOOST_AUTO_TEST_CASE(spherical_position_off_the_axes) {
  const auto g = grids("sph.bdf",
                       "CORD2S  6               0.      0.      0.      0.      0.      1.\n"
                       "        1.      0.      0.\n"
                       "GRID    1       6       2.      60.     30.     6\n");
  checkVector(g.at(1).x, {1.5, std::sqrt(3.0) / 2, 1}, "GRID 1 (CP 6)");
  // u_theta = (cos 60 cos 30, cos 60 sin 30, -sin 60), u_phi = (-sin 30, cos 30, 0).
  checkVector(g.at(1).axes.col(1), {0.5 * std::sqrt(3.0) / 2, 0.25, -std::sqrt(3.0) / 2}, "GRID 1 u_theta");
  checkVector(g.at(1).axes.col(2), {-0.5, std::sqrt(3.0) / 2, 0}, "GRID 1 u_phi");
  BOOST_TEST(std::abs(g.at(1).axes.determinant() - 1) <= kTight);
}

// The worked example of docs/scene-format.md ("Local coordinate systems"), in 8-column fields:
// the position to 1.5e-4 m, the sum of the roundings: R = 30.2655 m to 5e-5 m; theta to
// 0.5e-4 deg, 30.27 m x 0.5e-4 x pi / 180 = 2.6e-5 m; system 1's x axis through C =
// (10.86603, -29.5), rounded by 4.6e-6 at 1 m from A: 2.3e-6 rad (the component across
// C - A), 30.27 m x 2.3e-6 = 7e-5 m.
BOOST_AUTO_TEST_CASE(worked_example_of_the_scene_format) {
  const auto g = grids("doc.bdf",
                       "CORD2R         1             10.    -30.      0.     10.    -30.      1.\n"
                       "        10.86603   -29.5      0.\n"
                       "CORD2C         2       1      0.      0.      0.      0.      0.      1.\n"
                       "              1.      0.      0.\n"
                       "GRID        1004       2 30.2655 67.5946      0.       2\n");
  BOOST_TEST((g.at(1004).x - Eigen::Vector3d(6, 0, 0)).norm() <= 1.5e-4);
  // The direction from the axis (10, -30) to the grid, (-4, 30) / |(-4, 30)|, to the 1.5e-4 m
  // of the position over R (5e-6) plus the 2.3e-6 rad of system 1's axes: 7.3e-6; u_theta a
  // quarter turn on.
  const Eigen::Vector3d ur = Eigen::Vector3d(-4, 30, 0).normalized();
  BOOST_TEST((g.at(1004).axes.col(0) - ur).norm() <= 7.3e-6);
  BOOST_TEST((g.at(1004).axes.col(1) - Eigen::Vector3d(-ur(1), ur(0), 0)).norm() <= 7.3e-6);
  BOOST_TEST_MESSAGE("u_r = " << g.at(1004).axes.col(0).transpose());
}

BOOST_AUTO_TEST_CASE(bad_coordinate_systems_name_file_line_and_card) {
  struct Case {
    std::string text, expect;
    int line;
  } cases[] = {
      {"CORD2R  7       9       0.      0.      0.      0.      0.      1.\n        1.      0.      0.\n"
       "GRID    1       7       1.      2.      3.\n",
       "CORD2R card: CORD2R 7 RID 9: coordinate system 9 is not defined; no CORD1R/C/S or CORD2R/C/S card", 1},
      {"GRID    1       5       1.      2.      3.\n", "GRID 1 CP 5: coordinate system 5 is not defined", 1},
      {"GRID    1               1.      2.      3.      5\n", "GRID 1 CD 5: coordinate system 5 is not defined", 1},
      {"CORD2R  7       8       0.      0.      0.      0.      0.      1.\n        1.      0.      0.\n"
       "CORD2C  8       7       0.      0.      0.      0.      0.      1.\n        1.      0.      0.\n",
       "CORD2C card: CORD2C 8 RID 7 closes a cycle of definitions: CORD2R 7 (", 3},
      {"CORD1R  7       31      32      33\nGRID    31      7       0.      0.      0.\n"
       "GRID    32              0.      0.      1.\nGRID    33              1.      0.      0.\n",
       "GRID card: GRID 31 CP 7 closes a cycle of definitions: CORD1R 7 (", 2},
      {"CORD2R  7               1.      2.      3.      1.      2.      3.\n        1.      0.      0.\n",
       "CORD2R card: CORD2R 7: two of the points A, B, C coincide", 1},
      {"CORD2R  7               0.      0.      0.      0.      0.      1.\n        0.      0.      5.\n",
       "CORD2R 7: the points A, B, C are colinear", 1},
      {"GRID    1               0.      0.      0.\nGRID    2               1.      1.      1.\n"
       "GRID    3               2.      2.      2.\nCORD1S  7       1       2       3\n",
       "CORD1S 7: the grids G1, G2, G3 are colinear", 4},
      {"CORD2C  7               0.      0.      0.      0.      0.      1.\n        1.      0.      0.\n"
       "GRID    1               0.      0.      4.      7\n",
       "GRID 1 lies on the z axis of its displacement system CORD2C 7", 3},
      {"CORD2R  7               0.      0.      0.      0.      0.      1.\n",
       "CORD2R 7 has no continuation with C1 C2 C3", 1},
      {"CORD2R  7               0.      0.      0.      0.      0.      1.\n        1.      0.      0.\n"
       "CORD2C  7               0.      0.      0.      0.      0.      1.\n        1.      0.      0.\n",
       "coordinate system 7 is defined again (first by CORD2R 7 in ", 3},
      {"GRID    1               0.      0.      0.\nGRID    2               0.      0.      1.\n"
       "GRID    3               1.      0.      0.\nCORD1R  7       1       2       3\n"
       "CORD2R  8       7       0.      0.      0.      0.      0.      1.\n        1.      0.      0.\n",
       "CORD2R 8: RID 7 is CORD1R 7, defined by grid points; NASTRAN does not accept a CORD1 system", 5},
      {"CORD1R  7       1       2       1\n", "CORD1R 7: grids G1, G2, G3 (1, 2, 1) are not three different grids", 1},
      {"GRID    1               0.      0.      0.      -1\n", "GRID 1 has CD = -1 (a fluid grid point)", 1},
  };
  int k = 0;
  for (const Case& c : cases) {
    const std::string name = "bad_" + std::to_string(++k) + ".bdf";
    const std::string e = gridsError(name, c.text);
    BOOST_TEST_MESSAGE(e);
    BOOST_TEST(contains(e, tempDir() + name + ":line " + std::to_string(c.line) + ": "), name);
    BOOST_TEST(contains(e, c.expect), name);
  }
}

// ---------------------------------------------------------------- models in local systems

namespace {

// A coordinate system as the test defines it: basic = o + R rect(local coordinates).
struct Frame {
  int id;
  char kind;  // 'R', 'C', 'S'
  int rid;    // the system its points are written in (0 or a Frame of the list before it)
  Eigen::Vector3d o;
  Eigen::Matrix3d R;
};

const double kDeg = 180 / 3.14159265358979323846;

// The coordinates of basic point p in frame f (rectangular to cylindrical or spherical by
// atan2: the inverse of what the reader computes, by other formulas).
Eigen::Vector3d coordinatesIn(const Frame& f, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = f.R.transpose() * (p - f.o);
  const double rho = std::hypot(q(0), q(1));
  if (f.kind == 'C') return {rho, std::atan2(q(1), q(0)) * kDeg, q(2)};
  if (f.kind == 'S') return {q.norm(), std::atan2(rho, q(2)) * kDeg, std::atan2(q(1), q(0)) * kDeg};
  return q;
}

// The DOF directions of frame f at basic point p: the textbook unit vectors, each checked (to
// 1e-6) against the direction in which the position moves when that coordinate grows (central
// differences of the forward map): an independent check of their signs and order.
Eigen::Matrix3d axesAt(const Frame& f, const Eigen::Vector3d& p) {
  if (f.kind == 'R') return f.R;
  const Eigen::Vector3d c = coordinatesIn(f, p);
  const double t = c(1) / kDeg;
  Eigen::Matrix3d L;
  if (f.kind == 'C') {
    L.col(0) << std::cos(t), std::sin(t), 0;
    L.col(1) << -std::sin(t), std::cos(t), 0;
    L.col(2) << 0, 0, 1;
  } else {
    const double ph = c(2) / kDeg;
    L.col(0) << std::sin(t) * std::cos(ph), std::sin(t) * std::sin(ph), std::cos(t);
    L.col(1) << std::cos(t) * std::cos(ph), std::cos(t) * std::sin(ph), -std::sin(t);
    L.col(2) << -std::sin(ph), std::cos(ph), 0;
  }
  // The columns must be the directions in which the position moves when R, theta, Z (phi) grow.
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d(k) = 1e-6;
    auto forward = [&](const Eigen::Vector3d& x) -> Eigen::Vector3d {
      const double a = x(1) / kDeg;
      if (f.kind == 'C') return {x(0) * std::cos(a), x(0) * std::sin(a), x(2)};
      const double b = x(2) / kDeg;
      return {x(0) * std::sin(a) * std::cos(b), x(0) * std::sin(a) * std::sin(b), x(0) * std::cos(a)};
    };
    const Eigen::Vector3d dir = (forward(c + d) - forward(c - d)).normalized();
    BOOST_REQUIRE((dir - L.col(k)).norm() < 1e-6);
  }
  return f.R * L;
}

// A real in 16 columns, fixed point, with as many digits as fit: at least 12 decimals for
// |v| < 1000, so rounded by at most 5e-13.
std::string real16(double v) {
  for (int dec = 14; dec >= 1; --dec) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", dec, v);
    if (std::strlen(b) <= 16) return std::string(16 - std::strlen(b), ' ') + b;
  }
  throw std::logic_error("real16: too large");
}

const Frame& frameById(const std::vector<Frame>& frames, int id) {
  for (const Frame& f : frames)
    if (f.id == id) return f;
  throw std::logic_error("no frame");
}

// CORD2x* cards of the frames (their points written in their RID's coordinates), GRID* cards
// of the nodes (position in cp[k], DOFs along cd[k]); returns T with u_file = T u (the model's
// DOF numbering on both sides: file DOF m.dof(k, c) is component c + 1 of grid 1001 + k).
Eigen::MatrixXd writeLocalBulk(const FeModel& m, const std::vector<Frame>& frames, const std::vector<int>& cp,
                               const std::vector<int>& cd, const std::string& path) {
  std::ostringstream out;
  out << "$ written by fe_import_frames_test: local coordinate systems\nBEGIN BULK\n";
  for (const Frame& f : frames) {
    // B and C 10 m from A: the axes from the rounded points to 1e-13 rad (below).
    const Eigen::Vector3d pts[3] = {f.o, f.o + 10 * f.R.col(2), f.o + 10 * f.R.col(0) + 3 * f.R.col(2)};
    Eigen::Vector3d w[3];
    for (int k = 0; k < 3; ++k) w[k] = f.rid == 0 ? pts[k] : coordinatesIn(frameById(frames, f.rid), pts[k]);
    out << "CORD2" << f.kind << "* " << i16(f.id) << i16(f.rid) << real16(w[0](0)) << real16(w[0](1)) << "\n*       "
        << real16(w[0](2)) << real16(w[1](0)) << real16(w[1](1)) << real16(w[1](2)) << "\n*       "
        << real16(w[2](0)) << real16(w[2](1)) << real16(w[2](2)) << "\n";
  }
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(m.numDofs(), m.numDofs());
  for (int k = 0; k < m.numNodes(); ++k) {
    const Eigen::Vector3d p = m.nodes.row(k).transpose();
    const Eigen::Vector3d x = cp[k] == 0 ? p : coordinatesIn(frameById(frames, cp[k]), p);
    out << "GRID*   " << i16(1001 + k) << i16(cp[k]) << real16(x(0)) << real16(x(1)) << "\n*       " << real16(x(2))
        << i16(cd[k]) << "\n";
    const Eigen::Matrix3d A = cd[k] == 0 ? Eigen::Matrix3d::Identity() : axesAt(frameById(frames, cd[k]), p);
    for (int c = 0; c < 6; ++c) {
      const int t = c < 3 ? 0 : 3;
      if (m.dof(k, c) < 0) continue;
      for (int q = 0; q < 3; ++q)
        if (m.dof(k, t + q) >= 0) T(m.dof(k, c), m.dof(k, t + q)) = A(q, c - t);
    }
  }
  out << "ENDDATA\n";
  writeFile(path, out.str());
  return T;
}

// The model in local systems: K, M, PAX along the CD axes, as a DMIG punch and a bulk file.
// Returns the model as written (its K, M, rigid_load the file's) and T.
FeModel writeLocalModel(const FeModel& m, const std::vector<Frame>& frames, const std::vector<int>& cp,
                        const std::vector<int>& cd, const std::string& dir, Eigen::MatrixXd& T) {
  T = writeLocalBulk(m, frames, cp, cd, dir + "local.bdf");
  FeModel f = m;
  const Eigen::MatrixXd K = T * Eigen::MatrixXd(m.K) * T.transpose(), M = T * Eigen::MatrixXd(m.M) * T.transpose();
  // Exactly symmetric, as an FE code's triangle is; zeros of round-off (|v| < 1e-14 of the
  // largest entry of its row: the rotation's cancellations) left out, as the punch leaves
  // out zeros.
  auto clean = [](const Eigen::MatrixXd& A) {
    Eigen::MatrixXd S = 0.5 * (A + A.transpose());
    for (int i = 0; i < S.rows(); ++i) {
      const double r = S.row(i).cwiseAbs().maxCoeff();
      for (int j = 0; j < S.cols(); ++j)
        if (std::abs(S(i, j)) < 1e-14 * r) S(i, j) = 0;
    }
    return Eigen::SparseMatrix<double>(S.sparseView());
  };
  f.K = clean(K);
  f.M = clean(M);
  f.rigid_load = T * m.rigid_load;
  writeDmigA(f, dir + "local.pch", dir + "unused_grids.bdf");
  return f;
}

// |imported - built-in| <= eps |T|^T |file| |T| entry by entry: each printed value rounded by
// eps of itself, mixed by the rotation back to basic; plus 1e-12 of the row's largest term for
// the axes, which the reader builds from points and positions rounded by 5e-13 (real16): points
// 10 m apart turn an axis by 1e-13 rad, two systems chained 2e-13, and both rotations of an
// entry (T^T ... T) 4e-13; 1e-12 also holds the clean-up's 1e-14. Returns max |difference| /
// bound.
double rotatedEntries(const Eigen::SparseMatrix<double>& Ai, const Eigen::SparseMatrix<double>& Ab,
                      const Eigen::SparseMatrix<double>& Afile, const Eigen::MatrixXd& T, double eps) {
  const Eigen::MatrixXd B = T.cwiseAbs().transpose() * Eigen::MatrixXd(Afile).cwiseAbs() * T.cwiseAbs();
  const Eigen::MatrixXd D = (Eigen::MatrixXd(Ai) - Eigen::MatrixXd(Ab)).cwiseAbs();
  double worst = 0;
  for (int i = 0; i < B.rows(); ++i) {
    const double row = B.row(i).maxCoeff();
    for (int j = 0; j < B.cols(); ++j) worst = std::max(worst, D(i, j) / (eps * B(i, j) + 1e-12 * row));
  }
  return worst;
}

// The relative eigenvalue perturbation of the measured dK, dM to first order,
// (|phi|^T |dK| |phi| + lambda |phi|^T |dM| |phi|) / (|phi|^T |K| |phi| + lambda |phi|^T |M| |phi|),
// the largest over the modes: the eps for which compareScenes's bound (eigenBound) covers it.
double effectiveEps(const FeModel& mi, const FeModel& mb, int nm) {
  const Modes b = lowestModes(mb, nm);
  const Eigen::MatrixXd dK = (Eigen::MatrixXd(mi.K) - Eigen::MatrixXd(mb.K)).cwiseAbs();
  const Eigen::MatrixXd dM = (Eigen::MatrixXd(mi.M) - Eigen::MatrixXd(mb.M)).cwiseAbs();
  const Eigen::MatrixXd K = Eigen::MatrixXd(mb.K).cwiseAbs(), M = Eigen::MatrixXd(mb.M).cwiseAbs();
  double worst = 0;
  for (int i = b.rigid; i < nm; ++i) {
    const Eigen::VectorXd p = b.phi.col(i).cwiseAbs();
    const double lam = b.lambda(i);
    worst = std::max(worst, (p.dot(dK * p) + lam * p.dot(dM * p)) / (p.dot(K * p) + lam * p.dot(M * p)));
  }
  return worst;
}

void compareLocal(const Scene& imported, const Scene& builtin, const FeModel& file, const Eigen::MatrixXd& T,
                  const std::vector<std::string>& cols, int nm) {
  const FeModel& mi = imported.model.structure;
  const FeModel& mb = builtin.model.structure;
  BOOST_REQUIRE_EQUAL(mi.numDofs(), mb.numDofs());
  BOOST_REQUIRE((mi.dof.array() == mb.dof.array()).all());  // same basic DOFs, same order
  // Positions: the 5e-13 of each written coordinate, plus the 2e-13 rad of the chained axes
  // (see rotatedEntries) times the grids' distance to the origins (< 50 m): 1e-11 m.
  const double dx = (mi.nodes - mb.nodes).cwiseAbs().maxCoeff();
  BOOST_TEST_MESSAGE("positions: max |difference| " << dx << " m");
  BOOST_TEST(dx <= 1e-11);
  const double rk = rotatedEntries(mi.K, mb.K, file.K, T, kLargeFieldDigits);
  const double rm = rotatedEntries(mi.M, mb.M, file.M, T, kLargeFieldDigits);
  BOOST_TEST_MESSAGE("K, M: max |difference| / bound = " << rk << ", " << rm);
  BOOST_TEST(rk <= 1.0);
  BOOST_TEST(rm <= 1.0);
  // The load: 10 digits of each PAX value, mixed by T^T (at most 3 terms of |T| <= 1).
  const double dl = (mi.rigid_load - mb.rigid_load).cwiseAbs().maxCoeff();
  const double lmax = mb.rigid_load.cwiseAbs().maxCoeff();
  BOOST_TEST(dl <= 3 * kLargeFieldDigits * lmax);
  const double eps = std::max({effectiveEps(mi, mb, nm), dl / lmax, kLargeFieldDigits});
  BOOST_TEST_MESSAGE("effective eps " << eps);
  compareScenes(imported, builtin, eps, cols, nm, false);
}

}  // namespace

// The planar beam (a-set, PAX): systems that keep the x-y plane (z axes along basic z): a
// rectangular one turned 30 degrees, a cylindrical one on it (RID 1) with its axis 30 m below
// the beam. The supported grids keep CD 0 where a support leaves a single in-plane translation
// (1011: Ux only, which a rotation would mix with the fixed Uy).
BOOST_AUTO_TEST_CASE(planar_beam_in_rectangular_and_cylindrical_systems) {
  const std::string dir = tempDir() + "beam_local/";
  std::filesystem::create_directories(dir);
  const Scene b = parse(builtinScene());
  const FeModel& m = b.model.structure;
  const Eigen::Matrix3d R1 = Eigen::AngleAxisd(30 / kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d R2 = Eigen::AngleAxisd(-75 / kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const std::vector<Frame> frames{{1, 'R', 0, {3, -1, 0}, R1}, {2, 'C', 1, {10, -30, 0}, R2}};
  std::vector<int> cp(m.numNodes()), cd(m.numNodes());
  for (int k = 0; k < m.numNodes(); ++k) {
    cp[k] = k % 3;
    cd[k] = k == 10 ? 0 : (k + 1) % 3;
  }
  Eigen::MatrixXd T;
  const FeModel file = writeLocalModel(m, frames, cp, cd, dir, T);
  json st = {{"type", "nastran_dmig"},  {"punch", "local.pch"},       {"bulk", "local.bdf"},
             {"gravity_load", {{"dmig", "PAX"}}}, {"rho_l", 20000.0}, {"rigid_body_modes", 0}};
  const Scene s = parseScene(importedScene(st).dump(), dir + "scene.json");
  compareLocal(s, b, file, T, {"midspan", "quarter", "F_w"}, 6);
  // The test would not see a reader that ignored CD: the file's K differs from the basic one.
  BOOST_TEST((Eigen::MatrixXd(file.K) - Eigen::MatrixXd(m.K)).cwiseAbs().maxCoeff() >
             0.1 * Eigen::MatrixXd(m.K).cwiseAbs().maxCoeff());
}

// The 3D box truss: a rectangular system tilted about (1, 2, 3), a cylindrical one on it, a
// spherical one whose points are given in the cylindrical one; the grids' CP and CD cycle
// through them (CD 0 on the grids a support left without all their components).
BOOST_AUTO_TEST_CASE(box_truss_in_tilted_cylindrical_and_spherical_systems) {
  const std::string dir = tempDir() + "truss_local/";
  std::filesystem::create_directories(dir);
  const Scene builtin =
      parseScene(transporterScene().dump(), std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/t.json");
  const FeModel& m = builtin.model.structure;
  const Eigen::Matrix3d R1 = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d R2 = R1 * Eigen::AngleAxisd(0.7, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
  const Eigen::Matrix3d R3 = Eigen::AngleAxisd(-1.1, Eigen::Vector3d(2, -1, 0.5).normalized()).toRotationMatrix();
  const std::vector<Frame> frames{{1, 'R', 0, {1.5, -2, 0.7}, R1},
                                  {2, 'C', 1, {-4, 7, -3}, R2},
                                  {3, 'S', 2, {2, 9, -6}, R3}};
  std::vector<int> cp(m.numNodes()), cd(m.numNodes());
  for (int k = 0; k < m.numNodes(); ++k) {
    bool all = true;
    for (int c = 0; c < 6; ++c) all = all && m.dof(k, c) >= 0;
    cp[k] = k % 4;
    cd[k] = all ? (k + 1) % 4 : 0;
  }
  Eigen::MatrixXd T;
  const FeModel file = writeLocalModel(m, frames, cp, cd, dir, T);
  json dmig = {{"type", "nastran_dmig"}, {"punch", "local.pch"}, {"bulk", "local.bdf"},
               {"gravity_load", {{"dmig", "PAX"}}}};
  const Scene s = parseScene(importedTransporter(builtin, dmig).dump(), dir + "t.json");
  compareLocal(s, builtin, file, T, {"truss_midspan_left_uz", "truss_mid_bottom_uz", "payload_ux", "F_w"}, 10);
}

// A grid in a turned system that lost one of its translations to an SPC (the a-set): its
// remaining DOFs do not span basic axes; the error names the grid, its CD and the components.
BOOST_AUTO_TEST_CASE(rotated_grid_without_all_its_translations) {
  const std::string dir = tempDir() + "beam_partial/";
  std::filesystem::create_directories(dir);
  const Scene b = parse(builtinScene());
  const FeModel& m = b.model.structure;
  const Eigen::Matrix3d R1 = Eigen::AngleAxisd(30 / kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<int> cp(m.numNodes(), 0), cd(m.numNodes(), 0);
  cd[10] = 1;  // grid 1011: Ux only (Uy supported)
  Eigen::MatrixXd T;
  writeLocalModel(m, {{1, 'R', 0, {0, 0, 0}, R1}}, cp, cd, dir, T);
  json st = {{"type", "nastran_dmig"}, {"punch", "local.pch"}, {"bulk", "local.bdf"}, {"rho_l", 20000.0},
             {"rigid_body_modes", 0}};
  std::string e;
  try {
    parseScene(importedScene(st).dump(), dir + "scene.json");
  } catch (const InputError& x) {
    e = x.what();
  }
  BOOST_TEST_MESSAGE(e);
  BOOST_TEST(contains(e, dir + "local.bdf:line "));
  BOOST_TEST(contains(e, "node 1011 has its DOFs in coordinate system 1 and the matrices hold only its translations 1"));
  BOOST_TEST(contains(e, "do not span basic axes"));
}
