// The rigid-body motion of a free structure and its elastic deformation apart
// (docs/theory.md, "Rigid and elastic motion of a free structure"), on the orbit reference
// scene: the rigid fit (cm, theta) against the probes, a probe's elastic part against its
// absolute value less the rigid field of the fit, a flexible mode's elastic part against
// the mode, and a vehicle probe relative to a rigid truss against the vehicle's own modes.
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

BOOST_AUTO_TEST_CASE(on_a_rigid_structure_the_vehicle_relative_to_it_is_its_own_elastic_motion) {
  // The truss keeps its 6 rigid-body modes only: it moves as a rigid body, and so do the rails.
  // The wheels follow the rails, so the wheel DOFs carry the truss's rigid field at the wheels,
  // and the vehicle's static extension phi~_2 of a rigid field of its wheels is that rigid field
  // (the vehicle is free but for its wheels: K_2 annihilates rigid fields). The payload's
  // displacement less the truss's rigid field at its place (relative_to rigid) is then the
  // vehicle's own elastic motion, phi_2n eta_2 at the payload DOF: an independent route from
  // the vehicle's modal coordinates (the eta2 columns) and its reduction's mode shapes. The
  // start ramp excites the payload on its arm and joint (elastic motion ~1e-4 m, 1e-4 rad);
  // the truss translates and pitches against the travel, so the rigid field at the payload is
  // 20 to 1000 times larger (0.43 m along x in 40 s).
  Setup su;
  su.scene.model.structure_modes = 6;
  su.scene.run.t_end = 40.0;  // the start ramp and 35 s of coasting at 0.05 m/s
  su.scene.run.probes.clear();
  for (int c : {Ux, Uz, Ry}) {
    su.scene.run.probes.push_back(probe(Probe::Kind::VehicleDof, su.payload, c, "p" + std::to_string(c), false));
    su.scene.run.probes.push_back(probe(Probe::Kind::VehicleDof, su.payload, c, "p" + std::to_string(c) + "_rel", true));
  }
  const ReducedModel model(su.scene.model);
  BOOST_REQUIRE_EQUAL(model.m1(), 6);
  const RunResult r = simulate(model, su.scene.run);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  const FeModel& s2 = su.scene.model.vehicle;
  const Eigen::MatrixXd& phi2n = model.vehicleReduction().phi2n;
  const int m2 = model.m2(), eta2 = column(r, "eta2_1 ");
  BOOST_REQUIRE(m2 > 0);
  for (int c : {Ux, Uz, Ry}) {
    const int d = s2.dof(su.payload, c), rel = column(r, "p" + std::to_string(c) + "_rel");
    const int abs_col = column(r, "p" + std::to_string(c) + " ");
    BOOST_REQUIRE(d >= 0);
    double worst = 0, elastic = 0, absolute = 0;
    for (const Eigen::VectorXd& row : r.rows) {
      const double own = phi2n.row(d).dot(row.segment(eta2, m2));
      worst = std::max(worst, std::abs(row(rel) - own));
      elastic = std::max(elastic, std::abs(own));
      absolute = std::max(absolute, std::abs(row(abs_col)));
    }
    BOOST_TEST_MESSAGE("payload component " << c << ": max |relative - phi_2n eta_2| " << worst << ", max |phi_2n eta_2| "
                                            << elastic << ", max |absolute| " << absolute);
    // A motion to see: the payload vibrates on its arm, and it moves rigidly far more.
    BOOST_TEST(elastic > 0);
    BOOST_TEST(absolute > 10 * elastic);
    // The relative column is the absolute one less a rigid field of its size: what is left is
    // the round-off of that cancellation, amplified by the static extension phi~_2 =
    // -K_ii^-1 K_ib, which reproduces rigid fields to eps times the condition of the vehicle's
    // interior stiffness (a 1e9 N/m joint against steel beams of 2 elements a member: up to
    // ~1e6). Measured: 4e-13 of |absolute|. 1e-10 of it is still below 1e-6 of the elastic
    // motion, so a wrong term of the rigid field (an arm, a sign, the travel's s e) fails it
    // by orders of magnitude.
    BOOST_TEST(worst < 1e-10 * absolute);
  }
}
