// simbody_case: the full-order Simbody model of one validation case, run once, with its cost.
// Prints the model size (bodies, coordinates, constraints), the integrator's steps, the wall
// time and the peak of the first probe: the quickest way to see what a case costs before it
// goes into the validation matrix.
//
// usage: simbody_case SCENE.json [accuracy=1e-6] [integrator=rkm] [elements=0 (scene's)]
//        [example=1|2 (default: 2 when the file name contains "example2")] [constraint tolerance=1e-9]
#include <cstdio>
#include <string>

#include "harness/cases.hpp"

int main(int argc, char** argv) {
  namespace h = flextrack_validation::harness;
  namespace fv = flextrack::validation;
  if (argc < 2) {
    std::fprintf(stderr, "usage: simbody_case SCENE.json [accuracy] [integrator] [elements] [example]\n");
    return 2;
  }
  try {
    h::Case c;
    c.scene = argv[1];
    c.name = c.scene;
    c.example = c.scene.find("example2") != std::string::npos ? 2 : 1;
    const double acc = argc > 2 ? std::stod(argv[2]) : 1e-6;
    const std::string integ = argc > 3 ? argv[3] : "rkm";
    if (argc > 4) c.elements = std::stoi(argv[4]);
    if (argc > 5) c.example = std::stoi(argv[5]);
    const double ctol = argc > 6 ? std::stod(argv[6]) : fv::FullOrderOptions().constraint_tolerance;
    const h::Prepared p = h::prepare(c, ".");
    Eigen::VectorXd q0;
    if (c.example == 2)
      q0 = h::firstFlexibleMode(p.scene.model.structure, p.scene.run.initial.amplitude, p.probe_dofs[0], 1);
    fv::FullOrderOptions o;
    o.accuracy = acc;
    o.integrator = integ;
    o.constraint_tolerance = ctol;
    const h::History r = h::runSimbody(p, o, q0);
    std::printf("%s: example %d, %d structure DOFs, integrator %s, accuracy %g: %s, %ld steps, %.3f s wall, "
                "peak |%s| %.6e m%s%s\n",
                c.scene.c_str(), c.example, p.dofs, integ.c_str(), acc, r.ok ? "ok" : "FAILED", r.steps, r.seconds,
                p.probe_names[0].c_str(), r.probes.rows() ? r.probes.col(0).cwiseAbs().maxCoeff() : 0.0,
                r.ok ? "" : ": ", r.message.c_str());
    return r.ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "simbody_case: %s\n", e.what());
    return 2;
  }
}
