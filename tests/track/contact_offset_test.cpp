// Contact offset (docs/theory.md, "Contact offset"): a wheel on the running
// line of a rail, at the offset c from the beam axis, touches u + theta x c. Checked here:
// the kinematics against closed-form fields (rigid motion, torsion, bending cubics), G_s and
// G_ss against exact polynomial differentiation of G, a static eccentric load against the
// closed-form torsion of the beam, the energy balance of a crossing (and that it fails without
// the offset's share of G_s or G_ss), and the scene key.
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "common/fixtures.hpp"
#include "flextrack/common/errors.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "flextrack/algorithm/evaluate.hpp"

using namespace flextrack;

namespace {

// A vehicle of one node at X (ContactKinematics reads only its dim and node coordinates).
FeModel oneNode(int dim, const Eigen::Vector3d& X) {
  FeModel v;
  v.dim = dim;
  v.nodes = X.transpose();
  v.dof = Eigen::Matrix<int, Eigen::Dynamic, 6>::Constant(1, 6, -1);
  return v;
}

// u at the contact from the stencil: G q1 with q1 given per node as (u, theta).
template <class Field>
Eigen::Vector3d contactDisplacement(const WheelStencil& st, const FeModel& s1, const std::vector<int>& nodes,
                                    const Eigen::Matrix<double, 3, 12>& N, Field field) {
  Eigen::Matrix<double, 12, 1> q = Eigen::Matrix<double, 12, 1>::Zero();
  for (int c = 0; c < 12; ++c) {
    if (st.dof[c] < 0) continue;
    const int node = nodes[st.element + c / 6];
    const Eigen::Matrix<double, 6, 1> ut = field(Eigen::Vector3d(s1.nodes.row(node).transpose()));
    q(c) = ut(c % 6);
  }
  return N * q;
}

BeamSection section3d() {
  BeamSection b = testBeamSection();
  b.Iy = 5e-6;  // unequal bending inertias: the two planes are told apart
  return b;
}

}  // namespace

// The kinematics of the offset, against fields whose contact displacement is known in closed
// form (all exact to round-off: Hermite bending reproduces cubics, linear torsion reproduces a
// linear twist, and Theta reproduces a rigid rotation):
//  - rigid motion u = t + a x X, theta = a: the contact point moves by t + a x (X_axis + c);
//  - a linear twist phi(x) about the axis: the contact point moves by phi e x c;
//  - cubic deflections v(x) (along y, theta_z = v') and w(x) (along z, theta_y = -w'): the
//    section stays normal to the axis, so the contact point moves by v, w transversally and by
//    -(c_y v' + c_z w') along the axis.
// Tolerance 1e-12 of the field's scale: sums of 12 products of O(1) shape values.
BOOST_AUTO_TEST_CASE(offset_contact_point_follows_the_rotating_section) {
  const FeModel beam = makeBeam(3, 4.0, 4, section3d(), MassKind::Consistent, BeamEnds::FreeFree);
  std::vector<int> nodes = {0, 1, 2, 3, 4};
  Rail rail = wholeBeamRail(beam, 1.0, 1.0);
  rail.offset = Eigen::Vector3d(0, 0.3, -0.2);
  const double d = 0.6;  // the wheel's rail coordinate at s = 0
  const ContactKinematics ck(beam, oneNode(3, Eigen::Vector3d(d, 0.3, -0.2)), {rail}, {Wheel{0, 0}});
  BOOST_TEST(ck.hasOffset(0));
  const Eigen::Vector3d c = rail.offset, t(1e-3, -2e-3, 0.5e-3), a(3e-3, -1e-3, 2e-3);
  WheelStencil st;
  for (double s : {0.0, 0.17, 1.4, 2.9, 3.3}) {
    ck.stencil(0, s, Side::kAhead, st);
    BOOST_REQUIRE(st.zone == TrackZone::Structure);
    const double x = s + d;
    const Eigen::Vector3d X(x, 0, 0);
    // Rigid motion.
    const Eigen::Vector3d u_rigid = contactDisplacement(st, beam, nodes, st.N, [&](const Eigen::Vector3d& P) {
      Eigen::Matrix<double, 6, 1> f;
      f << t + a.cross(P), a;
      return f;
    });
    BOOST_TEST((u_rigid - (t + a.cross(X + c))).norm() < 1e-12 * t.norm());
    // Linear twist phi = 1e-3 (1 + 0.5 x).
    const Eigen::Vector3d u_twist = contactDisplacement(st, beam, nodes, st.N, [](const Eigen::Vector3d& P) {
      Eigen::Matrix<double, 6, 1> f = Eigen::Matrix<double, 6, 1>::Zero();
      f(3) = 1e-3 * (1 + 0.5 * P.x());
      return f;
    });
    const Eigen::Vector3d twist = 1e-3 * (1 + 0.5 * x) * Eigen::Vector3d::UnitX().cross(c);
    BOOST_TEST((u_twist - twist).norm() < 1e-12 * 1e-3);
    // Cubic bending in both planes, and its s-derivatives: G_s and G_ss act on the same
    // nodal field give the s-derivatives of the contact displacement.
    auto v = [](double z) { return 1e-3 * (0.2 + z - 0.3 * z * z + 0.05 * z * z * z); };
    auto vp = [](double z) { return 1e-3 * (1 - 0.6 * z + 0.15 * z * z); };
    auto vpp = [](double z) { return 1e-3 * (-0.6 + 0.3 * z); };
    auto vppp = [](double) { return 1e-3 * 0.3; };
    auto w = [](double z) { return 1e-3 * (-0.1 + 0.4 * z * z - 0.07 * z * z * z); };
    auto wp = [](double z) { return 1e-3 * (0.8 * z - 0.21 * z * z); };
    auto wpp = [](double z) { return 1e-3 * (0.8 - 0.42 * z); };
    auto wppp = [](double) { return -1e-3 * 0.42; };
    auto bending = [&](const Eigen::Vector3d& P) {
      Eigen::Matrix<double, 6, 1> f = Eigen::Matrix<double, 6, 1>::Zero();
      f(1) = v(P.x());
      f(2) = w(P.x());
      f(4) = -wp(P.x());  // theta_y = -w'
      f(5) = vp(P.x());   // theta_z = v'
      return f;
    };
    const Eigen::Vector3d ub = contactDisplacement(st, beam, nodes, st.N, bending);
    const Eigen::Vector3d ub_s = contactDisplacement(st, beam, nodes, st.N_s, bending);
    const Eigen::Vector3d ub_ss = contactDisplacement(st, beam, nodes, st.N_ss, bending);
    BOOST_TEST((ub - Eigen::Vector3d(-(c.y() * vp(x) + c.z() * wp(x)), v(x), w(x))).norm() < 1e-12 * 1e-3);
    BOOST_TEST((ub_s - Eigen::Vector3d(-(c.y() * vpp(x) + c.z() * wpp(x)), vp(x), wp(x))).norm() < 1e-12 * 1e-3);
    BOOST_TEST((ub_ss - Eigen::Vector3d(-(c.y() * vppp(x) + c.z() * wppp(x)), vpp(x), wpp(x))).norm() < 1e-11 * 1e-3);
  }
}

// G_s and G_ss of the offset stencil equal the exact s-derivatives of its G: within an element
// G is a cubic in s (Hermite N), so the five-point one-sided formulas
//   f'(0)  = (-25 f0 + 48 f1 - 36 f2 + 16 f3 - 3 f4) / (12 h),
//   f''(0) = (35 f0 - 104 f1 + 114 f2 - 56 f3 + 11 f4) / (12 h^2)
// are exact for it (degree <= 4); the remaining error is round-off, about 128 eps |G| / (12 h)
// and 320 eps |G| / (12 h^2): with h = 0.02 m and |G| ~ 1, below 1e-12 and 1e-10.
// Planar and spatial rails; the planar axial row gains -h theta_z' (the section's rotation).
BOOST_AUTO_TEST_CASE(offset_G_s_and_G_ss_are_the_derivatives_of_G) {
  for (int dim : {2, 3}) {
    const FeModel beam = makeBeam(dim, 4.0, 4, section3d(), MassKind::Consistent, BeamEnds::PinnedPinned);
    Rail rail = wholeBeamRail(beam, 1.0, 1.0);
    rail.offset = dim == 2 ? Eigen::Vector3d(0, 0.4, 0) : Eigen::Vector3d(0, -0.25, 0.35);
    const ContactKinematics ck(beam, oneNode(dim, rail.offset), {rail}, {Wheel{0, 0}});
    const double h = 0.02;
    for (double s : {0.0, 0.31, 1.0, 2.55}) {
      WheelStencil st, f[5];
      ck.stencil(0, s, Side::kAhead, st);
      for (int k = 0; k < 5; ++k) ck.stencil(0, s + k * h, Side::kAhead, f[k]);
      for (int k = 1; k < 5; ++k) BOOST_REQUIRE(f[k].element == st.element);
      const Eigen::Matrix<double, 3, 12> d1 = (-25 * f[0].N + 48 * f[1].N - 36 * f[2].N + 16 * f[3].N - 3 * f[4].N) / (12 * h);
      const Eigen::Matrix<double, 3, 12> d2 =
          (35 * f[0].N - 104 * f[1].N + 114 * f[2].N - 56 * f[3].N + 11 * f[4].N) / (12 * h * h);
      BOOST_TEST((d1 - st.N_s).cwiseAbs().maxCoeff() < 1e-12, "dim " << dim << ", s = " << s);
      BOOST_TEST((d2 - st.N_ss).cwiseAbs().maxCoeff() < 1e-10, "dim " << dim << ", s = " << s);
    }
  }
}

// A static eccentric load: a point mass m on a rail beside the axis of a
// simply supported 3D beam (node 0 holds the translations and the twist Rx, the last node the
// transverse translations), offset e along the lateral l = e_x x n (n = z, up: l = -y). The
// weight W = m g at the contact point is the force -W z at X_axis(a) + e l: its moment about
// the axis is T = (e l x -W z) . x = W e, and the twist is that of a shaft held at x = 0 and
// free at x = L under a torque T at a: theta_x(x) = T min(x, a) / (G J). The deflection is the
// pinned-pinned beam's under W at a (x <= a: w = -W b x (L^2 - b^2 - x^2) / (6 E I_y L),
// b = L - a; the mirror formula beyond), the same as without the offset: the load passes
// through the section's centre only by its moment. Linear torsion and Hermite bending elements
// are exact at the nodes for a point load (consistent nodal loads, 1D), so the static solution
// of the reduced model with all modes kept, K eta = F, equals these at every node to the
// round-off of the modal sum: measured ~1e-14 of the peak; tolerance 1e-10.
BOOST_AUTO_TEST_CASE(static_eccentric_load_twists_the_beam_by_the_closed_form) {
  const double L = 10.0, a = 3.7, e = 0.25, m = 500.0, g = 9.81;
  const BeamSection sec = section3d();
  auto build = [&](double offset) {
    ModelSpec spec;
    spec.structure = makeBeam(3, L, 10, sec, MassKind::Consistent, BeamEnds::PinnedPinned);
    Rail rail = wholeBeamRail(spec.structure, 2.0, 2.0);
    rail.offset = Eigen::Vector3d(0, -offset, 0);  // e l, l = x X z = -y
    spec.rails = {rail};
    Eigen::VectorXd masses(1);
    masses << m;
    Eigen::MatrixX3d at(1, 3);
    at << a, -offset, 0;
    spec.vehicle = makeWheelSet(3, masses, at);
    spec.wheels = {Wheel{0, 0}};
    spec.gravity = Eigen::Vector3d(0, 0, -g);
    spec.structure_gravity = false;
    spec.structure_modes = spec.structure.numDofs();
    return spec;
  };
  Eigen::VectorXd q[2];
  for (int run = 0; run < 2; ++run) {
    const ModelSpec spec = build(run == 0 ? e : 0.0);
    const ReducedModel model(spec);
    BOOST_TEST(model.modelTerms().contact_offset == (run == 0));
    Workspace ws(model);
    evaluate(model, ws, 0.0, 0.0, 0.0, 0.0, Side::kAhead);
    const Eigen::VectorXd eta = ws.K.ldlt().solve(ws.F);
    q[run] = model.structureModes().phi * eta;
  }
  const FeModel beam = makeBeam(3, L, 10, sec, MassKind::Consistent, BeamEnds::PinnedPinned);
  const double W = m * g, T = W * e, b = L - a;
  const double theta_peak = T * a / (sec.G * sec.J);
  const double w_peak = W * a * a * b * b / (3 * sec.E * sec.Iy * L);
  double err_t = 0, err_w = 0, diff_w = 0, untwisted = 0;
  for (int i = 0; i < beam.numNodes(); ++i) {
    const double x = beam.nodes(i, 0);
    const double theta = T * std::min(x, a) / (sec.G * sec.J);
    const double w = x <= a ? -W * b * x * (L * L - b * b - x * x) / (6 * sec.E * sec.Iy * L)
                            : -W * a * (L - x) * (L * L - a * a - (L - x) * (L - x)) / (6 * sec.E * sec.Iy * L);
    const int rx = beam.dof(i, Rx), uz = beam.dof(i, Uz);
    if (rx >= 0) {
      err_t = std::max(err_t, std::abs(q[0](rx) - theta));
      untwisted = std::max(untwisted, std::abs(q[1](rx)));
    }
    if (uz >= 0) {
      err_w = std::max(err_w, std::abs(q[0](uz) - w));
      diff_w = std::max(diff_w, std::abs(q[0](uz) - q[1](uz)));
    }
  }
  BOOST_TEST_MESSAGE("eccentric load: twist error " << err_t << " of " << theta_peak << " rad, deflection error "
                                                    << err_w << " of " << w_peak << " m, change by the offset "
                                                    << diff_w << " m");
  BOOST_TEST(err_t < 1e-10 * theta_peak);
  BOOST_TEST(err_w < 1e-10 * w_peak);
  BOOST_TEST(diff_w < 1e-10 * w_peak);
  BOOST_TEST(untwisted < 1e-10 * theta_peak);  // without the offset the load does not twist
}

namespace {

// A 3D simply supported beam crossed by a point mass on a rail offset above and beside its
// axis (the normal offset couples vertical bending to the axial motion of the contact point,
// the lateral one the twist to its vertical motion). The mass starts on the beam at 1 m and
// stops at 17 m of 20 m: no entry or exit over a rotating end (there the contact point would
// jump by theta x c).
nlohmann::json offsetScene() {
  return nlohmann::json::parse(R"({
    "structure": {"type": "beam", "dim": 3, "length": 20.0, "elements": 20,
                  "E": 2.1e11, "A": 0.1, "Iz": 0.01, "Iy": 0.004, "J": 0.002, "G": 8.1e10,
                  "mass_per_length": 1000.0, "modes": 16},
    "rails": [{"along": "beam", "offset": {"normal": 0.5, "lateral": 0.4}}],
    "vehicle": {"type": "point_mass", "mass": 8000.0, "offset": 1.0},
    "motion": {"type": "constant_speed", "speed": 20.0},
    "loads": {"gravity": [0.0, 0.0, -9.81], "gravity_on_structure": false},
    "integrator": {"steps": 2000},
    "time": {"end": 0.8},
    "output": {"samples": 200, "probes": [{"label": "midspan", "rail": 0, "fraction": 0.5, "component": "Uz"}]}
  })");
}

}  // namespace

// The energy balance dE/dt = P_drive + ... (docs/theory.md, "Energy balance") holds exactly for
// the reduced model when G_s = dG/ds and G_ss = d2G/ds2, with the drive power -s' F_c . (G_s q1b
// + p_s): it checks the offset's share of G_s and G_ss (they enter D_alpha, K_beta, K_gamma
// and the wheel velocity) against the energy. Measured: residual 1.19e-4 at dt, 2.9e-5 at dt/2
// (the integrator's second order: the bound < 1e-3 and the ratio > 3 of the irregularity test);
// without the offset in G_s or in G_ss the kinematics is inconsistent and the residual is of the
// order of the energy the offset exchanges (measured 0.15 and 0.13), far more than 30 times the
// consistent run's (30: a factor that the consistent residual, falling as dt^2, cannot reach
// by a change of step of less than 5).
BOOST_AUTO_TEST_CASE(energy_balance_closes_with_the_offset_and_fails_without_its_derivatives) {
  const Scene sc = parseScene(offsetScene().dump(), "offset.json");
  const ReducedModel model(sc.model);
  BOOST_TEST(model.modelTerms().contact_offset);
  RunSpec run = sc.run;
  const RunResult a = simulate(model, run);
  run.integrator.dt /= 2;
  const RunResult b = simulate(model, run);
  BOOST_REQUIRE(a.ok);
  BOOST_REQUIRE(b.ok);
  BOOST_TEST_MESSAGE("energy residual " << a.energy_balance_max << " at dt, " << b.energy_balance_max
                                        << " at dt/2; vibration energy " << a.vibration_energy_max << " J");
  const std::vector<std::string> names = a.terms.names();
  BOOST_TEST((std::find(names.begin(), names.end(), "G offset theta x c") != names.end()));
  BOOST_TEST(a.energy_balance_max < 1e-3);
  BOOST_TEST(a.energy_balance_max / b.energy_balance_max > 3.0);
  for (int drop = 0; drop < 2; ++drop) {
    ModelSpec spec = sc.model;
    (drop == 0 ? spec.rails[0].offset_slope : spec.rails[0].offset_curvature) = false;
    const RunResult c = simulate(ReducedModel(spec), sc.run);
    BOOST_REQUIRE(c.ok);
    BOOST_TEST_MESSAGE("without the offset in " << (drop == 0 ? "G_s" : "G_ss") << ": " << c.energy_balance_max);
    BOOST_TEST(c.energy_balance_max > 30 * a.energy_balance_max);
  }
}

// The scene key: the wheel is placed on the running line (axis + offset in the track frame,
// n = -g without its part along the track, l = e x n), and the reader rejects what it cannot use.
BOOST_AUTO_TEST_CASE(scene_offset_places_the_wheel_on_the_running_line) {
  const Scene sc = parseScene(offsetScene().dump(), "offset.json");
  // Travel x, n = z, l = x X z = -y: c = 0.5 z - 0.4 y.
  BOOST_TEST((sc.model.rails[0].offset - Eigen::Vector3d(0, -0.4, 0.5)).norm() < 1e-15);
  BOOST_TEST((sc.model.vehicle.nodes.row(0) - Eigen::RowVector3d(1.0, -0.4, 0.5)).norm() < 1e-15);
  auto error = [](const nlohmann::json& j) {
    try {
      parseScene(j.dump(), "offset.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  nlohmann::json j = offsetScene();
  j["rails"][0]["offset"] = {{"normal", 0.5}, {"lateal", 0.4}};
  std::string m = error(j);
  BOOST_TEST(m.find("offset.json:rails[0].offset.lateal") != std::string::npos, m);
  BOOST_TEST(m.find("did you mean \"lateral\"") != std::string::npos, m);
  j["rails"][0]["offset"] = 0.5;
  m = error(j);
  BOOST_TEST(m.find("offset.json:rails[0].offset: found 0.5, expected an object {\"normal\": h, \"lateral\": e}") !=
                 std::string::npos,
             m);
  j["rails"][0]["offset"] = {{"normal", "high"}};
  m = error(j);
  BOOST_TEST(m.find("offset.json:rails[0].offset.normal: found \"high\"") != std::string::npos, m);
}

// The library refuses what a ModelSpec built in code can hold and the scene cannot: a
// non-finite offset, one along the rail, one out of the plane of a planar model, one on a rail
// without rotations, and a wheel that is not on the running line; each message names the rail's
// key and the value.
BOOST_AUTO_TEST_CASE(bad_offsets_are_refused_with_the_rail_key_and_value) {
  auto message = [](const FeModel& beam, const Eigen::Vector3d& c, const Eigen::Vector3d& wheel) {
    Rail rail = wholeBeamRail(beam, 1.0, 1.0);
    rail.offset = c;
    try {
      ContactKinematics ck(beam, oneNode(beam.dim, wheel), {rail}, {Wheel{0, 0}});
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const FeModel b3 = makeBeam(3, 4.0, 4, section3d(), MassKind::Consistent, BeamEnds::PinnedPinned);
  const FeModel b2 = makeBeam(2, 4.0, 4, section3d(), MassKind::Consistent, BeamEnds::PinnedPinned);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::string m = message(b3, Eigen::Vector3d(0, nan, 0.1), Eigen::Vector3d(0.5, 0, 0.1));
  BOOST_TEST(m.find("rails[0].offset: found [0, nan, 0.1] m, expected finite components") != std::string::npos, m);
  m = message(b3, Eigen::Vector3d(0.05, 0, 0.1), Eigen::Vector3d(0.5, 0, 0.1));
  BOOST_TEST(m.find("rails[0].offset: found [0.05, 0, 0.1] m, expected an offset perpendicular to the rail") != std::string::npos, m);
  m = message(b2, Eigen::Vector3d(0, 0.1, 0.1), Eigen::Vector3d(0.5, 0.1, 0));
  BOOST_TEST(m.find("rails[0].offset: found [0, 0.1, 0.1] m, expected no out-of-plane") != std::string::npos, m);
  m = message(b3, Eigen::Vector3d(0, 0.1, 0.2), Eigen::Vector3d(0.5, 0, 0));  // the wheel on the axis
  BOOST_TEST(m.find("vehicle.wheels[0]: node 0 is 0.223607 m off the line of rail 0") != std::string::npos, m);
  BOOST_TEST(m.find("moved by the rail's offset") != std::string::npos, m);
  FeModel stiff = b3;  // every rotation of the rail's nodes fixed
  std::vector<Support> fix;
  for (int n = 0; n < stiff.numNodes(); ++n) fix.push_back(Support{n, {false, false, false, true, true, true}});
  applySupports(stiff, fix);
  m = message(stiff, Eigen::Vector3d(0, 0.1, 0.2), Eigen::Vector3d(0.5, 0.1, 0.2));
  BOOST_TEST(m.find("rails[0].offset: found [0, 0.1, 0.2] m, but no node of rail 0 has a free rotational DOF") != std::string::npos, m);
  BOOST_TEST(message(b3, Eigen::Vector3d(0, 0.1, 0.2), Eigen::Vector3d(0.5, 0.1, 0.2)) == "no error");
}
