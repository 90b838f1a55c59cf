// Wheels held or rolling along the rail against the Simbody full-order model
// and against a third, dense computation: a flexible triangle vehicle on a pinned beam under
// gravity, every mode of both bodies kept in flextrack, so the only differences left are the
// integrators' errors. The Simbody model (FullOrderScene::wheel_constrained) holds only the
// constrained components by Lagrange multipliers; the dense reference (parked vehicle) is the
// exact modal solution on the null space of the constraint. The three share only the FE input.
#define BOOST_TEST_MODULE rolling_simbody
#include <boost/test/unit_test.hpp>

#include "simbody/full_order.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "flextrack_vs_reference.hpp"
#include "wheel_scenes.hpp"

using namespace flextrack;
using namespace flextrack::validation;
using flextrack::validation::compare::column;
using flextrack::validation::compare::Quantity;
using flextrack::validation::scenes::beam;
using flextrack::validation::scenes::triangleVehicle;
using flextrack::validation::scenes::WheelCase;
using flextrack::validation::scenes::reducedModel;
using flextrack::validation::scenes::runFlextrack;
using flextrack::validation::scenes::runSimbody;

namespace {

const Eigen::Vector3d kGravity(0, -9.81, 0);
constexpr std::array<bool, 3> kHeld{true, true, true};
constexpr std::array<bool, 3> kRolling{false, true, true};  // free along the track (x)

// The case both models are given: the triangle vehicle on the planar beam, wheel 0 (x = 1.3 m)
// driven, wheel 1 held or rolling; at 5 m/s from rest, undeformed, under gravity.
WheelCase triangleCase(const std::array<bool, 3>& rear) {
  WheelCase c;
  c.structure = beam(2);
  c.vehicle = triangleVehicle();
  c.wheel_x = {1.3, 2.9};
  c.constrained = {kHeld, rear};
  c.gravity = kGravity;
  c.probes = {{Uy, "mid"}};
  return c;
}

constexpr int kSamples = WheelCase::kSamples;

std::vector<Quantity> simbodyQuantities(const FullOrderResult& s, bool rear_axial) {
  // Simbody's contact_forces are the forces of each wheel ON the structure, as flextrack's F_c.
  std::vector<Quantity> qs = {
      {"mid [m]", [&s](int i) { return s.probes(i, 0); }},
      {"F_w0_x [N]", [&s](int i) { return s.contact_forces[0](i, 0); }},
      {"F_w0_y [N]", [&s](int i) { return s.contact_forces[0](i, 1); }},
      {"F_w1_y [N]", [&s](int i) { return s.contact_forces[1](i, 1); }},
  };
  if (rear_axial) qs.push_back({"F_w1_x [N]", [&s](int i) { return s.contact_forces[1](i, 0); }});
  return qs;
}

// flextrack at 1e-4 and 5e-5 s against Simbody (rkm, 1e-9) on the case, every quantity; the
// finer flextrack run and Simbody's are returned for further checks.
std::pair<RunResult, FullOrderResult> compareCrossings(const WheelCase& c, int multipliers) {
  const ReducedModel model = reducedModel(c);
  const RunResult a = runFlextrack(model, c, 1e-4), b = runFlextrack(model, c, 5e-5);
  const FullOrderResult s = runSimbody(c, 1e-9);
  BOOST_TEST(s.num_constraints == multipliers);
  flextrack::validation::compare::againstReference(a, b, simbodyQuantities(s, c.held(1)[0]), 1e-6);
  return {b, s};
}

}  // namespace

// Both wheels held. Before the full-order model took the beam's weight from rigid_load, this
// differed by 5.6e-4 m of 0.058 m at midspan (1 %) against an error estimate of 1.5e-7 m.
BOOST_AUTO_TEST_CASE(held_wheels_of_a_flexible_vehicle_match_the_full_order_model) {
  compareCrossings(triangleCase(kHeld), 4);
}

// The rear wheel rolls (free along the track): 3 multipliers in Simbody, and in both models no
// axial force at the rolling wheel, exactly (no equation carries one).
BOOST_AUTO_TEST_CASE(rolling_wheel_matches_the_full_order_model) {
  const WheelCase sc = triangleCase(kRolling);
  const auto [b, s] = compareCrossings(sc, 3);
  const int fx = column(b, "F_w1_x [N]");
  for (int i = 0; i <= kSamples; ++i) {
    BOOST_TEST(b.rows[i](fx) == 0.0);
    BOOST_TEST(s.contact_forces[1](i, 0) == 0.0);
  }
  // Control: rolling changes the response (the held run's axial wheel forces are ~3 kN).
  const WheelCase held = triangleCase(kHeld);
  const RunResult h = runFlextrack(reducedModel(held), held, 5e-5);
  const int mid = column(b, "mid [m]");
  double change = 0, peak = 0;
  for (int i = 0; i <= kSamples; ++i) {
    change = std::max(change, std::abs(h.rows[i](mid) - b.rows[i](mid)));
    peak = std::max(peak, std::abs(b.rows[i](mid)));
  }
  BOOST_TEST_MESSAGE("holding the rear wheel changes midspan by " << change << " of " << peak);
  BOOST_TEST(change > 1e-3 * peak);
}

// Parked vehicle (v = 0), no damping, from rest: the exact solution of the constrained FE
// system, q = Z y with Z the null space of the constraint A q = 0 (the constrained rows only),
// (Z'MZ) y'' + (Z'KZ) y = Z'F, y = sum_i phi_i (phi_i' Z'F / w_i^2)(1 - cos w_i t), F the
// weight (the beam's from its unsupported mass: rigid_load). Against Simbody and flextrack.
BOOST_AUTO_TEST_CASE(parked_vehicle_matches_the_dense_constrained_solution) {
  for (const std::array<bool, 3>& rear : {kHeld, kRolling}) {
    WheelCase sc = triangleCase(rear);
    sc.speed = 0;
    sc.damped = false;
    const FeModel& S = sc.structure;
    const FeModel& V = sc.vehicle;
    const int n1 = S.numDofs(), n2 = V.numDofs(), n = n1 + n2;
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n), K = M;
    M.topLeftCorner(n1, n1) = Eigen::MatrixXd(S.M);
    K.topLeftCorner(n1, n1) = Eigen::MatrixXd(S.K);
    M.bottomRightCorner(n2, n2) = Eigen::MatrixXd(V.M);
    K.bottomRightCorner(n2, n2) = Eigen::MatrixXd(V.K);
    Eigen::VectorXd F(n);
    BOOST_REQUIRE(S.rigid_load.rows() == n1);
    F.head(n1) = S.rigid_load * kGravity;
    F.tail(n2) = V.M * Eigen::VectorXd(Eigen::Vector2d(0, kGravity.y()).replicate(3, 1));
    // Constraint rows: wheel displacement = rail point (linear axial, Hermite transverse shape
    // functions of the element under the wheel, written here again), for held components.
    std::vector<Eigen::RowVectorXd> rows;
    const double xw[2] = {1.3, 2.9};
    for (int w = 0; w < 2; ++w) {
      const int e = static_cast<int>(std::floor(xw[w]));  // 1 m elements
      const double xi = xw[w] - e, x2 = xi * xi, x3 = x2 * xi;
      for (int c = 0; c < 2; ++c) {
        if (!(w == 0 ? kHeld : rear)[c]) continue;
        Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(n);
        auto put = [&](int node, int comp, double val) {
          if (S.dof(node, comp) >= 0) r(S.dof(node, comp)) += val;
        };
        if (c == 0) {
          put(e, 0, 1 - xi);
          put(e + 1, 0, xi);
        } else {
          put(e, 1, 1 - 3 * x2 + 2 * x3);
          put(e, 5, xi - 2 * x2 + x3);
          put(e + 1, 1, 3 * x2 - 2 * x3);
          put(e + 1, 5, -x2 + x3);
        }
        r(n1 + V.dof(w, c)) = -1;
        rows.push_back(r);
      }
    }
    Eigen::MatrixXd A(rows.size(), n);
    for (size_t i = 0; i < rows.size(); ++i) A.row(i) = rows[i];
    const Eigen::MatrixXd Z = Eigen::FullPivLU<Eigen::MatrixXd>(A).kernel();
    const Eigen::MatrixXd Mr = Z.transpose() * M * Z, Kr = Z.transpose() * K * Z;
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kr, Mr);
    const Eigen::VectorXd fr = Z.transpose() * F;
    const int mid = S.dof(WheelCase::kMidNode, 1);
    auto dense = [&](int i) {
      const double t = i * sc.t_end / kSamples;
      Eigen::VectorXd y = Eigen::VectorXd::Zero(Z.cols());
      for (int k = 0; k < Z.cols(); ++k) {
        const double w2 = es.eigenvalues()(k);
        y += es.eigenvectors().col(k) * (es.eigenvectors().col(k).dot(fr) / w2) * (1 - std::cos(std::sqrt(w2) * t));
      }
      return (Z * y)(mid);
    };
    BOOST_TEST_MESSAGE((rear[0] ? "held" : "rolling") << ": " << rows.size() << " constraint rows");
    const ReducedModel model = reducedModel(sc);
    const RunResult a = runFlextrack(model, sc, 1e-4), b = runFlextrack(model, sc, 5e-5);
    // The dense solution is exact up to rounding (a 24 x 24 eigen problem, ~1e-12 relative).
    flextrack::validation::compare::againstReference(a, b, {{"mid [m]", dense}}, 1e-10);
    // Accuracy 1e-8 (undamped, the top modes bound rkm's step: 1e-9 takes 9 s for the two).
    const FullOrderResult s = runSimbody(sc, 1e-8);
    double diff = 0, peak = 0;
    for (int i = 0; i <= kSamples; ++i) {
      diff = std::max(diff, std::abs(s.probes(i, 0) - dense(i)));
      peak = std::max(peak, std::abs(dense(i)));
    }
    BOOST_TEST_MESSAGE("Simbody - dense " << diff << " of peak " << peak);
    BOOST_TEST(diff <= 1e-5 * peak);  // the allowance above at 1e-8 per step (measured 3e-8)
  }
}
