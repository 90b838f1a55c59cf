// reference_models/orbit_truss_transporter.json, run by `flextrack run`: a free truss in orbit
// and a transporter that travels d = 15 m on it and stops, checked against the exact rigid-body
// solution of the two bodies (docs/theory.md, "A free truss in orbit: the rigid-body
// reference"). No external force or torque acts, so the centre of mass of the two bodies stays
// put and the total linear and angular momentum stay zero; once the vehicle is at rest again the
// truss has translated and pitched by
//   theta = -zeta k [atan(k xi_1) - atan(k xi_0)],  k = sqrt(mu / A),  A = I_s + I_v + mu zeta^2,
//   Delta x_s = -(m_v / M) (R(theta) r_1 - r_0),
// mu = m_s m_v / M the reduced mass, r = (xi, zeta) the vehicle's centre relative to the
// truss's in the truss's frame (xi_1 = xi_0 + d), I_s and I_v the pitch inertias of the two
// bodies about their own centres. The masses, centres and inertias come from the scene's own FE
// mass matrices (rigid-body fields, not the run), the rest from the formula above.
#include <boost/test/unit_test.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "common/cli_run.hpp"
#include "flextrack/fe/rigid_body.hpp"
#include "flextrack/scene/scene.hpp"

using namespace flextrack;

namespace {

const std::string kScene = std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/orbit_truss_transporter.json";

struct RigidBody {
  double m = 0;
  Eigen::Vector3d c;
  Eigen::Matrix3d I;  // about c
};

// Mass, centre and inertia of an FE body from M on its rigid fields.
RigidBody rigidBody(const FeModel& body) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  Eigen::MatrixXd R(body.numDofs(), 6);
  for (int d = 0; d < 3; ++d) {
    R.col(d) = rigidBodyField(body, Eigen::Vector3d::Unit(d), zero);
    R.col(3 + d) = rigidBodyField(body, zero, Eigen::Vector3d::Unit(d));
  }
  const Eigen::MatrixXd M6 = R.transpose() * (body.M * R);
  RigidBody b;
  b.m = M6(0, 0);
  b.c = Eigen::Vector3d(M6(1, 5), M6(2, 3), M6(0, 4)) / b.m;  // e_i . (e_j x m c)
  b.I = M6.bottomRightCorner(3, 3) - b.m * (b.c.squaredNorm() * Eigen::Matrix3d::Identity() - b.c * b.c.transpose());
  return b;
}

// Columns of a history.csv by name, one vector of values each.
std::map<std::string, std::vector<double>> readHistory(const std::string& path) {
  std::ifstream in(path);
  BOOST_REQUIRE_MESSAGE(in, "cannot open " << path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string n; std::getline(hs, n, ',');) names.push_back(n);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string v;
    for (std::size_t c = 0; c < names.size() && std::getline(ls, v, ','); ++c) cols[names[c]].push_back(std::stod(v));
  }
  return cols;
}

double maxAbs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

}  // namespace

BOOST_AUTO_TEST_CASE(free_truss_translates_and_pitches_as_the_exact_rigid_bodies) {
  const Scene scene = loadScene(kScene);
  const RigidBody s = rigidBody(scene.model.structure), v0 = rigidBody(scene.model.vehicle);
  const auto* motion = scene.run.motion.get();
  BOOST_REQUIRE(motion != nullptr);
  const double s0 = motion->s(scene.run.t_start), d = motion->s(scene.run.t_end) - s0;
  const double M = s.m + v0.m, mu = s.m * v0.m / M;
  const Eigen::Vector3d r0 = v0.c + s0 * Eigen::Vector3d::UnitX() - s.c;  // the vehicle's centre from the truss's
  const double xi0 = r0.x(), zeta = r0.z(), xi1 = xi0 + d;
  const double A = s.I(1, 1) + v0.I(1, 1) + mu * zeta * zeta, k = std::sqrt(mu / A);
  const double theta = -zeta * k * (std::atan(k * xi1) - std::atan(k * xi0));
  // R(theta) about y: (x, z) -> (x cos + z sin, -x sin + z cos).
  const double cx = -(v0.m / M) * (xi1 * std::cos(theta) + zeta * std::sin(theta) - xi0);
  const double cz = -(v0.m / M) * (-xi1 * std::sin(theta) + zeta * std::cos(theta) - zeta);
  // The motion stays in the x-z plane to the products of inertia that couple the pitch to roll
  // or yaw: the vehicle has none (its arm and tensor are in the x-z plane), the truss's
  // diagonals leave I_yz = 815 kg m^2, 1.2e-5 of A, which shifts the pitch by that fraction.
  BOOST_TEST(std::abs(r0.y()) < 1e-9);
  BOOST_TEST(std::abs(s.I(0, 1)) + std::abs(s.I(1, 2)) + std::abs(v0.I(0, 1)) + std::abs(v0.I(1, 2)) < 1e-4 * A);

  const cli_run::Result run = cli_run::run("orbit_reference", "orbit", cli_run::readText(kScene));
  BOOST_REQUIRE_MESSAGE(run.exit_code == 0, run.err);
  // A reference scene runs clean: enough steps per period of the modes the wheels excite, and
  // kept modes whose static error under the traction is small against what each probe reads.
  BOOST_TEST(run.err.find("warning") == std::string::npos, run.err);
  auto h = readHistory(std::string(FLEXTRACK_BINARY_DIR) + "/orbit_reference/orbit/out/history.csv");
  const double theta_run = h.at("theta_y [rad]").back(), cx_run = h.at("cm_x [m]").back();
  const double cz_run = h.at("cm_z [m]").back();
  BOOST_TEST_MESSAGE(std::setprecision(9) << "truss " << s.m << " kg, I_yy " << s.I(1, 1) << " kg m^2; vehicle " << v0.m << " kg, I_yy "
                              << v0.I(1, 1) << "; xi0 " << xi0 << " m, zeta " << zeta << " m, d " << d << " m\n"
                              << "pitch exact " << theta << " rad, run " << theta_run << "; truss centre x exact " << cx
                              << " m, run " << cx_run << "; z exact " << cz << " m, run " << cz_run << "\n"
                              << "max |cm_total| " << maxAbs(h.at("cm_total_x [m]")) << ", "
                              << maxAbs(h.at("cm_total_z [m]")) << " m; max |P_x| " << maxAbs(h.at("P_x [N s]"))
                              << " N s; |L_y| at the end " << h.at("L_y [N m s]").back() << " N m s");
  // The linear model drops the terms of second order in the rotation, which the exact pitch
  // carries as a relative error of order theta (2e-2) at most; the truss centre's error is
  // (m_v / M) |r| theta^2 / 2 (the 1 - cos of the turn) plus theta's error times zeta m_v / M.
  BOOST_TEST(std::abs(theta_run - theta) < std::abs(theta) * std::abs(theta));
  const double rmax = std::hypot(xi1, zeta);
  BOOST_TEST(std::abs(cx_run - cx) < (v0.m / M) * (rmax * theta * theta + std::abs(zeta * theta * theta)));
  BOOST_TEST(std::abs(cz_run - cz) < (v0.m / M) * (rmax * theta * theta + std::abs(xi1 * theta * theta)));
  // The centre of mass of both bodies stays put and P = 0: to the integrator's error, which
  // the momentum columns measure (1e-4 N s of m_v v = 1e3 N s); 1e-6 of the travel d.
  BOOST_TEST(maxAbs(h.at("cm_total_x [m]")) < 1e-6 * d);
  BOOST_TEST(maxAbs(h.at("cm_total_z [m]")) < 1e-6 * d);
  BOOST_TEST(maxAbs(h.at("P_x [N s]")) < 1e-6 * v0.m * 0.05);
  // The window of the residual vibration: from the stop (15 / 0.05 + 0.05 / 0.01 = 305 s) + 30 s.
  BOOST_TEST(run.summary.at("window").at("from [s]").get<double>() == 335.0);
  const double el = run.summary.at("window").at("columns").at("truss_end_uz_elastic [m]").at("peak").get<double>();
  BOOST_TEST_MESSAGE("residual elastic peak at the truss end after the stop + 30 s: " << el << " m");
  BOOST_TEST(el < 1e-5 * std::abs(h.at("truss_end_uz [m]").back()));
}
