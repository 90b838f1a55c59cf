// simbody_case: the full-order Simbody model of one validation case, run once, with its cost.
// Prints the model size (bodies, coordinates, constraints), the integrator's steps, the wall
// time and the peak of the first probe: the quickest way to see what a case costs before it
// goes into the validation matrix.
//
// usage: simbody_case SCENE.json [accuracy=1e-6] [integrator=rkm] [elements=0 (scene's)]
//        [example=1|2 (default: 2 when the file name contains "example2")] [constraint tolerance=1e-9]
//        [history.csv: t, probes, wheel loads of every sample reached]
// Environment: FLEXTRACK_FRACTION=f runs only the leading fraction f of the samples.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "harness/cases.hpp"

int main(int argc, char** argv) {
  namespace h = flextrack::validation::harness;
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
    h::Prepared p = h::prepare(c, ".");
    // FLEXTRACK_FRACTION in (0, 1]: run only that leading fraction of the samples (diagnosis).
    if (const char* f = std::getenv("FLEXTRACK_FRACTION")) {
      const Eigen::Index n = std::max<Eigen::Index>(2, static_cast<Eigen::Index>(std::stod(f) * p.times.size()));
      if (n < p.times.size()) p.times.conservativeResize(n);
    }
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
    if (argc > 7) {
      std::ofstream out(argv[7]);
      for (Eigen::Index i = 0; i < r.t.size(); ++i) {
        out << r.t[i];
        for (Eigen::Index j = 0; j < r.probes.cols(); ++j) out << "," << r.probes(i, j);
        for (Eigen::Index k = 0; k < r.loads.cols(); ++k) out << "," << r.loads(i, k);
        out << "\n";
      }
    }
    return r.ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "simbody_case: %s\n", e.what());
    return 2;
  }
}
