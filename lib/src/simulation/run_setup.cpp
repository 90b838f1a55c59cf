#include "simulation/run_setup.hpp"
#include "simulation/rigid_motion.hpp"

#include "flextrack/algorithm/section_forces.hpp"
#include "flextrack/algorithm/evaluate.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace flextrack {

std::vector<int> phi1RowsForRun(const FeModel& structure, const RunSpec& run) {
  std::vector<int> rows;
  for (const Probe& p : run.probes)
    if (p.kind == Probe::Kind::StructureDof && p.node >= 0 && p.node < structure.numNodes() && p.component >= 0 &&
        p.component < 6 && structure.dof(p.node, p.component) >= 0)
      rows.push_back(structure.dof(p.node, p.component));
  return rows;
}

std::vector<int> phi1RowsForRun(const ModelSpec& spec, const RunSpec& run) {
  std::vector<int> rows = phi1RowsForRun(spec.structure, run);
  bool any = false;
  for (const Probe& p : run.probes) any = any || p.sectionForce();
  if (!any || spec.structure_given) return rows;
  const ContactKinematics ck(spec.structure, spec.vehicle, spec.rails, spec.wheels);
  for (std::size_t j = 0; j < run.probes.size(); ++j) {
    const Probe& p = run.probes[j];
    if (!p.sectionForce() || p.kind == Probe::Kind::VehicleDof) continue;
    if (p.kind == Probe::Kind::StructureDof && (p.node < 0 || p.node >= spec.structure.numNodes())) continue;  // simulate() says so
    std::vector<Section> one = detail::probeSections(ck, spec.structure, {p});
    if (one.empty()) continue;
    // The rows the dynamic part reads (section_forces.cpp): g with the tributary shares of the
    // nodes next to the cut, taken wide (the longest rail element) so as to hold them all.
    double h = 0;
    for (std::size_t e = 0; e + 1 < ck.stations(0).size(); ++e) h = std::max(h, ck.stations(0)[e + 1] - ck.stations(0)[e]);
    const SectionWeights w(spec.structure, one[0], ck.direction(), "output.probes[" + std::to_string(j) + "]");
    const Eigen::VectorXd g = w.functional(0.0), g_dyn = w.functional(h);
    for (int d = 0; d < g.size(); ++d)
      if (g(d) != 0 || g_dyn(d) != 0) rows.push_back(d);
  }
  return rows;
}

}  // namespace flextrack

namespace flextrack::detail {

std::string probeUnit(const Probe& p) {
  switch (p.quantity) {
    case Probe::Quantity::BendingMoment: return "N m";
    case Probe::Quantity::ShearForce: return "N";
    case Probe::Quantity::Reaction: return p.component > 2 ? "N m" : "N";
    default: break;
  }
  const std::string base = p.component > 2 ? "rad" : "m";
  switch (p.quantity) {
    case Probe::Quantity::Displacement: return base;
    case Probe::Quantity::Velocity: return base + "/s";
    case Probe::Quantity::Acceleration: return base + "/s^2";
    default: break;
  }
  return base;
}

namespace {

/// The rotations' share of the translation at p.arm from the node: u_c += (theta x arm)_c =
/// sum_j theta_j (e_j x arm)_c over the node's rotational DOFs.
void addLeverArm(const FeModel& s2, const VehicleReduction& red, const Probe& p, int m2, ProbeRows& r) {
  for (int j = 0; j < 3; ++j) {
    const int d = s2.dof(p.node, 3 + j);
    const double w = Eigen::Vector3d::Unit(j).cross(p.arm)(p.component);
    if (d < 0 || w == 0) continue;
    r.rc += w * red.phiTilde2.row(d).transpose();
    if (m2 > 0) r.rn += w * red.phi2n.row(d).transpose();
  }
}

}  // namespace

std::vector<ProbeRows> probeRows(const ReducedModel& model, const RunSpec& run, std::vector<std::string>& columns) {
  const int m1 = model.m1(), m2 = model.m2(), nc = model.nc();
  const ContactKinematics& ck = model.contact();
  const FeModel& s1 = model.spec().structure;
  const FeModel& s2 = model.spec().vehicle;
  const VehicleReduction& red = model.vehicleReduction();
  std::vector<ProbeRows> prow;
  for (size_t j = 0; j < run.probes.size(); ++j) {
    const Probe& p = run.probes[j];
    const std::string name = "output.probes[" + std::to_string(j) + "]";
    ProbeRows r{Eigen::VectorXd::Zero(m1), Eigen::VectorXd::Zero(nc), Eigen::VectorXd::Zero(m2), p.quantity,
                Eigen::VectorXd()};  // r1_s: only for a vehicle probe relative to the rigid motion
    if (p.component < 0 || p.component > 5)
      throw std::invalid_argument(name + ".component: found " + std::to_string(p.component) + ", expected 0..5");
    if (p.kind == Probe::Kind::StructureDof || p.kind == Probe::Kind::VehicleDof) {
      const FeModel& body = p.kind == Probe::Kind::StructureDof ? s1 : s2;
      if (p.node < 0 || p.node >= body.numNodes())
        throw std::invalid_argument(name + ".node: found " + std::to_string(p.node) + ", expected a node in [0, " +
                                    std::to_string(body.numNodes()) + ")");
      if (p.sectionForce() && p.kind != Probe::Kind::StructureDof)
        throw std::invalid_argument(name + ".quantity: section forces are of the structure, not of the vehicle");
      const int d = body.dof(p.node, p.component);
      if (p.kind == Probe::Kind::VehicleDof && !p.arm.isZero(0.0)) {
        if (p.component > 2) throw std::invalid_argument(name + ".arm: a lever arm is for a translation");
        addLeverArm(s2, red, p, m2, r);
      }
      if (d >= 0 && !p.sectionForce()) {  // section forces: SectionForces, not a row of phi
        if (p.kind == Probe::Kind::StructureDof) {
          r.r1 = model.phi1Row(d).transpose();
        } else {
          r.rc += red.phiTilde2.row(d).transpose();
          // phi2n has no columns when the vehicle keeps no internal modes (m2 = 0), and Eigen's
          // row() of an n x 0 matrix offsets its null data pointer (undefined behaviour).
          if (m2 > 0) r.rn += red.phi2n.row(d).transpose();
        }
      }
    } else {
      if (p.rail < 0 || p.rail >= static_cast<int>(ck.rails().size()))
        throw std::invalid_argument(name + ".rail: found " + std::to_string(p.rail) + ", expected a rail index");
      const double L = ck.stations(p.rail).back();
      if (!(p.position >= 0 && p.position <= L))
        throw std::invalid_argument(name + ".position: found " + std::to_string(p.position) + " m, expected 0.." +
                                    std::to_string(L) + " m along the rail");
      if (p.component > 2) throw std::invalid_argument(name + ".component: rail points give translations only");
      if (p.quantity == Probe::Quantity::Reaction)
        throw std::invalid_argument(name + ".quantity: a reaction is of a supported node, not of a rail point");
      if (p.sectionForce()) {  // SectionForces, not a row of phi
        prow.push_back(std::move(r));
        columns.push_back((p.label.empty() ? "probe" + std::to_string(j) : p.label) + " [" + probeUnit(p) + "]");
        continue;
      }
      WheelStencil st;
      ck.railPointStencil(p.rail, p.position, Side::kAhead, st);
      for (int c = 0; c < 12; ++c)
        if (st.dof[c] >= 0) r.r1 += st.N(p.component, c) * model.phi1Row(st.dof[c]).transpose();
    }
    if (p.acceleration_cutoff.active()) {
      // Only the kept structure modes up to the cutoff (EN 1990 A2.4.4.2.1): the rows of the
      // others are zeroed, so the dot product is the modal sum over the modes inside the range.
      if (p.quantity != Probe::Quantity::Acceleration || p.kind == Probe::Kind::VehicleDof)
        throw std::invalid_argument(name + ".acceleration_cutoff: applies to a structure acceleration only");
      r.r1 = r.r1.cwiseProduct(resolveCutoff(p.acceleration_cutoff, model.structureModes(), name).mask);
    }
    if (p.relative_to_rigid) makeRelativeToRigid(model, p, name, r);
    prow.push_back(std::move(r));
    columns.push_back((p.label.empty() ? "probe" + std::to_string(j) : p.label) + " [" + probeUnit(p) + "]");
  }
  return prow;
}

std::vector<Section> probeSections(const ContactKinematics& ck, const FeModel& structure,
                                   const std::vector<Probe>& probes, std::vector<std::string>* names) {
  std::vector<Section> out;
  for (std::size_t j = 0; j < probes.size(); ++j) {
    const Probe& p = probes[j];
    if (!p.sectionForce()) continue;
    const Section::Kind kind = p.quantity == Probe::Quantity::BendingMoment ? Section::Kind::BendingMoment
                               : p.quantity == Probe::Quantity::ShearForce  ? Section::Kind::ShearForce
                                                                            : Section::Kind::Reaction;
    if (p.kind == Probe::Kind::RailPoint) {
      out.push_back(railSection(ck, structure, kind, p.rail, p.position, p.component));
    } else {
      Section s;
      s.kind = kind;
      s.node = p.node;
      s.point = structure.nodes.row(p.node).transpose();
      s.component = p.component;
      out.push_back(s);
    }
    if (names) names->push_back("output.probes[" + std::to_string(j) + "]");
  }
  return out;
}

Eigen::VectorXd initialDisplacement(const ReducedModel& model, const RunSpec& run, Workspace& ws, Side dir) {
  const int m1 = model.m1();
  const MotionProfile& motion = *run.motion;
  const double t0 = run.t_start;
  Eigen::VectorXd d0 = Eigen::VectorXd::Zero(model.size());
  switch (run.initial.kind) {
    case InitialState::Kind::Rest:
      break;
    case InitialState::Kind::Static: {
      if (model.structureModes().rigid > 0)
        throw std::invalid_argument("initial.type: 'static' needs a supported structure, found " +
                                    std::to_string(model.structureModes().rigid) + " rigid-body modes");
      evaluate(model, ws, motion.s(t0), 0.0, 0.0, t0, dir);
      d0 = ws.K.partialPivLu().solve(ws.F);
      break;
    }
    case InitialState::Kind::Mode: {
      const int j = model.structureModes().rigid + run.initial.mode - 1;
      if (run.initial.mode < 1 || j >= m1)
        throw std::invalid_argument("initial.mode: found " + std::to_string(run.initial.mode) +
                                    ", expected a flexible mode in 1.." +
                                    std::to_string(m1 - model.structureModes().rigid) + " of the kept modes");
      const double signed_peak = model.modePeakTranslation()(j);  // over all nodes, at the build
      if (signed_peak == 0) throw std::invalid_argument("initial.mode: the mode has no translation");
      d0(j) = run.initial.amplitude / signed_peak;  // largest translation = +amplitude
      break;
    }
  }

  return d0;
}

void refuseSlowExplicit(const ReducedModel& model, const RunSpec& run, Workspace& ws, Side dir) {
  const MotionProfile& motion = *run.motion;
  const double t0 = run.t_start, sd0 = motion.sDot(t0);
  // Explicit Runge-Kutta is only conditionally stable: its step must stay below c / omega_max,
  // c the imaginary-axis stability limit of the method: 2.8 for the 4th/5th-order pairs
  // (2 sqrt(2) for classical RK4), 3.7 for GSL's rk8pd (one rk8pd step of y' = i w y has
  // |R(i w h)| <= 1 up to w h = 3.70 and > 1 from 3.75; integrator_rk8pd_test measures it).
  // Refuse a run that would need more steps than allowed, naming the limit and the mode,
  // instead of letting the adaptive control crawl.
  const double c_stable = run.integrator.kind == IntegratorKind::RungeKutta8 ? 3.7 : 2.8;
  {
    evaluate(model, ws, motion.s(t0), sd0, motion.sDdot(t0), t0, dir);
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(ws.K, ws.M0, Eigen::EigenvaluesOnly);
    const double lmax = es.info() == Eigen::Success ? es.eigenvalues().maxCoeff() : 0.0;
    if (lmax > 0) {
      const double wmax = std::sqrt(lmax);
      const double h_stable = c_stable / wmax;
      const double steps = (run.t_end - t0) / h_stable;
      if (steps > run.explicit_step_limit) {
        std::ostringstream os;
        os << "integrator.type: explicit Runge-Kutta needs steps below its stability limit " << h_stable
           << " s, set by the highest mode kept (mode " << model.size() << " of the reduced system, omega = " << wmax
           << " rad/s): about " << static_cast<long long>(steps) << " steps for this run, more than the limit "
           << static_cast<long long>(run.explicit_step_limit)
           << "; use generalized_alpha or bdf (unconditionally stable), or keep fewer modes";
        throw std::invalid_argument(os.str());
      }
    }
  }

}

void layOutColumns(const ReducedModel& model, const RunSpec& run, const std::vector<RunObserver*>& observers,
                   std::vector<std::string>& columns, std::vector<int>& first) {
  columns = {"t [s]", "tau [-]", "s [m]"};
  first.clear();
  for (RunObserver* o : observers) {
    first.push_back(static_cast<int>(columns.size()));
    o->addColumns(model, run, columns);
  }
  first.push_back(static_cast<int>(columns.size()));
  for (RunObserver* o : observers) o->begin(model, run, columns);
}

void fillRow(const RunSpec& run, const MotionProfile& motion, const RunState& x,
             const std::vector<RunObserver*>& observers, const std::vector<int>& first, Eigen::VectorXd& row) {
  const double t = x.t, t0 = run.t_start;
  double tau = 0.0;
  if (run.tau_length > 0)
    tau = (run.tau_speed > 0 ? run.tau_speed * (t - t0) : motion.s(t) - motion.s(t0)) / run.tau_length;
  row(0) = t;
  row(1) = tau;
  row(2) = motion.s(t);
  for (std::size_t i = 0; i < observers.size(); ++i)
    observers[i]->fill(x, row.segment(first[i], first[i + 1] - first[i]));
}

}  // namespace flextrack::detail
