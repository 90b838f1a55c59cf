/// @file
/// Calibration of the planar truss of the paper's example 2 (Sec. V; docs/example2-calibration.md):
/// a free-free truss 100 ft long, 65,000 lbm, aluminium, first flexible frequency 0.66 rad/s. The
/// paper gives no geometry; this program fixes a bay layout and solves for the member area that
/// gives the stated frequency at the stated mass.
///
/// Layout (makePlanarTruss): `bays` equal bays over l = 30.48 m, depth h (default: square
/// bays, 20 bays of 5 ft), two chords of Beam elements (the rails run on the top chord),
/// verticals and alternating diagonals as pin-jointed Bars. Every member is the same thin
/// round aluminium tube of area A (diameter-to-wall ratio D/t = 20: D = sqrt(20 A / pi),
/// I = A D^2 / 8 for the chords' own bending). The rest of the 29,483.5 kg is non-structural
/// mass, uniform along the two chords, so that the total mass is exact for every A:
///   m_ns = (M - rho A L_members) / (2 l)   [kg/m per chord],
/// lumped at the chord nodes (m_ns * tributary length: one bay inside, half a bay at the
/// ends; translations only). It is not put on the chord elements as distributed mass: the
/// consistent rotary terms m_ns l^3 / 105 of a 480 kg/m payload on a 9 mm tube, whose
/// rotations only the tube's own bending restrains (the web is pin-jointed), give spurious
/// local modes of the chord nodes BELOW the first truss-bending mode (omega_2 / omega_1 =
/// 1.02 instead of ~2.7); lumped at the nodes they sit above 100 rad/s.
/// The unknown A solves omega_1(A) = 0.66 rad/s, omega_1 = the lowest non-rigid frequency of
/// K x = omega^2 M x (lowestModes; a free-free planar body has 3 rigid modes), by Brent's
/// method (gsl_root_fsolver_brent) on a bracket around the equivalent-beam estimate
///   EI_eq = E A h^2 / 2,  omega_1 = (4.7300 / l)^2 sqrt(EI_eq / (M / l)).
///
/// Usage: calibrate_example2 [--bays N] [--depth H] [--E PA] [--omega W] [--mass KG]
///                           [--write-scenes DIR]
/// --write-scenes writes DIR/example2_alpha{0.2,0.4}_mu{0.1,0.5,1}.json (docs/scene-format.md)
/// with the calibrated truss. Prints the calibrated section, the mass check from the assembled M,
/// the lowest frequencies, and the equivalent continuous beam, in a form
/// docs/example2-calibration.md and the reference_models/example2_*.json scenes quote.

#include <flextrack/fe/fe_model.hpp>
#include <flextrack/reduction/modal.hpp>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <utility>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace {

constexpr double kFoot = 0.3048;            // [m], exact
constexpr double kPoundMass = 0.45359237;   // [kg], exact
constexpr double kPi = 3.14159265358979323846;
// First root of cos(x) cosh(x) = 1: the free-free Euler-Bernoulli beam, omega_1 =
// (beta_1 l)^2 / l^2 sqrt(EI / m).
constexpr double kFreeFreeBetaL = 4.730040744862704;

struct Problem {
  double length = 100 * kFoot;          // l [m]
  double mass = 65000 * kPoundMass;     // M [kg]
  double omega_target = 0.66;           // [rad/s]
  double E = 70e9;                      // aluminium [Pa]
  double rho = 2700;                    // [kg/m^3]
  int bays = 20;
  double depth = 0;                     // h [m]; 0 = bay length (square bays)
  double tube_d_over_t = 20;
  // The rail: the top and bottom chords' own bending inertia [m^4] and a distributed rail mass
  // [kg/m] (counted as structure, consistent mass: it gives the chord-node rotations inertia).
  // A thin tube's own I (rail_I = 0) is a 7.9 mm tube carrying a 3-30 t point mass: with all
  // modes kept the mass bends the member between two nodes (local stiffness ~70 N/m) and the
  // run is not a truss problem any more (docs/example2-calibration.md, "The rail").
  double rail_I = 1.0e-6;
  double rail_mass = 20;
  std::string callback_error;           // set when omegaResidual failed inside GSL
  std::string scene_dir;                // --write-scenes: where the example-2 scenes go
};

/// Member section of area A: a thin round tube, D/t fixed.
flextrack::BeamSection tube(const Problem& p, double A, double added_mass_per_length = 0) {
  flextrack::BeamSection s;
  s.E = p.E;
  s.A = A;
  s.rho = p.rho;
  const double D = std::sqrt(p.tube_d_over_t * A / kPi);  // A = pi D t, t = D / (D/t)
  s.Iz = A * D * D / 8;                                    // thin tube: I = pi D^3 t / 8
  s.added_mass_per_length = added_mass_per_length;
  return s;
}

/// Chord section: the tube's area (axial stiffness: the truss's bending), the rail's bending
/// inertia (rail_I > 0) and the rail's mass per length as distributed added mass.
flextrack::BeamSection chordSection(const Problem& p, double A) {
  flextrack::BeamSection s = tube(p, A, p.rail_mass);
  if (p.rail_I > 0) s.Iz = s.Iy = p.rail_I;
  return s;
}

double bayLength(const Problem& p) { return p.length / p.bays; }

/// Total member length: 2 chords, bays + 1 verticals, one diagonal per bay.
double memberLength(const Problem& p) {
  const double b = bayLength(p), h = p.depth;
  return 2 * p.length + (p.bays + 1) * h + p.bays * std::hypot(b, h);
}

/// Structural mass: the tubes and the rail mass on both chords.
double structuralMass(const Problem& p, double A) {
  return p.rho * A * memberLength(p) + 2 * p.length * p.rail_mass;
}

/// Non-structural mass per chord length that makes the total mass M for members of area A.
double addedMassPerLength(const Problem& p, double A) {
  return (p.mass - structuralMass(p, A)) / (2 * p.length);
}

/// Chord node mass of the non-structural mass: m_ns times the tributary chord length.
double nodeMass(const Problem& p, double A, int i) {
  const double share = (i == 0 || i == p.bays) ? 0.5 : 1.0;
  return addedMassPerLength(p, A) * share * bayLength(p);
}

flextrack::FeModel truss(const Problem& p, double A) {
  if (addedMassPerLength(p, A) < 0)
    throw std::runtime_error("area " + std::to_string(A) +
                             " m^2 makes the members heavier than the whole truss");
  flextrack::FeModel model =
      flextrack::makePlanarTruss(p.bays, bayLength(p), p.depth, chordSection(p, A), tube(p, A),
                                 flextrack::MassKind::Consistent, /*web_as_beams=*/false);
  // Node numbering of makePlanarTruss: bottom chord 0..bays, top chord bays+1..2 bays+1.
  for (int i = 0; i <= p.bays; ++i) {
    flextrack::addNodalMass(model, i, nodeMass(p, A, i));
    flextrack::addNodalMass(model, p.bays + 1 + i, nodeMass(p, A, i));
  }
  return model;
}

struct Frequencies {
  int rigid = 0;
  double omega[3] = {0, 0, 0};  // lowest three flexible [rad/s]
};

Frequencies flexibleFrequencies(const flextrack::FeModel& model) {
  // 3 rigid modes (free-free, planar) + 3 flexible.
  const flextrack::Modes modes = flextrack::lowestModes(model, 6);
  Frequencies f;
  f.rigid = modes.rigid;
  if (modes.rigid != 3)
    throw std::runtime_error("expected 3 rigid-body modes of the free-free planar truss, found " +
                             std::to_string(modes.rigid));
  const Eigen::VectorXd w = modes.omega();
  for (int k = 0; k < 3; ++k) f.omega[k] = w(3 + k);
  return f;
}

/// omega_1(A) - target, for GSL. No exception may cross the C library: a failure is stored
/// and reported as NaN (Brent then stops with GSL_EBADFUNC).
double omegaResidual(double A, void* params) {
  Problem& p = *static_cast<Problem*>(params);
  try {
    return flexibleFrequencies(truss(p, A)).omega[0] - p.omega_target;
  } catch (const std::exception& e) {
    p.callback_error = e.what();
    return std::nan("");
  }
}

/// r^T M r for a unit rigid translation r along `component` (Ux or Uy): the total mass that
/// the assembled consistent mass matrix carries.
double assembledMass(const flextrack::FeModel& m, int component) {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(m.numDofs());
  for (int n = 0; n < m.numNodes(); ++n)
    if (m.dof(n, component) >= 0) r(m.dof(n, component)) = 1;
  return r.dot(m.M * r);
}

Problem parse(int argc, char** argv) {
  Problem p;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto text = [&]() {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return std::string(argv[++i]);
    };
    auto value = [&]() { return std::stod(text()); };
    if (a == "--bays") p.bays = static_cast<int>(value());
    else if (a == "--depth") p.depth = value();
    else if (a == "--E") p.E = value();
    else if (a == "--omega") p.omega_target = value();
    else if (a == "--mass") p.mass = value();
    else if (a == "--rail-I") p.rail_I = value();
    else if (a == "--rail-mass") p.rail_mass = value();
    else if (a == "--write-scenes") p.scene_dir = text();
    else if (a == "--help" || a == "-h") {
      std::printf("usage: calibrate_example2 [--bays N] [--depth H] [--E PA] [--omega W] "
                  "[--mass KG] [--rail-I M4 (0: the tube's own)] [--rail-mass KG_PER_M] [--write-scenes DIR]\n");
      std::exit(0);
    } else {
      throw std::invalid_argument("unknown argument '" + a + "'");
    }
  }
  if (p.bays < 1 || p.depth < 0 || !(p.E > 0) || !(p.omega_target > 0) || !(p.mass > 0) ||
      p.rail_I < 0 || p.rail_mass < 0)
    throw std::invalid_argument("need bays >= 1, depth >= 0, E, omega, mass > 0, rail-I, rail-mass >= 0");
  if (p.depth == 0) p.depth = bayLength(p);
  return p;
}

// ---------------------------------------------------------------- scenes

/// Initial amplitude of the first free-free mode: largest structure displacement (a tip's
/// lateral displacement) = l / 100.
constexpr double kAmplitudeOverLength = 0.01;

nlohmann::ordered_json sectionJson(const flextrack::BeamSection& s, bool bending) {
  nlohmann::ordered_json j;
  j["E"] = s.E;
  j["A"] = s.A;
  if (bending) j["I"] = s.Iz;
  j["rho"] = s.rho;
  if (s.added_mass_per_length > 0) j["added_mass_per_length"] = s.added_mass_per_length;
  return j;
}

/// One example-2 scene (docs/scene-format.md): the calibrated free-free truss, initially in
/// its first flexible mode, a point mass crossing the top chord at constant speed.
nlohmann::ordered_json exampleScene(const Problem& p, double A, double omega1, double alpha,
                                    double mu, const std::string& mu_text) {
  nlohmann::ordered_json j;
  const double amplitude = kAmplitudeOverLength * p.length;
  char desc[1400];
  std::snprintf(desc, sizeof desc,
                "Paper Example 2 (Sec. V, Figs. 2b and 4): a point mass crosses a free-free planar "
                "aluminium truss at constant speed; alpha = %g, mu = %s. Truss calibrated by "
                "tools/bench/calibrate_example2 (docs/example2-calibration.md): l = 100 ft = %.4f m, "
                "M = 65,000 lbm = %.4f kg, omega_1 = %.6f rad/s; %d square bays of %.4f m, chords "
                "Beam elements (the rails: I = %.3e m^4, rail mass %.4g kg/m), pin-jointed Bar web, "
                "every member a round tube of A = %.6e m^2, the non-structural mass lumped at the chord nodes. No gravity (orbit), no damping. "
                "Starts in the first free-free mode, largest displacement (the tips) %.4f m = l/100; "
                "the mass starts at the left end of the top chord and the run ends when it leaves "
                "at the right end. Probes: lateral (Uy) displacement of the left and right tips of "
                "the top chord.",
                alpha, mu_text.c_str(), p.length, p.mass, omega1, p.bays, bayLength(p), chordSection(p, A).Iz,
                p.rail_mass, A, amplitude);
  j["description"] = desc;
  nlohmann::ordered_json st;
  st["type"] = "planar_truss";
  st["bays"] = p.bays;
  st["bay_length"] = bayLength(p);
  st["depth"] = p.depth;
  st["chord"] = sectionJson(chordSection(p, A), true);
  st["web"] = sectionJson(tube(p, A), false);
  st["web_as_beams"] = false;
  st["mass"] = "consistent";
  nlohmann::ordered_json nodal = nlohmann::ordered_json::array();
  for (int chord = 0; chord < 2; ++chord)
    for (int i = 0; i <= p.bays; ++i)
      nodal.push_back({{"node", chord * (p.bays + 1) + i}, {"mass", nodeMass(p, A, i)}});
  st["nodal_masses"] = nodal;
  st["modes"] = 15;  // 3 rigid + 12 flexible: up to 11.1 rad/s = 17 omega_1
  j["structure"] = st;
  j["nondimensional"] = {{"alpha", alpha}, {"mu", mu}};
  j["vehicle"] = {{"type", "point_mass"}, {"rail", 0}, {"offset", 0.0}};
  j["rails"] = nlohmann::ordered_json::array({{{"chord", "top"}}});
  j["motion"] = {{"type", "constant_speed"}, {"s0", 0.0}};
  j["initial"] = {{"type", "mode"}, {"mode", 1}, {"amplitude", amplitude}};
  j["integrator"] = {{"type", "generalized_alpha"}, {"steps", 4000}, {"rho_inf", 0.9}};
  j["time"] = {{"start", 0.0}, {"end", "exit"}};
  const int left = p.bays + 1, right = 2 * p.bays + 1;  // top chord ends
  j["output"] = {
      {"samples", 400},
      {"probes",
       nlohmann::ordered_json::array(
           {{{"label", "left_tip"}, {"body", "structure"}, {"node", left}, {"component", "Uy"}},
            {{"label", "right_tip"}, {"body", "structure"}, {"node", right}, {"component", "Uy"}}})},
      {"wheel_forces", true},
      {"energy", true}};
  return j;
}

void writeScenes(const Problem& p, double A, double omega1) {
  std::filesystem::create_directories(p.scene_dir);
  const std::pair<double, const char*> mus[] = {{0.1, "0.1"}, {0.5, "0.5"}, {1.0, "1"}};
  for (const auto& [alpha, alpha_text] : {std::pair{0.2, "0.2"}, std::pair{0.4, "0.4"}})
    for (const auto& [mu, mu_text] : mus) {
      const std::filesystem::path file = std::filesystem::path(p.scene_dir) /
          (std::string("example2_alpha") + alpha_text + "_mu" + mu_text + ".json");
      std::ofstream out(file);
      out << exampleScene(p, A, omega1, alpha, mu, mu_text).dump(2) << "\n";
      if (!out) throw std::runtime_error("cannot write " + file.string());
      std::printf("  wrote %s\n", file.string().c_str());
    }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    Problem p = parse(argc, argv);
    gsl_set_error_handler_off();
    const double m_per_l = p.mass / p.length;
    // Equivalent-beam estimate of A: EI_eq = E A h^2 / 2 (chords only, no shear flexibility).
    const double ei_needed = std::pow(p.omega_target * p.length * p.length /
                                          (kFreeFreeBetaL * kFreeFreeBetaL), 2) * m_per_l;
    // The rail's own bending (2 chords) carries part of it: EI_eq = E A h^2 / 2 + 2 E I_rail.
    const double ei_rail = p.rail_I > 0 ? 2 * p.E * p.rail_I : 0.0;
    if (!(ei_rail < 0.8 * ei_needed))
      throw std::invalid_argument("--rail-I " + std::to_string(p.rail_I) + " m^4: the two rails alone give EI = " +
                                  std::to_string(ei_rail) + " N m^2, more than 80 % of the " + std::to_string(ei_needed) +
                                  " N m^2 the target frequency allows");
    const double A0 = 2 * (ei_needed - ei_rail) / (p.E * p.depth * p.depth);

    std::printf("example 2 truss calibration\n");
    std::printf("  target: l = %.4f m (100 ft), M = %.4f kg (65,000 lbm), omega_1 = %.4f rad/s\n",
                p.length, p.mass, p.omega_target);
    std::printf("  aluminium: E = %.4g Pa, rho = %.0f kg/m^3\n", p.E, p.rho);
    std::printf("  layout: %d bays of %.4f m, depth %.4f m, chords = Beam elements, web = Bars;"
                " members: round tubes D/t = %.0f\n",
                p.bays, bayLength(p), p.depth, p.tube_d_over_t);
    std::printf("  equivalent-beam estimate: EI = %.6g N m^2, A = %.6g m^2\n", ei_needed, A0);

    // Bracket the root: omega_1 grows with A (stiffness ~ A, mass fixed).
    double lo = A0 / 4, hi = A0 * 4;
    Problem* params = &p;
    const double f_lo = omegaResidual(lo, params), f_hi = omegaResidual(hi, params);
    if (!p.callback_error.empty()) throw std::runtime_error(p.callback_error);
    if (!(f_lo < 0 && f_hi > 0))
      throw std::runtime_error("omega_1 - target does not change sign on [A0/4, 4 A0]");
    gsl_function f{&omegaResidual, params};
    gsl_root_fsolver* solver = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    gsl_root_fsolver_set(solver, &f, lo, hi);
    int status = GSL_CONTINUE, iter = 0;
    double A = A0;
    while (status == GSL_CONTINUE && iter < 100) {
      ++iter;
      if (gsl_root_fsolver_iterate(solver) != GSL_SUCCESS) break;
      A = gsl_root_fsolver_root(solver);
      lo = gsl_root_fsolver_x_lower(solver);
      hi = gsl_root_fsolver_x_upper(solver);
      status = gsl_root_test_interval(lo, hi, 0, 1e-12);
    }
    gsl_root_fsolver_free(solver);
    if (!p.callback_error.empty()) throw std::runtime_error(p.callback_error);
    if (status != GSL_SUCCESS)
      throw std::runtime_error("Brent did not converge in " + std::to_string(iter) +
                               " iterations");

    const flextrack::FeModel model = truss(p, A);
    const Frequencies fr = flexibleFrequencies(model);
    const flextrack::BeamSection chord = chordSection(p, A);
    const double D = std::sqrt(p.tube_d_over_t * A / kPi);
    const double structural = structuralMass(p, A);
    const double ei_truss = p.E * A * p.depth * p.depth / 2 + 2 * p.E * chord.Iz;
    const double omega_beam =
        kFreeFreeBetaL * kFreeFreeBetaL / (p.length * p.length) * std::sqrt(ei_truss / m_per_l);

    std::printf("\nresult (Brent, %d iterations, |interval| < 1e-12 m^2)\n", iter);
    std::printf("  member area A          = %.6e m^2 (tube D = %.4f mm, t = %.4f mm)\n", A,
                1e3 * D, 1e3 * D / p.tube_d_over_t);
    std::printf("  chord (rail) Iz        = %.6e m^4 (%s), rail mass %.4g kg/m\n", chord.Iz,
                p.rail_I > 0 ? "--rail-I" : "the tube's own", p.rail_mass);
    std::printf("  member length, total   = %.4f m\n", memberLength(p));
    std::printf("  structural mass        = %.4f kg (%.5f %% of M)\n", structural,
                100 * structural / p.mass);
    std::printf("  non-structural mass    = %.6f kg/m on each chord: %.6f kg at an inner chord "
                "node, %.6f kg at an end node\n",
                addedMassPerLength(p, A), nodeMass(p, A, 1), nodeMass(p, A, 0));
    std::printf("  assembled mass r^T M r = %.6f kg (x), %.6f kg (y); target %.6f kg\n",
                assembledMass(model, flextrack::Ux), assembledMass(model, flextrack::Uy),
                p.mass);
    std::printf("  rigid modes            = %d\n", fr.rigid);
    std::printf("  flexible omega_1..3    = %.6f %.6f %.6f rad/s\n", fr.omega[0], fr.omega[1],
                fr.omega[2]);
    std::printf("  equivalent beam EI     = %.6e N m^2 (E A h^2/2 + 2 E I_chord), m = %.4f kg/m\n",
                ei_truss, m_per_l);
    std::printf("  beam free-free omega_1 = %.6f rad/s (truss / beam = %.5f)\n", omega_beam,
                fr.omega[0] / omega_beam);
    std::printf("  omega_2/omega_1        = %.5f (Euler-Bernoulli free-free beam: %.5f)\n",
                fr.omega[1] / fr.omega[0], std::pow(7.853204624095838 / kFreeFreeBetaL, 2));
    // Shape of the first flexible mode on the rail (top chord): a beam-like truss has the
    // free-free beam's tip / midspan ratio 2 / -1.2147 = -1.6466 and equal tips.
    {
      const flextrack::Modes modes = flextrack::lowestModes(model, 4);
      const Eigen::VectorXd phi = modes.phi.col(3);
      auto uy = [&](int node) { return phi(model.dof(node, flextrack::Uy)); };
      const int left = p.bays + 1, right = 2 * p.bays + 1, mid = p.bays + 1 + p.bays / 2;
      std::printf("  mode 1 top chord uy    = %.6f (left tip) %.6f (mid) %.6f (right tip); "
                  "tip/mid = %.4f (beam: -1.6466)\n",
                  uy(left), uy(mid), uy(right), uy(left) / uy(mid));
    }
    // Speeds of the paper's runs: alpha = pi v / (omega_1 l) (Eq. (82), as docs/theory.md,
    // "Corrections to the paper", reads it).
    for (double alpha : {0.2, 0.4})
      std::printf("  alpha = %.1f: v = %.6f m/s, crossing time l/v = %.4f s\n", alpha,
                  alpha * fr.omega[0] * p.length / kPi, kPi / (alpha * fr.omega[0]));
    if (!p.scene_dir.empty()) writeScenes(p, A, fr.omega[0]);
    const double residual = std::abs(fr.omega[0] - p.omega_target);
    if (residual > 1e-6 * p.omega_target) {
      std::printf("FAIL: |omega_1 - target| = %.3e rad/s\n", residual);
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "calibrate_example2: %s\n", e.what());
    return 2;
  }
}
