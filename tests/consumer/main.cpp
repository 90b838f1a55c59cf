// Two 10 t wheels, 3 m apart, cross a 20 m simply supported steel beam at 20 m/s.
#include <flextrack/fe/fe_model.hpp>
#include <flextrack/track/motion.hpp>
#include <flextrack/model/reduced_model.hpp>
#include <flextrack/simulation/simulation.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

int main() {
  using namespace flextrack;
  const double length = 20.0, spacing = 3.0, speed = 20.0;  // [m], [m], [m/s]
  const int elements = 40;

  BeamSection steel;
  steel.E = 210e9;  // [Pa]
  steel.A = 0.1;    // [m^2]
  steel.Iz = 0.01;  // [m^4]
  steel.rho = 7850; // [kg/m^3]

  ModelSpec spec;
  spec.structure =
      makeBeam(2, length, elements, steel, MassKind::Consistent, BeamEnds::PinnedPinned);
  spec.structure_modes = 10;
  spec.structure_damping.kind = DampingSpec::Kind::Modal;
  spec.structure_damping.ratio = 0.01;

  Eigen::MatrixX3d wheel_positions(2, 3);
  wheel_positions << 0.0, 0.0, 0.0,  // front wheel over the left support
      -spacing, 0.0, 0.0;            // rear wheel on the approach track
  spec.vehicle = makeWheelSet(2, Eigen::Vector2d(1e4, 1e4), wheel_positions);
  Rail rail;
  for (int e = 0; e < elements; ++e) rail.elements.push_back(e);
  rail.approach_length = spacing;
  rail.exit_length = 2 * spacing;
  spec.rails = {rail};
  spec.wheels = {{0, 0}, {1, 0}};
  spec.gravity = Eigen::Vector3d(0.0, -9.81, 0.0);
  const ReducedModel model(std::move(spec));

  RunSpec run;
  run.motion = makeConstantSpeed(0.0, speed);
  run.integrator.dt = 1e-3;
  run.initial.kind = InitialState::Kind::Static;  // sagging under its own weight
  run.t_end = (length + spacing) / speed;         // until the rear wheel leaves
  run.probes.push_back({Probe::Kind::StructureDof, elements / 2, Uy, 0, 0.0, "midspan_uy"});
  const RunResult result = simulate(model, run);
  if (!result.ok) {
    std::fprintf(stderr, "simulation failed: %s\n", result.message.c_str());
    return 1;
  }

  std::size_t col = 0;  // the probe's column: "midspan_uy [m]"
  while (col < result.columns.size() && result.columns[col].rfind("midspan_uy", 0) != 0) ++col;
  if (col == result.columns.size()) return 1;
  double peak = 0;
  for (const Eigen::VectorXd& row : result.rows)
    peak = std::max(peak, std::abs(row(col) - result.rows.front()(col)));
  std::printf("peak midspan deflection under the vehicle: %.3f mm\n", 1e3 * peak);
}
