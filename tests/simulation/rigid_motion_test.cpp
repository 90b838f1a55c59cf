// The rigid-body motion of a free structure and its elastic deformation apart
// (docs/theory.md, "Rigid and elastic motion of a free structure"), on the orbit reference
// scene: the rigid fit (cm, theta) against the probes, a probe's elastic part against its
// absolute value less the rigid field of the fit, and a flexible mode's elastic part against
// the mode.
#define BOOST_TEST_MODULE rigid_motion
#include <boost/test/unit_test.hpp>

#include <Eigen/Geometry>
#include <cmath>

#include "common/run_columns.hpp"
#include "flextrack/fe/rigid_body.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"

using namespace flextrack;

namespace {

const std::string kScene = std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/orbit_truss_transporter.json";

Probe probe(Probe::Kind kind, int node, int component, const std::string& label, bool relative) {
  Probe p;
  p.kind = kind;
  p.node = node;
  p.component = component;
  p.label = label;
  p.relative_to_rigid = relative;
  return p;
}

// The structure's centre of mass from its FE mass matrix on the rigid fields about the origin:
// the translation r_i against the rotation a_j gives e_i . (e_j x m c).
Eigen::Vector3d centreOfMass(const FeModel& body) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  auto t = [&](int i) { return rigidBodyField(body, Eigen::Vector3d::Unit(i), zero); };
  auto a = [&](int j) { return rigidBodyField(body, zero, Eigen::Vector3d::Unit(j)); };
  const double m = t(0).dot(body.M * t(0));
  return Eigen::Vector3d(t(1).dot(body.M * a(2)), t(2).dot(body.M * a(0)), t(0).dot(body.M * a(1))) / m;
}

struct Setup {
  Scene scene = loadScene(kScene);
  // Structure nodes 0 (x = 0, bottom) and 40 + 3 * 41 (x = 100 m, top), the payload.
  int far = 40 + 3 * 41;
  int payload = 0;
  Setup() {
    RunSpec& run = scene.run;
    for (const Probe& p : run.probes)  // the scene's "payload_ux" probe names the payload node
      if (p.label == "payload_ux") payload = p.node;
    BOOST_REQUIRE(payload > 0);
    run.probes.clear();
    for (int node : {0, far})
      for (int c : {Ux, Uz}) {
        const std::string l = "n" + std::to_string(node) + "_" + std::to_string(c);
        run.probes.push_back(probe(Probe::Kind::StructureDof, node, c, l, false));
        run.probes.push_back(probe(Probe::Kind::StructureDof, node, c, l + "_el", true));
      }
    for (int c : {Ux, Uz}) {
      run.probes.push_back(probe(Probe::Kind::VehicleDof, payload, c, "p" + std::to_string(c), false));
      run.probes.push_back(probe(Probe::Kind::VehicleDof, payload, c, "p" + std::to_string(c) + "_rel", true));
    }
    run.rigid_body = true;
    run.modal_amplitudes = true;
    run.energy = false;
  }
};

}  // namespace

BOOST_AUTO_TEST_CASE(the_elastic_part_is_the_probe_less_the_rigid_fit) {
  Setup su;
  const ReducedModel model(su.scene.model);
  const RunResult r = simulate(model, su.scene.run);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  const Eigen::Vector3d c = centreOfMass(su.scene.model.structure);
  const int cm = column(r, "cm_x"), th = column(r, "theta_x"), s_col = column(r, "s [m]");
  const FeModel& st = su.scene.model.structure;
  const Eigen::Vector3d Xp = su.scene.model.vehicle.nodes.row(su.payload).transpose();
  double worst = 0, elastic_end = 0, scale = 0;
  for (const Eigen::VectorXd& row : r.rows) {
    const Eigen::Vector3d u_cm = row.segment<3>(cm), theta = row.segment<3>(th);
    // The rigid field of the fit at a point x: u_cm + theta x (x - c).
    auto rigidAt = [&](const Eigen::Vector3d& x) { return Eigen::Vector3d(u_cm + theta.cross(x - c)); };
    for (int node : {0, su.far}) {
      const Eigen::Vector3d u_r = rigidAt(st.nodes.row(node).transpose());
      for (int comp : {Ux, Uz}) {
        const std::string l = "n" + std::to_string(node) + "_" + std::to_string(comp);
        const double abs = row(column(r, l + " ")), el = row(column(r, l + "_el"));
        worst = std::max(worst, std::abs(abs - el - u_r(comp)));
        scale = std::max(scale, std::abs(abs));
      }
    }
    // The vehicle at X + s e: its displacement from the travel less the structure's rigid field there.
    const Eigen::Vector3d u_v = rigidAt(Xp + row(s_col) * Eigen::Vector3d::UnitX());
    for (int comp : {Ux, Uz}) {
      const std::string l = "p" + std::to_string(comp);
      worst = std::max(worst, std::abs(row(column(r, l + " ")) - row(column(r, l + "_rel")) - u_v(comp)));
    }
  }
  for (int node : {0, su.far})
    for (int comp : {Ux, Uz})
      elastic_end = std::max(elastic_end,
                             std::abs(r.rows.back()(column(r, "n" + std::to_string(node) + "_" + std::to_string(comp) + "_el"))));
  BOOST_TEST_MESSAGE("largest |u - u_el - rigid fit| " << worst << " m over the run (|u| up to " << scale
                                                       << " m); elastic part at the end " << elastic_end << " m");
  // The two are the same linear functional of eta_1 by two routes (the rigid modes' share, the
  // fit from phi_1^T M R): round-off of sums over 16 modes of values up to 4 m, 1e-12 relative.
  BOOST_TEST(worst < 1e-12 * 100 * scale);
  // At rest after the stop the structure's remaining motion is rigid: its elastic part has
  // decayed (modal damping 1 %, 55 s at omega_1 = 7.5 rad/s: e^-4.1 of the braking response).
  BOOST_TEST(elastic_end < 1e-5 * scale);
}

BOOST_AUTO_TEST_CASE(a_flexible_mode_is_all_elastic) {
  Setup su;
  su.scene.run.initial.kind = InitialState::Kind::Mode;
  su.scene.run.initial.mode = 1;
  su.scene.run.initial.amplitude = 0.01;
  su.scene.run.t_end = 0.05;
  const ReducedModel model(su.scene.model);
  const RunResult r = simulate(model, su.scene.run);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  const Eigen::VectorXd& row = r.rows.front();
  // The rigid fit of a flexible mode is zero (the mode is M-orthogonal to every rigid field)
  // and its elastic part is all of it, to round-off of the 0.01 m amplitude.
  for (const char* c : {"cm_x", "cm_y", "cm_z", "theta_x", "theta_y", "theta_z"})
    BOOST_TEST(std::abs(row(column(r, c))) < 1e-12);
  for (int node : {0, su.far})
    for (int comp : {Ux, Uz}) {
      const std::string l = "n" + std::to_string(node) + "_" + std::to_string(comp);
      BOOST_TEST(row(column(r, l + " ")) == row(column(r, l + "_el")), boost::test_tools::tolerance(1e-12));
    }
  // eta1_7 is the first flexible mode's amplitude, the rigid ones are zero.
  BOOST_TEST(std::abs(row(column(r, "eta1_7 "))) > 0.0);
  for (int j = 1; j <= 6; ++j) BOOST_TEST(row(column(r, "eta1_" + std::to_string(j) + " ")) == 0.0);
}
