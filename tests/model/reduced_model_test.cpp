// Tests of lib/include/flextrack/model/reduced_model.hpp: Eq. (62) against the full constrained
// model built here by direct elimination with Tbar (Eq. 15), with no modal truncation.
#include <boost/test/unit_test.hpp>

#include <Eigen/Dense>
#include <random>

#include "common/core_fixtures.hpp"
#include "common/full_model.hpp"
#include "common/fixtures.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "flextrack/algorithm/evaluate.hpp"
#include "flextrack/algorithm/low_rank.hpp"
#include "flextrack/algorithm/recover.hpp"
#include "flextrack/algorithm/velocity_jump.hpp"

using namespace flextrack;
using flextrack::testing::buildFull;
using flextrack::testing::chain;
using flextrack::testing::compareWithFull;
using flextrack::testing::FullModel;

namespace {

// A planar scene: pinned-pinned beam of 6 elements, spring vehicle on 2 wheels; or a spatial
// one: free-free box truss of 3 bays, spring vehicle with 3 wheels on two longerons.
ModelSpec makeSpec(int dim, bool all_modes, int m1 = 0) {
  ModelSpec spec = testing::fullModelScene(dim);
  const int n2i = spec.vehicle.numDofs() - dim * static_cast<int>(spec.wheels.size());
  spec.structure_modes = all_modes ? spec.structure.numDofs() : m1;
  spec.vehicle_modes = all_modes ? n2i : 0;
  testing::setRayleighDamping(spec);  // general: K_alpha, K~_alpha do not vanish
  return spec;
}

}  // namespace

// Tolerance: both sides solve systems with cond(M) ~ 1e4 and mix O(1e3) stiffness terms;
// 1e-8 of the largest acceleration (force) is ~1e4 * eps * (force scale / mass scale) with margin.
BOOST_AUTO_TEST_CASE(all_modes_reduced_model_equals_full_constrained_model) {
  std::mt19937 rng(11);
  for (int dim : {2, 3}) {
    const ModelSpec spec = makeSpec(dim, true);
    const ReducedModel model(spec);
    BOOST_TEST(model.m1() == spec.structure.numDofs());
    Workspace ws(model);
    // The full model is Eq. (62)'s constrained linear model: a free structure's s''K_rot
    // (second order in its rotation, docs/theory.md "Free structures") is not in it.
    ws.terms.free_rotation = false;
    for (double s : {-0.2, 0.35, 1.0, 2.2}) {  // wheels on the approach, inside elements, on a node
      const auto [acc, force, free_force] = compareWithFull(spec, model, ws, s, 3.0, -1.5, rng);
      BOOST_TEST(acc < 1e-8);
      BOOST_TEST(force < 1e-8);
    }
  }
}

// The same with a rail profile on every rail (docs/theory.md, "Track irregularity: the rail profile
// in p(s)"): p = s e + r(s), so the full model has pbar, pbar_s, pbar_ss of the profile, and the
// reduced model's K~0 r (the spring vehicles are statically indeterminate on their wheels: Kcc !=
// 0), s' K~_alpha r_s (Rayleigh vehicle damping), s'' K~_beta p_s and s'^2 K~_gamma p_ss must
// reproduce it. Planar: a harmonic vertical profile; spatial: a table (vertical) and a harmonic
// lateral profile on rail 0, a harmonic on rail 1. Same tolerance as above.
BOOST_AUTO_TEST_CASE(all_modes_reduced_model_with_a_rail_profile_equals_full_constrained_model) {
  std::mt19937 rng(12);
  for (int dim : {2, 3}) {
    ModelSpec spec = makeSpec(dim, true);
    // One wheel more than makeSpec's (3 in 2D, 4 in 3D on a point body): the spring vehicle is
    // then statically indeterminate on its wheels, Kcc != 0, and K~0 r acts.
    Eigen::MatrixX3d w(dim + 1, 3);
    if (dim == 2)
      w << 1.3, 0, 0, 2.1, 0, 0, 2.9, 0, 0;
    else
      w << 0.4, 0, 0, 1.7, 0, 0, 1.1, 1.0, 0, 0.3, 1.0, 0;
    spec.vehicle = dim == 2 ? testing::springVehicle(2, w, Eigen::Vector3d(2.0, 0.8, 0), 4e5, 20, 300)
                            : testing::springVehicle(3, w, Eigen::Vector3d(1.0, 0.5, 0.9), 4e5, 5, 60);
    spec.wheels = dim == 2 ? std::vector<Wheel>{{0, 0}, {1, 0}, {2, 0}} : std::vector<Wheel>{{0, 0}, {1, 0}, {2, 1}, {3, 1}};
    spec.vehicle_modes = spec.vehicle.numDofs() - dim * static_cast<int>(spec.wheels.size());
    auto ti = std::make_shared<TrackIrregularity>();
    auto h1 = std::make_shared<RailProfile>(RailProfile::harmonics({{3e-3, 1.7, 0.4}, {1e-3, 0.6, -1.0}}));
    std::vector<double> x, y;
    for (int i = 0; i <= 200; ++i) {
      x.push_back(-4.0 + 0.06 * i);
      y.push_back(2e-3 * std::cos(1.9 * x.back()) + 1e-3 * x.back() / 8);
    }
    auto tab = std::make_shared<RailProfile>(RailProfile::table(x, y));
    if (dim == 2)
      ti->rails = {RailIrregularity{h1, nullptr}};
    else
      ti->rails = {RailIrregularity{tab, std::make_shared<RailProfile>(RailProfile::harmonics({{2e-3, 0.9, 0.0}}))},
                   RailIrregularity{h1, nullptr}};
    spec.irregularity = ti;
    const ReducedModel model(spec);
    const TermSet& t = model.modelTerms();
    BOOST_TEST(t.irregularity);
    BOOST_TEST(t.k0_tilde_r);
    BOOST_TEST(t.k_alpha_tilde);
    BOOST_TEST(t.k_gamma_tilde);
    Workspace ws(model);
    ws.terms.free_rotation = false;  // not in the full model of Eq. (62) (see above)
    for (double s : {-0.2, 0.35, 1.0, 2.2}) {
      const auto [acc, force, free_force] = compareWithFull(spec, model, ws, s, 3.0, -1.5, rng);
      BOOST_TEST(acc < 1e-8);
      BOOST_TEST(force < 1e-8);
    }
    // Control: without any one of the profile's terms the accelerations or the contact forces
    // differ (at s = 1.0, wheels on the structure) by far more than the tolerance (s' K~_alpha
    // r_s is the smallest: the Rayleigh damping 0.2 M2 + 1e-4 K2 is light).
    for (int drop = 0; drop < 4; ++drop) {
      Workspace w(model);
      w.terms.free_rotation = false;  // not in the full model of Eq. (62) (see above)
      bool& term = drop == 0 ? w.terms.k0_tilde_r : drop == 1 ? w.terms.k_alpha_tilde : drop == 2 ? w.terms.k_beta_tilde : w.terms.k_gamma_tilde;
      term = false;
      const auto [acc, force, free_force] = compareWithFull(spec, model, w, 1.0, 3.0, -1.5, rng);
      BOOST_TEST_MESSAGE("dim " << dim << ", without profile term " << drop << ": accelerations off by " << acc
                                << ", forces by " << force);
      BOOST_TEST(std::max(acc, force) > 1e-6);
    }
  }
}

// The same with a contact offset on every rail (docs/theory.md, "Contact offset"): the wheels run
// on a line off the beam axis and the full model's G, G_s, G_ss are built independently of the
// library's offset code (testing::denseGOffsetReference: axis interpolation + theta x c,
// derivatives by exact polynomial differentiation). Planar beam, offset along the normal (the axial
// row gains -h theta_z); the spatial box truss of makeSpec (longerons without twist: bending
// rotations only), offsets above and beside both longerons; a spatial beam with its twist, wheel
// set on a rail above and beside the axis (torsion couples to the vertical and lateral rows). Same
// tolerance as above: the polynomial derivatives add round-off ~ 320 eps / (12 h^2) = 6e-11 (h =
// 0.01 m) relative to G_ss ~ 12 / l^2, well below it. Control: without the offset's share of G_s
// (Rail::offset_slope) the reduced model differs by far more.
BOOST_AUTO_TEST_CASE(all_modes_reduced_model_with_a_contact_offset_equals_full_constrained_model) {
  std::mt19937 rng(13);
  for (int variant = 0; variant < 3; ++variant) {
    ModelSpec spec = makeSpec(variant == 0 ? 2 : 3, true);
    if (variant == 0) {
      spec.rails[0].offset = Eigen::Vector3d(0, 0.35, 0);
    } else if (variant == 1) {
      spec.rails[0].offset = Eigen::Vector3d(0, 0.1, 0.25);
      spec.rails[1].offset = Eigen::Vector3d(0, -0.15, 0.3);
    } else {
      spec.structure = makeBeam(3, 6.0, 6, testBeamSection(), MassKind::Consistent, BeamEnds::PinnedPinned);
      Rail r;
      r.elements = chain(spec.structure, {0, 1, 2, 3, 4, 5, 6});
      r.approach_length = r.exit_length = 3;
      r.offset = Eigen::Vector3d(0, -0.3, 0.4);
      spec.rails = {r};
      Eigen::MatrixX3d w(2, 3);
      w << 1.3, 0, 0, 2.9, 0, 0;
      spec.vehicle = makeWheelSet(3, Eigen::Vector2d(300, 200), w);
      spec.wheels = {Wheel{0, 0}, Wheel{1, 0}};
      spec.structure_modes = spec.structure.numDofs();
      spec.vehicle_modes = 0;
    }
    for (const Wheel& w : spec.wheels) spec.vehicle.nodes.row(w.node) += spec.rails[w.rail].offset.transpose();
    const ReducedModel model(spec);
    BOOST_TEST(model.modelTerms().contact_offset);
    Workspace ws(model);
    ws.terms.free_rotation = false;  // not in the full model of Eq. (62) (see above)
    for (double s : {-0.2, 0.35, 1.0, 2.2}) {
      const auto [acc, force, free_force] = compareWithFull(spec, model, ws, s, 3.0, -1.5, rng);
      (void)free_force;
      BOOST_TEST_MESSAGE("offset variant " << variant << ", s = " << s << ": accelerations " << acc << ", forces " << force);
      BOOST_TEST(acc < 1e-8);
      BOOST_TEST(force < 1e-8);
    }
    ModelSpec dropped = spec;
    for (Rail& r : dropped.rails) r.offset_slope = false;
    const ReducedModel wrong(dropped);
    Workspace w(wrong);
    const auto [acc, force, free_force] = compareWithFull(spec, wrong, w, 1.0, 3.0, -1.5, rng);
    (void)free_force;
    BOOST_TEST_MESSAGE("offset variant " << variant << " without the offset in G_s: accelerations " << acc << ", forces " << force);
    BOOST_TEST(std::max(acc, force) > 1e-6);
  }
}

// A parked vehicle (s' = s'' = 0 throughout) keeps all of its damping. The run drops the
// motion terms (termsForRun), but the body-2 damping blocks of D0 on the contact coordinates
// (B^T Dcc B, Dnc B) do not depend on the motion. Gated on the s' K_alpha term, they would
// vanish with it: the accelerations would differ from the full model by up to 4.8e-7 of their
// scale and the contact forces by 2.4e-5 (D2 = 2 M2 + 1e-4 K2).
BOOST_AUTO_TEST_CASE(parked_vehicle_keeps_its_contact_damping) {
  std::mt19937 rng(5);
  for (int dim : {2, 3}) {
    ModelSpec spec = makeSpec(dim, true);
    // D2 = 2 M2 + 1e-4 K2: with the blocks gated on s' K_alpha, a run with it stops as "unstable".
    spec.vehicle_damping.alpha = 2.0;
    const ReducedModel model(spec);
    Workspace ws(model);
    ws.terms.free_rotation = false;  // not in the full model of Eq. (62) (see above)
    const std::shared_ptr<const MotionProfile> parked = makeConstantSpeed(0.8, 0.0);
    ws.terms = termsForRun(model, *parked, 0.0, 1.0);
    BOOST_TEST(!ws.terms.k_alpha);  // s' K_alpha is zero for a parked vehicle: not computed
    BOOST_TEST(ws.terms.vehicle_contact_damping);
    for (double s : {0.35, 1.0, 2.2}) {
      const auto [acc, force, free_force] = compareWithFull(spec, model, ws, s, 0.0, 0.0, rng);
      BOOST_TEST_MESSAGE("parked, dim " << dim << ", s = " << s << ": accelerations " << acc << ", forces " << force);
      BOOST_TEST(acc < 1e-8);
      BOOST_TEST(force < 1e-8);
    }
  }
}

BOOST_AUTO_TEST_CASE(stationary_vehicle_frequencies_equal_full_coupled_eigenvalues) {
  // s' = 0: Eq. (62) is LTI (M0, K0). Independent reference: the coupled FE system with the
  // contact as a linear constraint A qbar = 0, A = [-G, 0; I on q2b], eliminated through a
  // null-space basis Z of A (Eigen FullPivLU kernel) - not through Tbar.
  for (int dim : {2, 3}) {
    const ModelSpec spec = makeSpec(dim, true);
    const ReducedModel model(spec);
    Workspace ws(model);
    ws.terms.free_rotation = false;  // not in the full model of Eq. (62) (see above)
    ws.terms.structure_damping = ws.terms.vehicle_damping = false;
    const double s = 0.45;
    evaluate(model, ws, s, 0.0, 0.0, 0.0, Side::kAhead);
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> red(ws.K, ws.M0);
    const FullModel f = buildFull(spec, model.contact(), s, Side::kAhead);
    Eigen::MatrixXd G, Gs, Gss;
    testing::denseG(model.contact(), f.n1, s, Side::kAhead, G, Gs, Gss);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(f.b.size(), f.n1 + f.n2);
    A.leftCols(f.n1) = -G;
    for (size_t c = 0; c < f.b.size(); ++c) A(c, f.n1 + f.b[c]) = 1;
    const Eigen::MatrixXd Z = Eigen::FullPivLU<Eigen::MatrixXd>(A).kernel();
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> full(Z.transpose() * f.Kb * Z, Z.transpose() * f.Mb * Z);
    BOOST_REQUIRE(red.eigenvalues().size() == full.eigenvalues().size());
    const double top = full.eigenvalues().maxCoeff();
    for (int k = 0; k < red.eigenvalues().size(); ++k) {
      // Same eigenproblem in two bases: agreement to round-off relative to the top
      // eigenvalue (the rigid/low ones are resolved only to eps * lambda_max).
      BOOST_TEST(std::abs(red.eigenvalues()(k) - full.eigenvalues()(k)) < 1e-9 * top);
    }
    // Truncated to m1 structure modes (2D) the reduced model is a Ritz subspace of the
    // constrained system, and the mode sets are nested: the first eigenvalue decreases
    // monotonically to the full one as m1 grows (Rayleigh-Ritz), never below it.
    if (dim == 2) {
      double prev = std::numeric_limits<double>::infinity();
      for (int m1 : {3, 6, 12}) {
        const ReducedModel small(makeSpec(2, false, m1));
        Workspace w2(small);
        evaluate(small, w2, s, 0.0, 0.0, 0.0, Side::kAhead);
        Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> rm(w2.K, w2.M0);
        const double l1r = rm.eigenvalues()(0);
        BOOST_TEST(l1r >= full.eigenvalues()(0) * (1 - 1e-12));
        BOOST_TEST(l1r <= prev * (1 + 1e-12));
        prev = l1r;
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(terms_vanish_where_the_scene_does_not_need_them) {
  // Modal (Eq. 28) vehicle damping: K_alpha and K~_alpha vanish; straight rails and a
  // translation-invariant vehicle: K~0 p vanishes; no m2: no eta_2 block.
  ModelSpec spec = makeSpec(2, false, 6);
  spec.vehicle_damping = DampingSpec{};
  spec.vehicle_damping.kind = DampingSpec::Kind::Modal;
  spec.vehicle_damping.ratio = 0.02;
  spec.vehicle_modes = 1;
  const ReducedModel model(spec);
  const TermSet& t = model.modelTerms();
  BOOST_TEST(!t.k_alpha);
  BOOST_TEST(!t.k_alpha_tilde);
  BOOST_TEST(!t.k0_tilde);
  BOOST_TEST(t.vehicle_modes);
  BOOST_TEST(!t.k_gamma_tilde);
  BOOST_TEST(model.Dcc().cwiseAbs().maxCoeff() == 0.0);
  // General (Rayleigh) vehicle damping couples the contact DOFs: K_alpha is needed.
  const ReducedModel general(makeSpec(2, false, 6));
  BOOST_TEST(general.modelTerms().k_alpha);
  // A vehicle with a spring to ground on a wheel is not translation invariant: K~0 p is needed.
  ModelSpec grounded = makeSpec(2, false, 6);
  Eigen::SparseMatrix<double> extra(grounded.vehicle.numDofs(), grounded.vehicle.numDofs());
  extra.insert(0, 0) = 1e4;
  grounded.vehicle.K += extra;
  BOOST_TEST(ReducedModel(grounded).modelTerms().k0_tilde);
  std::vector<std::string> names = t.names();
  BOOST_TEST((std::find(names.begin(), names.end(), "eta_2") != names.end()));
}

BOOST_AUTO_TEST_CASE(evaluate_is_repeatable_and_bad_specs_throw) {
  const ReducedModel model(makeSpec(2, false, 5));
  Workspace a(model), b(model);
  evaluate(model, a, 0.7, 2.0, 0.5, 0.1, Side::kAhead);
  evaluate(model, b, 2.1, 1.0, 0.0, 0.0, Side::kAhead);
  evaluate(model, b, 0.7, 2.0, 0.5, 0.1, Side::kAhead);
  BOOST_TEST((a.M0 - b.M0).norm() == 0.0);
  BOOST_TEST((a.K - b.K).norm() == 0.0);
  BOOST_TEST((a.F - b.F).norm() == 0.0);
  ModelSpec bad = makeSpec(2, false, 5);
  bad.structure_modes = bad.structure.numDofs() + 1;
  BOOST_CHECK_THROW(ReducedModel{bad}, std::invalid_argument);
  ModelSpec loose = makeSpec(2, false, 5);
  // Two bars on one line from the body node: with the wheels held it can still move
  // perpendicular to them -> K_2ii singular (Eq. 25 needs it non-singular).
  Eigen::MatrixX3d w(2, 3);
  w << 1.3, 0, 0, 2.9, 0, 0;
  loose.vehicle = testing::springVehicle(2, w, Eigen::Vector3d(2.0, 0.0, 0), 4e5, 20, 300);
  try {
    ReducedModel m{loose};
    BOOST_FAIL("a singular K_2ii was accepted");
  } catch (const std::invalid_argument& e) {
    BOOST_TEST(std::string(e.what()).find("K_2ii") != std::string::npos);
  }
}

// The velocity update at a switch point (docs/theory.md, "Switch points: the velocity jump"): in
// the full coordinates it is a plastic impulse along the eliminated constraint, T^T Mbar (qbar'+ -
// qbar'-) = 0, and the energy it dissipates, returned by velocityJump, is 1/2 |qbar'+ - qbar'-|^2
// in the Mbar norm, both computed here from the FE matrices and the dense G of each side.
BOOST_AUTO_TEST_CASE(velocity_update_is_a_plastic_impulse_and_reports_its_loss) {
  std::mt19937 rng(3);
  std::normal_distribution<double> nd;
  const ModelSpec spec = makeSpec(2, true);
  const ReducedModel model(spec);
  Workspace before(model), after(model);
  Recovered rec(model);
  const int n = model.size(), m1 = model.m1(), m2 = model.m2();
  // Wheel 0 (at x = 1.3 on the vehicle mesh) on node 2 of the 1 m elements: s = 0.7.
  const double s = 0.7, sd = 4.0;
  evaluate(model, before, s, sd, 0.0, 0.0, Side::kBehind);
  evaluate(model, after, s, sd, 0.0, 0.0, Side::kAhead);
  Eigen::VectorXd eta(n), eta_d(n);
  for (int k = 0; k < n; ++k) {
    eta(k) = 1e-3 * nd(rng);
    eta_d(k) = 1e-2 * nd(rng);
  }
  // Physical velocities of both bodies (structure DOFs, then vehicle DOFs) on one side.
  const FullModel fb = buildFull(spec, model.contact(), s, Side::kBehind), fa = buildFull(spec, model.contact(), s, Side::kAhead);
  const VehicleReduction& red = model.vehicleReduction();
  auto velocity = [&](const Workspace& ws, const Eigen::VectorXd& v) {
    recover(model, ws, eta, v, Eigen::VectorXd::Zero(n), 0.0, rec);
    Eigen::VectorXd q(fb.n1 + fb.n2);
    q.head(fb.n1) = model.structureModes().phi * v.head(m1);
    q.tail(fb.n2) = red.phiTilde2 * rec.q2b_dot + red.phi2n * v.tail(m2);
    return q;
  };
  const Eigen::VectorXd v_minus = velocity(before, eta_d);
  Eigen::VectorXd eta_d_plus = eta_d;
  const double loss = velocityJump(model, before, after, sd, eta, eta_d_plus);
  const Eigen::VectorXd dv = velocity(after, eta_d_plus) - v_minus;
  const Eigen::VectorXd impulse = fa.T.transpose() * (fa.Mb * dv);  // generalized momentum change
  const Eigen::VectorXd p_scale = fa.T.transpose() * (fa.Mb * v_minus);
  const double loss_full = 0.5 * dv.dot(fa.Mb * dv);
  BOOST_TEST_MESSAGE("velocity update: |T^T Mbar dv| " << impulse.cwiseAbs().maxCoeff() << " of "
                                                       << p_scale.cwiseAbs().maxCoeff() << ", loss " << loss
                                                       << " J, full " << loss_full << " J");
  // The jump is real here (the axial rows of G_s jump at a node of linear axial interpolation).
  BOOST_TEST(loss_full > 0);
  // Round-off of M0 solves (cond ~ 1e4) and sums of O(1) products: 1e-10 relative.
  BOOST_TEST(impulse.cwiseAbs().maxCoeff() < 1e-10 * p_scale.cwiseAbs().maxCoeff());
  BOOST_TEST(std::abs(loss - loss_full) < 1e-9 * loss_full);
  (void)fb;
}

// The diagonal-plus-low-rank form of Eq. (62) (evaluateLowRank, used by the collocation
// integrators) against the dense matrices of evaluate(): diag(dX) + L Y_X = X for M0, C, K and
// the same F, with every term on (Rayleigh damping of both bodies: dense Dcc, Dnc, Dnn and
// K_alpha; accelerating motion: K_beta; a rail profile: its forces), in 2D and 3D, with the
// vehicle's modes kept, at wheels on the approach, inside elements and on a node. The two
// forms sum the same products in a different order: they agree to a few ulps of the largest
// entry (1e-13 relative: ~450 eps). Control: a damping matrix projected on the modes is dense
// and has no such form.
BOOST_AUTO_TEST_CASE(low_rank_form_equals_the_dense_matrices) {
  for (int dim : {2, 3}) {
    ModelSpec spec = makeSpec(dim, false, 8);
    spec.vehicle_modes = spec.vehicle.numDofs() - dim * static_cast<int>(spec.wheels.size());
    auto ti = std::make_shared<TrackIrregularity>();
    auto h = std::make_shared<RailProfile>(RailProfile::harmonics({{3e-3, 1.7, 0.4}}));
    ti->rails.assign(spec.rails.size(), RailIrregularity{h, dim == 3 ? h : nullptr});
    spec.irregularity = ti;
    const ReducedModel model(spec);
    BOOST_TEST(model.m2() > 0);
    Workspace ws(model), wl(model);
    ws.terms = wl.terms = model.modelTerms();
    // The low-rank form holds Eq. (62)'s terms; a free structure's s''K_rot takes the dense form.
    ws.terms.free_rotation = wl.terms.free_rotation = false;
    BOOST_TEST(ws.terms.k_alpha);
    BOOST_TEST(ws.terms.vehicle_contact_damping);
    BOOST_TEST(hasLowRankForm(model, ws.terms));
    const int n = model.size(), r = lowRankOf(model);
    BOOST_TEST(r == model.nc() + model.m2());
    LowRankForm f;
    f.resize(n, r);
    for (double s : {-0.2, 0.35, 1.0, 2.2}) {
      evaluate(model, ws, s, 3.0, -1.5, 0.2, Side::kAhead);
      evaluateLowRank(model, wl, s, 3.0, -1.5, 0.2, Side::kAhead, f);
      const auto check = [&](const Eigen::VectorXd& d, const Eigen::MatrixXd& Y, const Eigen::MatrixXd& X, const char* what) {
        const Eigen::MatrixXd Xl = Eigen::MatrixXd(d.asDiagonal()) + f.L * Y;
        const double e = (Xl - X).cwiseAbs().maxCoeff() / X.cwiseAbs().maxCoeff();
        BOOST_TEST(e < 1e-13, what << " at s = " << s << " (dim " << dim << "): " << e);
      };
      check(f.dM, f.YM, ws.M0, "M0");
      check(f.dC, f.YC, ws.C, "C");
      check(f.dK, f.YK, ws.K, "K");
      BOOST_TEST((f.F - ws.F).cwiseAbs().maxCoeff() <= 1e-13 * ws.F.cwiseAbs().maxCoeff());
      BOOST_TEST((wl.B - ws.B).norm() == 0.0);
    }
  }
  ModelSpec dense = makeSpec(2, false, 6);
  dense.structure_damping.kind = DampingSpec::Kind::Matrix;
  Eigen::SparseMatrix<double> dashpot(dense.structure.numDofs(), dense.structure.numDofs());
  dashpot.insert(4, 4) = 50.0;  // one dashpot on the beam: phi_1^T D phi_1 couples the modes
  dense.structure.D = dashpot;
  const ReducedModel dm(dense);
  BOOST_TEST(!hasLowRankForm(dm, dm.modelTerms()));
}
