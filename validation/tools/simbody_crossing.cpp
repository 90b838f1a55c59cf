// simbody_crossing: one crossing of a pinned-pinned beam by a moving mass (or force) with the
// full-order Simbody reference model; prints the model size, cost and the midspan history.
//
// usage: simbody_crossing [elements=10] [integrator=cpodes] [accuracy=1e-6] [mass=lumped|consistent]
//                         [alpha=0.5] [mu=0.5] [beta=0 (stiffness-proportional damping, s)]
// Beam: L = 10 m, E = 2.1e11 Pa, I = 8e-6 m^4, A = 4e-3 m^2, rho = 7850 kg/m^3, 2D (flextrack
// makeBeam); vehicle: one point mass mu rho A L carrying its weight (g = 9.81 m/s^2); mu = 0:
// the moving force rho A L g on a vehicle of mass 1e-6 rho A L. Enters at x = 0 at t = 0,
// leaves at t = L / v; the run goes to 1.2 L / v.

#include "simbody/full_order.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>

int main(int argc, char** argv) {
  using namespace flextrack;
  using namespace flextrack::validation;
  const int ne = argc > 1 ? std::atoi(argv[1]) : 10;
  const std::string integ = argc > 2 ? argv[2] : "cpodes";
  const double acc = argc > 3 ? std::atof(argv[3]) : 1e-6;
  const bool lumped = argc > 4 ? std::string(argv[4]) != "consistent" : true;
  const double alpha = argc > 5 ? std::atof(argv[5]) : 0.5;
  const double mu = argc > 6 ? std::atof(argv[6]) : 0.5;
  const double beta = argc > 7 ? std::atof(argv[7]) : 0.0;

  BeamSection sec;
  sec.E = 2.1e11; sec.A = 4e-3; sec.Iz = 8e-6; sec.Iy = 8e-6; sec.rho = 7850;
  const double L = 10, g = 9.81, mpl = sec.massPerLength();
  FullOrderScene sc;
  sc.structure = makeBeam(2, L, ne, sec, lumped ? MassKind::Lumped : MassKind::Consistent, BeamEnds::PinnedPinned);
  // mu = 0: a force of the weight of mass rho L (a vehicle of mass 1e-6 rho L carries it).
  const double m = mu > 0 ? mu * mpl * L : 1e-6 * mpl * L;
  sc.vehicle = makePointMass(2, m, Eigen::Vector3d::Zero());
  sc.wheel_nodes = {0};
  FullOrderRail rail;
  for (int e = 0; e < static_cast<int>(sc.structure.elements.size()); ++e) rail.elements.push_back(e);
  sc.rails = {rail};
  const double omega1 = std::pow(std::numbers::pi / L, 2) * std::sqrt(sec.E * sec.Iz / mpl);
  const double v = alpha * omega1 * L / std::numbers::pi, t_exit = L / v;
  sc.s = [v](double t) { return v * t; };
  sc.s_dot = [v](double) { return v; };
  sc.s_ddot = [](double) { return 0.0; };
  // The vehicle's weight as a load on the wheel (the beam's self-weight is a separate static
  // deflection and is left out).
  sc.vehicle_load = Eigen::Vector2d(0, -(mu > 0 ? m : mpl * L) * g);
  if (beta > 0) { sc.structure_damping.kind = FullOrderDamping::Kind::Rayleigh; sc.structure_damping.beta = beta; }
  FullOrderOptions o;
  o.integrator = integ;
  o.accuracy = acc;
  const int nout = 50;
  for (int k = 1; k <= nout; ++k) o.output_times.push_back(1.2 * k * t_exit / nout);
  int mid = sc.structure.dof(ne / 2, Uy);
  o.probes = {mid};
  const FullOrderResult r = runFullOrder(sc, o);
  std::printf("# elements %d, %s mass (%s coordinates), integrator %s, accuracy %g, alpha %g, mu %g, beta %g\n",
              ne, lumped ? "lumped" : "consistent", r.structure_coordinates.c_str(), integ.c_str(), acc, alpha, mu, beta);
  std::printf("# bodies %d, coordinates %d, constraints %d, steps %ld, realizations %ld, segments %d, events %zu, wall %.3f s, ok %d %s\n",
              r.num_bodies, r.num_coordinates, r.num_constraints, r.steps, r.realizations, r.segments, r.events.size(),
              r.wall_seconds, r.ok ? 1 : 0, r.message.c_str());
  double emax = 0;
  for (const auto& ev : r.events) emax = std::max(emax, ev.velocity_error);
  std::printf("# max velocity jump at a node crossing %g m/s\n", emax);
  std::printf("# tau  w_mid/l  F_y/N\n");
  for (int i = 0; i < r.times.size(); ++i)
    std::printf("%.4f %.9e %.6e\n", r.times[i] / t_exit, r.probes(i, 0) / L, r.contact_forces[0](i, 1));
  return r.ok ? 0 : 1;
}
