// Tests of the section forces by mode acceleration (flextrack/algorithm/section_forces.hpp):
// bending moment, shear force and support reaction of a pinned beam under a moving force
// against the Euler-Bernoulli series of Fryba (Vibration of Solids and Structures under Moving
// Loads, Ch. 1) with the closed-form influence lines for its quasi-static part; the plain modal
// sum with the same modes, which misses far more; the static influence lines; an imported
// model (Matrix Market) against the beam type.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "common/fixtures.hpp"
#include "flextrack/algorithm/section_forces.hpp"
#include "flextrack/io/matrix_market.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double L = 10, P = 1e4;  // testBeam2d's span [m], the moving force [N]
constexpr int kElements = 40, kModes = 12;

struct BeamData {
  double EI, m, w1;
};
BeamData beamData() {
  const BeamSection sec = testBeamSection();
  BeamData b{sec.E * sec.Iz, sec.rho * sec.A, 0};
  b.w1 = std::pow(kPi / L, 2) * std::sqrt(b.EI / b.m);
  return b;
}

/// The section forces of the continuous beam under the force P (downward) at a = v t, from rest:
/// the quasi-static part in closed form (the influence lines), the dynamic part as the series
/// of Q_n - Q_n,static with Q_n = [sin(W t) - (W/w) sin(w t)] / (w^2 - W^2), Q_n,static =
/// sin(W t) / w^2 (Fryba, Ch. 1, undamped):
///   Q_n,dyn = [(W/w)^2 sin(W t) - (W/w) sin(w t)] / (w^2 - W^2),
///   M = EI sum (n pi/L)^2 (2P/(m L)) sin(n pi x/L) Q_n, V = dM/dx, R = V(0+).
/// The dynamic terms fall off as n^-3 (moment) and n^-2 (shear): kSeriesTerms = 20000 leaves a
/// tail below 1/20000 of the first dynamic term of the shear, 1e-9 of the moment's.
constexpr int kSeriesTerms = 20000;
struct SeriesForces {
  double M, V, R;  ///< midspan-type moment at x_m, shear just right of x_v, reaction at x = L
};
SeriesForces seriesForces(double v, double x_m, double x_v, double t, int terms = kSeriesTerms) {
  const BeamData b = beamData();
  const double a = v * t;
  SeriesForces f{a <= x_m ? P * a * (L - x_m) / L : P * (L - a) * x_m / L,
                 a <= x_v ? -P * a / L : P * (L - a) / L,  // the cut just right of x_v: a load at x_v is on its left
                 P * a / L};
  for (int n = 1; n <= terms; ++n) {
    const double k = n * kPi / L, w = k * k * std::sqrt(b.EI / b.m), W = k * v, r = W / w;
    const double Qd = (r * r * std::sin(W * t) - r * std::sin(w * t)) / (w * w - W * W);
    const double c = b.EI * 2 * P / (b.m * L) * Qd;
    f.M += c * k * k * std::sin(k * x_m);
    f.V += c * k * k * k * std::cos(k * x_v);
    f.R -= c * k * k * k * std::cos(k * L);  // R(L) = -V(L-)
  }
  return f;
}

/// The largest the dynamic part of the series terms n > kModes can be at x, in the moment
/// (order 2) or the shear (order 3): sum over n of |EI k^order (2P/(m L)) c(k x)| (r^2 + r) /
/// (w^2 - W^2), c = sin for the moment, cos for the shear. This is what mode acceleration
/// leaves out (it keeps these modes quasi-statically only).
double droppedDynamicBound(double v, double x, int order) {
  const BeamData b = beamData();
  double bound = 0;
  for (int n = kModes + 1; n <= kSeriesTerms; ++n) {
    const double k = n * kPi / L, w = k * k * std::sqrt(b.EI / b.m), W = k * v, r = W / w;
    const double shape = order == 2 ? std::sin(k * x) : std::cos(k * x);
    bound += std::abs(b.EI * std::pow(k, order) * 2 * P / (b.m * L) * shape) * (r * r + r) / (w * w - W * W);
  }
  return bound;
}

ModelSpec movingForce(FeModel structure) {
  ModelSpec spec;
  spec.structure = std::move(structure);
  spec.structure_modes = kModes;
  spec.structure_mode_kinds = {ModeKind::Transverse};  // the series' bending modes 1..12
  spec.vehicle = makePointMass(2, 1e-9, Eigen::Vector3d::Zero());  // a moving force
  spec.wheels = {Wheel{0, 0}};
  spec.rails = {wholeBeamRail(spec.structure, 0, 1)};
  NodalLoad f;
  f.body = NodalLoad::Body::Vehicle;
  f.node = 0;
  f.component = Uy;
  f.value = -P;
  spec.loads = {f};
  // Gravity gives the static influence lines their load direction (-y); the beam's own weight
  // and the 1e-8 N of the massless vehicle stay out of it.
  spec.gravity = Eigen::Vector3d(0, -9.81, 0);
  spec.structure_gravity = false;
  return spec;
}

Probe sectionProbe(Probe::Quantity q, double x, const std::string& label) {
  Probe p;
  p.kind = Probe::Kind::RailPoint;
  p.position = x;
  p.component = Uy;
  p.quantity = q;
  p.label = label;
  return p;
}

Probe reactionProbe(int node) {
  Probe p;
  p.kind = Probe::Kind::StructureDof;
  p.node = node;
  p.component = Uy;
  p.quantity = Probe::Quantity::Reaction;
  p.label = "R_end";
  return p;
}

RunSpec crossing(double v, double dt, double output_dt) {
  RunSpec run;
  run.motion = makeConstantSpeed(0.0, v);
  run.integrator.rho_inf = 1.0;  // trapezoidal: no numerical damping
  run.integrator.dt = dt;
  run.t_end = L / v;
  run.output_dt = output_dt;
  run.probes = {sectionProbe(Probe::Quantity::BendingMoment, L / 2, "M_mid"),
                sectionProbe(Probe::Quantity::ShearForce, L / 4, "V_quarter"), reactionProbe(kElements)};
  return run;
}

/// Records the plain modal sums of the same sections at every output row.
class ModalSums final : public RunObserver {
 public:
  ModalSums(const ReducedModel& model, std::vector<Section> s) : forces_(model, std::move(s)) {}
  bool record(const RunState& x, const Eigen::VectorXd&) override {
    Eigen::VectorXd v(forces_.size());
    forces_.evaluateModal(x.ws, x.rec, x.eta, v);
    rows.push_back(v);
    return true;
  }
  std::vector<Eigen::VectorXd> rows;

 private:
  SectionForces forces_;
};

std::vector<Section> crossingSections(const ReducedModel& model) {
  Section r;
  r.kind = Section::Kind::Reaction;
  r.node = kElements;  // the roller at x = L
  r.component = Uy;
  return {railSection(model, Section::Kind::BendingMoment, 0, L / 2, Uy),
          railSection(model, Section::Kind::ShearForce, 0, L / 4, Uy), r};
}

double relMaxError(double a, double b) { return std::abs(a - b) / std::abs(b); }

}  // namespace

BOOST_AUTO_TEST_CASE(influence_lines_are_the_closed_forms) {
  // Static values with the force anywhere on the span, inside elements too: the Hermite
  // element's nodal displacements are exact for point loads and the section statics of the
  // crossed element are exact, so the FE influence lines are the closed forms to round-off of
  // the sparse solve (condition number of K ~ (L/h)^4 1e4 ~ 1e10: 1e-6 relative is the bound).
  const ReducedModel model(movingForce(testBeam2d(kElements)));
  SectionForces forces(model, crossingSections(model));
  for (int i = 0; i < 173; ++i) {  // at a = L the force is on the exit track
    const double a = L * i / 173.0;
    const double M = a <= L / 2 ? P * a / 2 : P * (L - a) / 2;
    const double V = a <= L / 4 ? -P * a / L : P * (L - a) / L, R = P * a / L;
    BOOST_TEST(std::abs(forces.staticVehicleAt(0, {P}, a) - M) < 1e-6 * P * L);
    BOOST_TEST(std::abs(forces.staticVehicleAt(1, {P}, a) - V) < 1e-6 * P);
    BOOST_TEST(std::abs(forces.staticVehicleAt(2, {P}, a) - R) < 1e-6 * P);
  }
  // The envelope of the influence line: P L / 4 at midspan, 3 P / 4 just after the load passes
  // the quarter point (its largest magnitude), P at the support.
  const SectionStatics m = sectionStatics(forces, 0, {P}), v = sectionStatics(forces, 1, {P});
  BOOST_TEST(std::abs(m.envelope - P * L / 4) < 1e-6 * P * L);
  BOOST_TEST(std::abs(m.envelope_s - L / 2) < 1e-6 * L);
  BOOST_TEST(std::abs(std::abs(v.envelope) - 0.75 * P) < 1e-6 * P);
}

BOOST_AUTO_TEST_CASE(mode_acceleration_matches_the_series_with_twelve_modes) {
  const ReducedModel model(movingForce(testBeam2d(kElements)));
  const BeamData b = beamData();
  const double alpha = 0.2, v = alpha * b.w1 * L / kPi;  // Omega_1 / omega_1 = 0.2
  const double dt = 2e-5;
  RunSpec run = crossing(v, dt, 50 * dt);
  ModalSums modal(model, crossingSections(model));
  HistoryRecorder history;
  const RunResult r = simulate(model, run, {&history, &modal});
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  const std::vector<Eigen::VectorXd>& rows = r.rows;
  BOOST_REQUIRE_EQUAL(rows.size(), modal.rows.size());
  // Maxima over the crossing (the same samples on every side): the series, mode acceleration
  // (columns 3, 4, 5), the plain modal sum of the same 12 modes.
  Eigen::Vector3d ref = Eigen::Vector3d::Zero(), ma = ref, pm = ref, peak = ref, err_same = ref;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const SeriesForces f = seriesForces(v, L / 2, L / 4, rows[i](0));
    const SeriesForces f12 = seriesForces(v, L / 2, L / 4, rows[i](0), kModes);
    const Eigen::Vector3d s(f.M, f.V, f.R), s12(f12.M, f12.V, f12.R);
    for (int q = 0; q < 3; ++q) {
      ref(q) = std::max(ref(q), s(q));
      ma(q) = std::max(ma(q), rows[i](3 + q));
      pm(q) = std::max(pm(q), modal.rows[i](q));
      peak(q) = std::max(peak(q), std::abs(s(q)));
      // The last row is at t = L / v, where the force leaves the span (it is on the exit track).
      if (i + 1 < rows.size()) err_same(q) = std::max(err_same(q), std::abs(rows[i](3 + q) - s12(q)));
    }
  }
  const char* names[] = {"midspan moment", "quarter-span shear", "support reaction at x = L"};
  // What mode acceleration cannot have: the dynamic response of the modes above the 12th
  // (droppedDynamicBound), large only in the shear (its terms fall off as n^-2; the modes are
  // excited by the force entering the span).
  const Eigen::Vector3d dropped(droppedDynamicBound(v, L / 2, 2), droppedDynamicBound(v, L / 4, 3),
                                droppedDynamicBound(v, L, 3));
  for (int q = 0; q < 3; ++q) {
    const double err_ma = relMaxError(ma(q), ref(q)), err_pm = relMaxError(pm(q), ref(q));
    BOOST_TEST_MESSAGE(names[q] << ": series max " << ref(q) << ", mode acceleration " << ma(q) << " (error "
                                << 100 * err_ma << " %), modal sum " << pm(q) << " (error " << 100 * err_pm
                                << " %); bound of the dropped modes' dynamic part " << 100 * dropped(q) / ref(q)
                                << " %; against the series of the same 12 modes' dynamics, largest error "
                                << 100 * err_same(q) / peak(q) << " % of the peak");
    // Against the same modes' dynamics (and the closed-form quasi-static part), at every
    // sample: what is left are the FE and time-step errors of the kept modes (dispersion
    // (k h)^4 / 2880 = 3e-4 at mode 12, phase (w dt)^2 / 12 = 1.5e-4 over the crossing), small
    // shares of the dynamic part, itself ~alpha of the peak: 0.5 % is a wide margin.
    BOOST_TEST(err_same(q) < 0.005 * peak(q), names[q]);
    // Against the full series: 0.5 %. The dropped modes' dynamic part is what mode
    // acceleration leaves out; its bound (a sum of amplitudes: 0.03 % for the moment, 0.7 % for
    // the shear, 1 % for the reaction at alpha = 0.2) overstates it, the phases do not add up.
    BOOST_TEST(err_ma < 0.005, names[q] << ": " << err_ma);
    // The plain modal sum misses the static share of the modes above the 12th: more than 0.5 %.
    BOOST_TEST(err_pm > 0.005, names[q] << ": " << err_pm);
  }
  double err_pointwise = 0;
  for (const Eigen::VectorXd& row : rows)
    err_pointwise = std::max(err_pointwise, std::abs(row(3) - seriesForces(v, L / 2, L / 4, row(0)).M) / (P * L / 4));
  BOOST_TEST_MESSAGE("midspan moment, largest pointwise error over the crossing: " << 100 * err_pointwise
                                                                                    << " % of P L / 4");
}

BOOST_AUTO_TEST_CASE(a_slow_crossing_follows_the_influence_lines) {
  // The quasi-static limit: at alpha = 0.005 the series' dynamic part of the moment is bounded by
  // sum_n 2 P L alpha / (n^3 pi^2) = 0.244 P L alpha (its modes' free vibration, W/w = alpha/n),
  // 0.5 % of P L / 4; the mode-acceleration moment stays within that of P a (L - x) / L at every
  // sample, the plain modal sum does not (it misses 3 % of the static moment with 12 modes).
  const ReducedModel model(movingForce(testBeam2d(kElements)));
  const BeamData b = beamData();
  const double alpha = 0.005, v = alpha * b.w1 * L / kPi;
  RunSpec run = crossing(v, 1e-3, 0.05);
  ModalSums modal(model, crossingSections(model));
  HistoryRecorder history;
  const RunResult r = simulate(model, run, {&history, &modal});
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  const std::vector<Eigen::VectorXd>& rows = r.rows;
  double err_ma = 0, err_modal = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double a = v * rows[i](0);
    const double M = a <= L / 2 ? P * a / 2 : P * (L - a) / 2;
    err_ma = std::max(err_ma, std::abs(rows[i](3) - M));
    err_modal = std::max(err_modal, std::abs(modal.rows[i](0) - M));
  }
  BOOST_TEST_MESSAGE("slow crossing: largest |M - P a b / l| " << err_ma / (P * L / 4) * 100
                                                                << " % of P L / 4 (plain modal sum "
                                                                << err_modal / (P * L / 4) * 100 << " %)");
  BOOST_TEST(err_ma < 0.244 * P * L * alpha);
  BOOST_TEST(err_modal > 0.244 * P * L * alpha);
}

BOOST_AUTO_TEST_CASE(an_imported_model_gives_the_moments_of_the_beam) {
  // The same beam written as Matrix Market files (unsupported, with its rotations) and read
  // back, supported as the beam type is: the section functional comes from K and the supports'
  // rows only, so the histories agree to the round-off of the written matrices (17 digits) and
  // of the two eigen-solves (1e-9 of the peak).
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "flextrack_section_forces_test";
  std::filesystem::create_directories(dir);
  const BeamSection sec = testBeamSection();
  const FeModel free = makeBeam(2, L, kElements, sec, MassKind::Consistent, BeamEnds::FreeFree);
  writeFeModel(free, (dir / "M.mtx").string(), (dir / "K.mtx").string(), (dir / "mesh.json").string());
  FeModel imported = readFeModel((dir / "M.mtx").string(), (dir / "K.mtx").string(), (dir / "mesh.json").string());
  Support first{0, {}}, last{kElements, {}};
  first.fixed[Ux] = first.fixed[Uy] = true;
  last.fixed[Uy] = true;
  applySupports(imported, {first, last});
  const ReducedModel beam(movingForce(testBeam2d(kElements))), mtx(movingForce(imported));
  const double v = 0.2 * beamData().w1 * L / kPi;
  RunSpec run = crossing(v, 1e-4, 5e-3);
  const RunResult a = simulate(beam, run), c = simulate(mtx, run);
  BOOST_REQUIRE_MESSAGE(a.ok && c.ok, a.message + c.message);
  BOOST_REQUIRE_EQUAL(a.rows.size(), c.rows.size());
  for (int q = 0; q < 3; ++q) {
    double peak = 0, diff = 0;
    for (std::size_t i = 0; i < a.rows.size(); ++i) {
      peak = std::max(peak, std::abs(a.rows[i](3 + q)));
      diff = std::max(diff, std::abs(a.rows[i](3 + q) - c.rows[i](3 + q)));
    }
    BOOST_TEST(peak > 0);
    BOOST_TEST(diff < 1e-9 * peak, "column " << a.columns[3 + q] << ": " << diff << " of " << peak);
  }
  std::filesystem::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(section_forces_are_refused_without_support_rows) {
  // A model whose matrices came constrained (no applySupports) has no support rows: refused,
  // naming the probe.
  FeModel beam = testBeam2d(kElements);
  beam.support_K = Eigen::SparseMatrix<double>();
  beam.support_dofs.clear();
  const ReducedModel model(movingForce(beam));
  RunSpec run = crossing(10.0, 1e-3, 1e-2);
  BOOST_CHECK_EXCEPTION(simulate(model, run), std::invalid_argument, [](const std::invalid_argument& e) {
    return std::string(e.what()).find("output.probes[0]") != std::string::npos &&
           std::string(e.what()).find("supports") != std::string::npos;
  });
}

namespace {

/// Q_n - sin(W t) / w^2 for q'' + 2 zeta w q' + w^2 q = sin(W t) from rest: the steady state
/// A sin + B cos (A = (w^2 - W^2) / D, B = -2 zeta w W / D, D = (w^2 - W^2)^2 + (2 zeta w W)^2)
/// plus the decaying solution that brings it to rest at t = 0.
double dampedDynamic(double w, double zeta, double W, double t) {
  const double D = std::pow(w * w - W * W, 2) + std::pow(2 * zeta * w * W, 2);
  const double A = (w * w - W * W) / D, B = -2 * zeta * w * W / D, wd = w * std::sqrt(1 - zeta * zeta);
  const double C1 = -B, C2 = (zeta * w * C1 - A * W) / wd;
  const double q = A * std::sin(W * t) + B * std::cos(W * t) +
                   std::exp(-zeta * w * t) * (C1 * std::cos(wd * t) + C2 * std::sin(wd * t));
  return q - std::sin(W * t) / (w * w);
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_damping_term_of_mode_acceleration) {
  // 5 % modal damping: the dynamic part -c^T (eta'' + D1 eta') against the damped series of the
  // same 12 modes (closed-form influence lines for the quasi-static part), at every sample.
  // The damping term is 2 zeta = 10 % of the inertia term of the free vibration (eta' ~ w eta,
  // eta'' ~ w^2 eta); left out, the moment is off by 3.1 % of its peak (measured). The budget is
  // the undamped test's error against the same modes, 0.022 % of the peak, doubled: 0.05 %.
  ModelSpec spec = movingForce(testBeam2d(kElements));
  const double zeta = 0.05;
  spec.structure_damping.kind = DampingSpec::Kind::Modal;
  spec.structure_damping.ratio = zeta;
  const ReducedModel model(spec);
  const BeamData b = beamData();
  const double v = 0.2 * b.w1 * L / kPi, dt = 2e-5;
  const RunResult r = simulate(model, crossing(v, dt, 50 * dt));
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  double err = 0, err_undamped = 0, peak = 0;
  for (std::size_t i = 0; i + 1 < r.rows.size(); ++i) {
    const double t = r.rows[i](0), a = v * t;
    double M = a <= L / 2 ? P * a / 2 : P * (L - a) / 2, M0 = M;
    for (int n = 1; n <= kModes; ++n) {
      const double k = n * kPi / L, w = k * k * std::sqrt(b.EI / b.m), W = k * v;
      const double c = b.EI * 2 * P / (b.m * L) * k * k * std::sin(k * L / 2);
      M += c * dampedDynamic(w, zeta, W, t);
      M0 += c * dampedDynamic(w, 0.0, W, t);
    }
    peak = std::max(peak, std::abs(M));
    err = std::max(err, std::abs(r.rows[i](3) - M));
    err_undamped = std::max(err_undamped, std::abs(M - M0));
  }
  BOOST_TEST_MESSAGE("damped midspan moment: largest error " << 100 * err / peak << " % of the peak (the damping "
                                                             << "changes the series by " << 100 * err_undamped / peak
                                                             << " %)");
  BOOST_TEST(err < 0.0005 * peak);
  BOOST_TEST(err_undamped > 4 * err);  // the test sees the damping
}

BOOST_AUTO_TEST_CASE(a_spatial_beam_gives_the_moments_of_the_planar_one) {
  // The same beam in 3D (6 DOFs a node, bending in x-y about z, the same 12 bending modes in the
  // vertical plane): the cut's rigid field then has all six components and the moment axis is
  // e x d = z. The two eigen-solves (of different sizes) agree to their convergence, not to
  // round-off: measured 3e-7 of the peak in the moment, 4e-5 in the shear and the reaction,
  // which weigh the highest kept modes most; 1e-4 of the peak. A cut with a wrong rigid field
  // (an arm or an axis of the 3D rotation) would be off by the whole moment.
  BeamSection sec = testBeamSection();
  sec.Iy = sec.Iz;
  sec.J = 2 * sec.Iz;
  sec.G = sec.E / 2.6;
  ModelSpec spec3 = movingForce(makeBeam(3, L, kElements, sec, MassKind::Consistent, BeamEnds::PinnedPinned));
  spec3.vehicle = makePointMass(3, 1e-9, Eigen::Vector3d::Zero());
  const ReducedModel planar(movingForce(testBeam2d(kElements))), spatial(spec3);
  const RunSpec run = crossing(0.2 * beamData().w1 * L / kPi, 1e-4, 5e-3);
  const RunResult a = simulate(planar, run), c = simulate(spatial, run);
  BOOST_REQUIRE_MESSAGE(a.ok && c.ok, a.message + c.message);
  BOOST_REQUIRE_EQUAL(a.rows.size(), c.rows.size());
  for (int q = 0; q < 3; ++q) {
    double peak = 0, diff = 0;
    for (std::size_t i = 0; i < a.rows.size(); ++i) {
      peak = std::max(peak, std::abs(a.rows[i](3 + q)));
      diff = std::max(diff, std::abs(a.rows[i](3 + q) - c.rows[i](3 + q)));
    }
    BOOST_TEST(diff < 1e-4 * peak, "column " << a.columns[3 + q] << ": " << diff << " of " << peak);
  }
}
