// Tests of the envelope along the deck and of the acceleration cutoff
// (flextrack/simulation/deck_envelope.hpp, flextrack/algorithm/acceleration_cutoff.hpp): the
// envelope at a probe's node against the probe's history, the points kept by "every", a
// filtered acceleration against a modal sum written here from the model's modes, and the
// EN 1990 cutoff on pinned beams against their closed-form frequencies.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <numbers>

#include "common/fixtures.hpp"
#include "flextrack/simulation/deck_envelope.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double L = 10, P = 1e4;
constexpr int kElements = 20, kModes = 6;  // bending modes 1..6 (testBeam2d's axial mode is the 8th)
constexpr int kNode = 5;                   // the probe's node, at x = 2.5 m

int column(const RunResult& r, const std::string& name) {
  for (size_t c = 0; c < r.columns.size(); ++c)
    if (r.columns[c] == name) return static_cast<int>(c);
  BOOST_FAIL("no column " + name);
  return -1;
}

// A force -P crossing the pinned beam `beam` at speed v (a massless point mass carries it).
ModelSpec movingForce(FeModel beam) {
  ModelSpec spec;
  spec.structure = std::move(beam);
  spec.structure_modes = kModes;
  spec.vehicle = makePointMass(2, 1e-9, Eigen::Vector3d::Zero());
  spec.wheels = {Wheel{0, 0}};
  spec.rails = {wholeBeamRail(spec.structure, 0, 1)};
  NodalLoad f;
  f.body = NodalLoad::Body::Vehicle;
  f.node = 0;
  f.component = Uy;
  f.value = -P;
  spec.loads = {f};
  return spec;
}

Probe railProbe(Probe::Quantity q, const std::string& label, AccelerationCutoff cutoff = {}) {
  Probe p;
  p.kind = Probe::Kind::RailPoint;
  p.position = L * kNode / kElements;
  p.component = Uy;
  p.quantity = q;
  p.label = label;
  p.acceleration_cutoff = cutoff;
  return p;
}

RunSpec crossing(double v) {
  RunSpec run;
  run.motion = makeConstantSpeed(0.0, v);
  run.integrator.dt = 5e-4;
  run.t_end = L / v;
  run.output_dt = 2e-3;
  return run;
}

AccelerationCutoff hz(double f) { return {AccelerationCutoff::Kind::Hz, f}; }

// Records eta'' at every output row (the state a probe's acceleration is read from).
class EtaDdotRecorder final : public RunObserver {
 public:
  bool record(const RunState& x, const Eigen::VectorXd&) override {
    rows.push_back(x.eta_ddot);
    return true;
  }
  std::vector<Eigen::VectorXd> rows;
};

// Max and min of a history column and their first times (as a probe's column envelope).
DeckExtremes historyExtremes(const RunResult& r, int c) {
  DeckExtremes e;
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const double v = r.rows[i](c), t = r.rows[i](0);
    if (i == 0 || v > e.max) e.max = v, e.t_max = t;
    if (i == 0 || v < e.min) e.min = v, e.t_min = t;
  }
  return e;
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_envelope_at_a_probe_node_is_the_probe_history_envelope) {
  const ReducedModel model(movingForce(testBeam2d(kElements)));
  RunSpec run = crossing(15.0);
  run.probes = {railProbe(Probe::Quantity::Displacement, "w"), railProbe(Probe::Quantity::Acceleration, "a"),
                railProbe(Probe::Quantity::Acceleration, "a30", hz(30))};
  // At the node's station exactly (a position one ulp off would interpolate into the element).
  for (Probe& p : run.probes) p.position = model.contact().stations(0)[kNode];
  for (const AccelerationCutoff& cut : {AccelerationCutoff{}, hz(30)}) {
    DeckEnvelopeSpec spec;
    spec.acceleration_cutoff = cut;
    DeckEnvelope deck(model, spec);
    HistoryRecorder history;
    const RunResult r = simulate(model, run, {&history, &deck});  // the history's rows are moved to r.rows
    BOOST_REQUIRE_MESSAGE(r.ok, r.message);
    BOOST_REQUIRE(!r.rows.empty());
    BOOST_REQUIRE_EQUAL(deck.points().size(), std::size_t(kElements + 1));
    BOOST_TEST(std::abs(deck.points()[kNode].s - L * kNode / kElements) < 1e-14);
    BOOST_TEST(deck.rows() == static_cast<long>(r.rows.size()));
    // The same functional of the same state at the same rows: equal doubles, times included.
    const DeckExtremes w = historyExtremes(r, column(r, "w [m]"));
    const DeckExtremes a = historyExtremes(r, column(r, cut.active() ? "a30 [m/s^2]" : "a [m/s^2]"));
    const DeckExtremes& ew = deck.at(kDeckDisplacement, kNode);
    const DeckExtremes& ea = deck.at(kDeckAcceleration, kNode);
    BOOST_TEST(ew.max == w.max);
    BOOST_TEST(ew.t_max == w.t_max);
    BOOST_TEST(ew.min == w.min);
    BOOST_TEST(ew.t_min == w.t_min);
    BOOST_TEST(ea.max == a.max);
    BOOST_TEST(ea.t_max == a.t_max);
    BOOST_TEST(ea.min == a.min);
    BOOST_TEST(ea.t_min == a.t_min);
    BOOST_TEST(deck.column(kDeckDisplacement) == "displacement [m]");
    BOOST_TEST(deck.column(kDeckAcceleration) == "acceleration [m/s^2]");
    // The supports do not move: the end nodes' envelope is zero to round-off.
    BOOST_TEST(std::abs(deck.at(kDeckDisplacement, 0).max) < 1e-15);
    BOOST_TEST(std::abs(deck.at(kDeckDisplacement, kElements).min) < 1e-15);
  }
}

BOOST_AUTO_TEST_CASE(every_keeps_the_end_nodes_and_refuses_below_one) {
  const ReducedModel model(movingForce(testBeam2d(kElements)));
  auto nodes = [&](int every) {
    std::vector<int> out;
    for (const DeckPoint& p : deckPoints(model.contact(), every)) {
      BOOST_TEST(p.s == model.contact().stations(0)[p.node]);
      out.push_back(p.node);
    }
    return out;
  };
  BOOST_TEST(nodes(1).size() == std::size_t(kElements + 1));
  BOOST_TEST(nodes(3) == (std::vector<int>{0, 3, 6, 9, 12, 15, 18, 20}), boost::test_tools::per_element());
  BOOST_TEST(nodes(4) == (std::vector<int>{0, 4, 8, 12, 16, 20}), boost::test_tools::per_element());
  BOOST_TEST(nodes(20) == (std::vector<int>{0, 20}), boost::test_tools::per_element());
  BOOST_TEST(nodes(50) == (std::vector<int>{0, 20}), boost::test_tools::per_element());
  for (int bad : {0, -2}) {
    DeckEnvelopeSpec spec;
    spec.every = bad;
    try {
      DeckEnvelope deck(model, spec);
      BOOST_FAIL("every = " << bad << " was accepted");
    } catch (const std::invalid_argument& e) {
      const std::string m = e.what();
      BOOST_TEST(m.find("output.envelope.every: found " + std::to_string(bad)) != std::string::npos, m);
    }
  }
}

BOOST_AUTO_TEST_CASE(a_filtered_acceleration_is_the_modal_sum_below_the_cutoff) {
  const ReducedModel model(movingForce(testBeam2d(kElements)));
  const Modes& modes = model.structureModes();
  const int d = model.spec().structure.dof(kNode, Uy);
  BOOST_REQUIRE(d >= 0);
  // The frequencies [Hz] of the kept modes, and the sum written out mode by mode below.
  Eigen::VectorXd f(modes.lambda.size());
  for (int j = 0; j < f.size(); ++j) f(j) = std::sqrt(modes.lambda(j)) / (2 * kPi);
  RunSpec run = crossing(15.0);
  Probe node_probe;
  node_probe.kind = Probe::Kind::StructureDof;
  node_probe.node = kNode;
  node_probe.component = Uy;
  node_probe.quantity = Probe::Quantity::Acceleration;
  node_probe.label = "node_a30";
  node_probe.acceleration_cutoff = hz(30);
  run.probes = {railProbe(Probe::Quantity::Acceleration, "a"), railProbe(Probe::Quantity::Acceleration, "a30", hz(30)),
                node_probe};
  HistoryRecorder history;
  EtaDdotRecorder eta;
  const RunResult r = simulate(model, run, {&history, &eta});
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  BOOST_REQUIRE_EQUAL(r.rows.size(), eta.rows.size());
  int below = 0;
  for (int j = 0; j < f.size(); ++j) below += f(j) <= 30 ? 1 : 0;
  BOOST_TEST(below == 3);  // f_n = n^2 x 2.31 Hz: 2.3, 9.2, 20.8 (36.9 is out)
  const int c_all = column(r, "a [m/s^2]"), c30 = column(r, "a30 [m/s^2]"), c_node = column(r, "node_a30 [m/s^2]");
  double high = 0, peak = 0;
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    double sum = 0, scale = 0;
    for (int j = 0; j < f.size(); ++j)
      if (f(j) <= 30) {
        const double term = modes.phi(d, j) * eta.rows[i](j);
        sum += term;
        scale += std::abs(term);
      }
    // The same terms summed in another order (Eigen's dot product): round-off of a sum of
    // six terms, a few eps times the sum of their magnitudes; 1e-13 leaves room for that.
    const double tol = 1e-13 * scale + 1e-300;
    BOOST_TEST(std::abs(r.rows[i](c30) - sum) <= tol, "t = " << r.rows[i](0) << ": " << r.rows[i](c30) << " vs " << sum);
    BOOST_TEST(std::abs(r.rows[i](c_node) - sum) <= tol);
    high = std::max(high, std::abs(r.rows[i](c_all) - r.rows[i](c30)));
    peak = std::max(peak, std::abs(r.rows[i](c_all)));
  }
  // The modes above 30 Hz carry part of the unfiltered acceleration: the filter removes something.
  BOOST_TEST(high > 1e-3 * peak);
}

BOOST_AUTO_TEST_CASE(the_en1990_cutoff_on_beams_of_known_frequencies) {
  // Pinned beams: f_n = n^2 pi / (2 l^2) sqrt(EI / m). The FE frequencies of 20 Hermite
  // elements are high by (k h)^4 / 2880 (k = n pi / l): 1.7e-5 for n = 3; tolerance 1e-4.
  const BeamSection base = testBeamSection();
  for (double stiffen : {1.0, 16.0}) {  // f1 = 2.31 Hz (30 Hz governs), 9.23 Hz (f3 = 83 Hz governs)
    BeamSection sec = base;
    sec.Iz *= stiffen;
    const FeModel beam = makeBeam(2, L, kElements, sec, MassKind::Consistent, BeamEnds::PinnedPinned);
    const ReducedModel model(movingForce(beam));
    const double f1 = kPi / (2 * L * L) * std::sqrt(sec.E * sec.Iz / (sec.rho * sec.A));
    const double expected = std::max({30.0, 1.5 * f1, 9 * f1});
    const ResolvedCutoff r = resolveCutoff({AccelerationCutoff::Kind::En1990, 0}, model.structureModes(), "x");
    BOOST_TEST_MESSAGE("f1 = " << f1 << " Hz: cutoff " << r.hz << " Hz (closed form " << expected << "), " << r.rule);
    BOOST_TEST(std::abs(r.hz - expected) <= 1e-4 * expected);
    int n_below = 0;  // closed-form frequencies up to the cutoff (none lies within 1e-4 of it but f3 itself)
    for (int n = 1; n <= kModes; ++n) n_below += n * n * f1 <= expected * (1 + 1e-4) ? 1 : 0;
    BOOST_TEST(r.flexible_below == n_below);
    BOOST_TEST(r.mask.sum() == n_below);
    BOOST_TEST(r.warning.empty(), r.warning);
  }
  // 1.5 f1 governs where f3 is close to f1 (not a beam): and with f3 not kept the cutoff
  // covers every given mode.
  BOOST_TEST(en1990CutoffHz((Eigen::VectorXd(3) << 25, 30, 35).finished()) == 37.5);
  BOOST_TEST(en1990CutoffHz((Eigen::VectorXd(3) << 10, 20, 40).finished()) == 40);
  BOOST_TEST(en1990CutoffHz((Eigen::VectorXd(2) << 10, 20).finished()) == 30);
  BOOST_TEST(std::isinf(en1990CutoffHz((Eigen::VectorXd(2) << 10, 40).finished())));
}

BOOST_AUTO_TEST_CASE(a_cutoff_outside_the_kept_modes_warns) {
  const ReducedModel model(movingForce(testBeam2d(kElements)));  // 2.3 .. 83 Hz
  const ResolvedCutoff none = resolveCutoff(hz(1), model.structureModes(), "output.probes[0]");
  BOOST_TEST(none.flexible_below == 0);
  BOOST_TEST(none.warning.find("output.probes[0].acceleration_cutoff: the model keeps no flexible mode up to the cutoff") !=
             std::string::npos, none.warning);
  const ResolvedCutoff above = resolveCutoff(hz(200), model.structureModes(), "output.envelope");
  BOOST_TEST(above.flexible_below == kModes);
  BOOST_TEST(above.warning.find("lies above the highest kept mode") != std::string::npos, above.warning);
  BOOST_TEST(above.warning.find("all 6 kept flexible modes are below it") != std::string::npos, above.warning);
  BOOST_TEST(resolveCutoff(hz(30), model.structureModes(), "x").warning.empty());
}

BOOST_AUTO_TEST_CASE(a_rail_point_at_the_free_end_is_the_end_node) {
  // A cantilever (clamped at x = 0, free at x = L): the rail's last node moves. A rail-point
  // probe at sigma = L, the envelope's last point and a probe of the tip node's Uy DOF are the
  // same functional of the state (the stencil of the element behind the end, at xi = 1).
  const FeModel beam = makeBeam(2, L, kElements, testBeamSection(), MassKind::Consistent, BeamEnds::ClampedFree);
  const ReducedModel model(movingForce(beam));
  RunSpec run = crossing(15.0);
  Probe tip;
  tip.kind = Probe::Kind::StructureDof;
  tip.node = kElements;
  tip.component = Uy;
  tip.label = "tip";
  Probe end = railProbe(Probe::Quantity::Displacement, "end");
  end.position = model.contact().stations(0).back();
  run.probes = {tip, end};
  DeckEnvelope deck(model, DeckEnvelopeSpec{});
  const RunResult r = simulate(model, run, {&deck});  // no history: the extremes only
  HistoryRecorder history;
  const RunResult h = simulate(model, run, {&history});
  BOOST_REQUIRE_MESSAGE(r.ok && h.ok, r.message + h.message);
  const DeckExtremes w_tip = historyExtremes(h, column(h, "tip [m]")), w_end = historyExtremes(h, column(h, "end [m]"));
  BOOST_REQUIRE(w_tip.min < -1e-4);  // the tip deflects under the force
  // Hermite interpolation at xi = 1 returns the end node's DOF: equal to round-off of the sum
  // of phi_1 rows weighted by exactly 1 and 0.
  BOOST_TEST(std::abs(w_end.min - w_tip.min) <= 1e-14 * std::abs(w_tip.min));
  BOOST_TEST(std::abs(deck.at(kDeckDisplacement, kElements).min - w_tip.min) <= 1e-14 * std::abs(w_tip.min));
}

// The section forces of the envelope (makeDeckQuantities: the bending moment and shear force of
// the section through each rail node, by mode acceleration) are those of a bending_moment and a
// shear_force probe at the node: the same sections (railSection at the node's station), the
// same solves with the same stiffness and the same state at the same rows, so the same doubles.
BOOST_AUTO_TEST_CASE(the_envelopes_section_forces_at_a_probe_node_are_the_probes) {
  const ReducedModel model(movingForce(testBeam2d(kElements)));
  RunSpec run = crossing(15.0);
  run.probes = {railProbe(Probe::Quantity::BendingMoment, "M"), railProbe(Probe::Quantity::ShearForce, "V")};
  for (Probe& p : run.probes) p.position = model.contact().stations(0)[kNode];
  DeckEnvelope deck(model, DeckEnvelopeSpec{});
  BOOST_REQUIRE_MESSAGE(deck.sectionForcesLeftOut().empty(), deck.sectionForcesLeftOut());
  BOOST_REQUIRE_EQUAL(deck.numQuantities(), 4u);
  BOOST_TEST(deck.column(kDeckBendingMoment) == "bending_moment [N m]");
  BOOST_TEST(deck.column(kDeckShearForce) == "shear_force [N]");
  HistoryRecorder history;
  const RunResult r = simulate(model, run, {&history, &deck});
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  const DeckExtremes m = historyExtremes(r, column(r, "M [N m]"));
  const DeckExtremes v = historyExtremes(r, column(r, "V [N]"));
  const DeckExtremes& em = deck.at(kDeckBendingMoment, kNode);
  const DeckExtremes& ev = deck.at(kDeckShearForce, kNode);
  BOOST_TEST_INFO("M: probe " << m.min << " .. " << m.max << ", envelope " << em.min << " .. " << em.max);
  BOOST_TEST(em.max == m.max);
  BOOST_TEST(em.t_max == m.t_max);
  BOOST_TEST(em.min == m.min);
  BOOST_TEST(em.t_min == m.t_min);
  BOOST_TEST(ev.max == v.max);
  BOOST_TEST(ev.min == v.min);
  // A sagging moment under a downward force on a pinned beam: the node's moment is positive at
  // its peak (sagging positive, M = EI v''), and the hinge at x = 0 carries almost none: the
  // cut just ahead of node 0 counts half its tributary mass (h / 2 = 0.25 m of the 10 m beam)
  // in the inertia term, a moment of order (h / l)^2 = 2.5e-3 of the span's (measured 9e-5).
  BOOST_TEST(em.max > 0);
  BOOST_TEST(std::abs(deck.at(kDeckBendingMoment, 0).max) <= 2.5e-3 * em.max);
}
