// Common readers of the scene file's sections (scene_readers.hpp): components, beam sections,
// mass kinds, paths, Matrix Market bodies, damping, time functions, modes, axle loads, speeds.
// The structure body is read in structure_body.cpp, the rails in rail_paths.cpp.

#include "scene/scene_readers.hpp"

#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "flextrack/io/matrix_market.hpp"
#include "flextrack/reduction/modal.hpp"
#include "flextrack/fe/rigid_body.hpp"
#include "common/text_detail.hpp"

namespace flextrack::detail {

using json = nlohmann::json;

/// Component name -> Component, valid in `dim`.
int readComponent(const JsonValue& v, int dim) {
  const std::vector<std::string> names2{"Ux", "Uy", "Rz"};
  const std::string c = v.choice(dim == 2 ? names2 : kComponentNames);
  return static_cast<int>(std::find(kComponentNames.begin(), kComponentNames.end(), c) -
                          kComponentNames.begin());
}

BeamSection readSection(const JsonValue& v, int dim, bool bending_optional) {
  v.requireKeys({"E", "A", "I", "Iz", "Iy", "J", "G", "rho", "mass_per_length",
                 "added_mass_per_length"});
  BeamSection s;
  s.E = v.at("E", "Young's modulus > 0 [Pa]").positive();
  s.A = v.at("A", "area > 0 [m^2]").positive();
  const std::string ik = v.atMostOne({"I", "Iz"});
  if (!ik.empty()) s.Iz = v.at(ik).positive();
  else if (!bending_optional) v.at("I", "second moment of area > 0 [m^4]");
  if (dim == 2) {
    for (const char* k : {"Iy", "J", "G"})
      if (v.has(k)) v.at(k).failMessage(std::string("\"") + k + "\" is for 3D models only (dim 3)");
  } else {
    if (v.has("Iy")) {
      s.Iy = v.at("Iy").positive();
    } else if (ik == "I") {
      s.Iy = s.Iz;  // "I": the same second moment in both bending planes
    } else if (!bending_optional) {
      v.at("Iy", "second moment of area > 0 [m^4] (or give \"I\" for both planes)");
    }
    if (v.has("J") || !bending_optional) s.J = v.at("J", "torsion constant > 0 [m^4]").positive();
    if (v.has("G") || !bending_optional) s.G = v.at("G", "shear modulus > 0 [Pa]").positive();
  }
  const std::string mk = v.exactlyOne({"rho", "mass_per_length"});
  if (mk == "rho") s.rho = v.at("rho").positive();
  else s.rho = v.at("mass_per_length").positive() / s.A;
  s.added_mass_per_length = v.number("added_mass_per_length", 0.0);
  if (v.has("added_mass_per_length")) v.at("added_mass_per_length").nonNegative();
  return s;
}

MassKind readMassKind(const JsonValue& o) {
  const auto v = o.find("mass");
  if (!v) return MassKind::Consistent;
  return v->choice({"consistent", "lumped"}) == "lumped" ? MassKind::Lumped : MassKind::Consistent;
}

/// Total translational mass: r^T M r over the unit rigid translations, the largest over the axes.
double totalMass(const FeModel& m, int* axis) {
  double best = 0;
  int best_axis = 0;
  for (int c = 0; c < m.dim; ++c) {
    Eigen::VectorXd r = Eigen::VectorXd::Zero(m.numDofs());
    for (int n = 0; n < m.numNodes(); ++n)
      if (m.dof(n, c) >= 0) r(m.dof(n, c)) = 1;
    const double mass = r.dot(m.M * r);
    // Strictly larger: along x unless another axis carries more (a model without Ux DOFs).
    if (mass > best * (1 + 1e-12)) {
      best = mass;
      best_axis = c;
    }
  }
  if (axis) *axis = best_axis;
  return best;
}

std::string resolvePath(const std::string& scene_path, const JsonValue& v) {
  const std::string p = v.string();
  if (p.empty()) v.fail("a file path");
  std::filesystem::path fp(p);
  if (fp.is_relative()) fp = std::filesystem::path(scene_path).parent_path() / fp;
  if (!std::filesystem::exists(fp)) v.fail("an existing file (looked for " + fp.string() + ")");
  return fp.string();
}

FeModel readMatrixMarketBody(const std::string& scene_path, const JsonValue& o, bool structure) {
  const std::string mass = resolvePath(scene_path, o.at("mass", "a Matrix Market file"));
  const std::string stiffness = resolvePath(scene_path, o.at("stiffness", "a Matrix Market file"));
  const std::string mesh = resolvePath(scene_path, o.at("mesh", "a JSON mesh file"));
  std::string damping;
  if (o.has("damping_matrix")) damping = resolvePath(scene_path, o.at("damping_matrix"));
  // readFeModel's InputError already names the matrix/mesh file and the entry.
  // A structure's K is tested by the factorisation of its eigen-solve (the mechanism check or
  // the build, lowestModes), not by a second one here.
  FeModel m = readFeModel(mass, stiffness, mesh, damping, !structure);
  // Unit-acceleration loads for matrices exported already constrained (readFeModel's M r
  // cannot rebuild the coupling to DOFs that are not in the file).
  if (auto v = o.find("gravity_load")) readGravityLoadFile(m, scene_path, *v);
  return m;
}

DampingSpec readDamping(const JsonValue& v, const FeModel& body, int modes, bool structure, const std::string& type) {
  if (structure)
    v.requireKeys({"modal_ratio", "modal_ratios", "rayleigh", "matrix", "rigid_body_modes", "en1991_additional", "span"});
  else
    v.requireKeys({"modal_ratio", "modal_ratios", "rayleigh", "matrix"});
  DampingSpec d;
  if (auto r = v.find("rigid_body_modes")) d.rigid_body_modes = r->boolean();
  const std::string k = v.exactlyOne({"modal_ratio", "modal_ratios", "rayleigh", "matrix"});
  if (k == "modal_ratio") {
    d.kind = DampingSpec::Kind::Modal;
    d.ratio = v.at(k).inRange(0, 1, false, true);
  } else if (k == "modal_ratios") {
    d.kind = DampingSpec::Kind::Modal;
    const std::vector<JsonValue> items = v.at(k).array(1);
    if (static_cast<int>(items.size()) > modes)
      v.at(k).fail("at most " + std::to_string(modes) + " ratios (one per kept mode)");
    d.ratios.resize(static_cast<int>(items.size()));
    for (std::size_t i = 0; i < items.size(); ++i)
      d.ratios(static_cast<int>(i)) = items[i].inRange(0, 1, false, true);
  } else if (k == "rayleigh") {
    const std::vector<JsonValue> ab = v.at(k).array();
    if (ab.size() != 2) v.at(k).fail("[alpha, beta] (D = alpha M + beta K) [1/s, s]");
    d.kind = DampingSpec::Kind::Rayleigh;
    d.alpha = ab[0].nonNegative();
    d.beta = ab[1].nonNegative();
  } else {
    if (!v.at(k).boolean()) v.at(k).fail("true (use the damping matrix of the model) or remove it");
    if (!body.D) {
      const std::string what = structure ? "structure" : "vehicle";
      if (type == "matrix_market")
        v.at(k).failMessage("the " + what + " has no damping matrix: give " + what + ".damping_matrix (a Matrix Market file)");
      v.at(k).failMessage("a " + what + " of type \"" + type + "\" has no damping matrix (only a \"matrix_market\" " + what +
                          " reads one, from \"damping_matrix\"): give \"modal_ratio\", \"modal_ratios\" or \"rayleigh\"");
    }
    d.kind = DampingSpec::Kind::Matrix;
  }
  return d;
}

// ---------------------------------------------------------------- helpers for time functions

std::function<double(double)> readTimeFunction(const JsonValue& v) {
  v.at("type", "\"constant\", \"sine\", \"ramp\" or \"table\"");
  const std::string type = v.at("type").choice({"constant", "sine", "ramp", "table"});
  if (type == "constant") {
    v.requireKeys({"type"});
    return {};
  }
  if (type == "sine") {
    v.requireKeys({"type", "frequency", "phase"});
    const double f = v.at("frequency", "frequency > 0 [Hz]").positive();
    const double ph = v.number("phase", 0.0);
    return [f, ph](double t) { return std::sin(2 * kPi * f * t + ph); };
  }
  if (type == "ramp") {
    v.requireKeys({"type", "start", "duration"});
    const double t0 = v.number("start", 0.0);
    const double T = v.at("duration", "ramp duration > 0 [s]").positive();
    return [t0, T](double t) { return std::clamp((t - t0) / T, 0.0, 1.0); };
  }
  v.requireKeys({"type", "t", "f"});
  const Eigen::VectorXd t = v.at("t", "increasing times [s]").numbers(2);
  const Eigen::VectorXd f = v.at("f", "factors [-]").numbers(2);
  if (t.size() != f.size()) v.at("f").fail(std::to_string(t.size()) + " values (as many as t)");
  for (int i = 1; i < t.size(); ++i)
    if (!(t(i) > t(i - 1))) v.at("t").array()[i].fail("a time greater than the previous one");
  // Piecewise linear, constant outside the table.
  return [t, f](double x) {
    if (x <= t(0)) return f(0);
    if (x >= t(t.size() - 1)) return f(f.size() - 1);
    const int i = static_cast<int>(std::upper_bound(t.data(), t.data() + t.size(), x) - t.data()) - 1;
    const double w = (x - t(i)) / (t(i + 1) - t(i));
    return (1 - w) * f(i) + w * f(i + 1);
  };
}

int readModes(const JsonValue& o, const std::string& key, int fallback, int available,
              const std::string& what) {
  const auto v = o.find(key);
  if (!v) return std::min(fallback, available);
  const int k = v->integerAtLeast(key == "modes" && what == "structure" ? 1 : 0);
  if (k > available)
    v->fail("at most " + std::to_string(available) + " (" + what + " has " +
            std::to_string(available) + " DOFs available for modes)");
  return k;
}

void readStructureModes(const JsonValue& st, ModelSpec& spec) {
  const int available = spec.structure.numDofs();
  const auto v = st.find("modes");
  if (!v || !v->json().is_object()) {
    spec.structure_modes = readModes(st, "modes", 10, available, "structure");
    return;
  }
  v->requireKeys({"count", "kind"});
  spec.structure_modes = v->at("count", "an integer >= 1").integerAtLeast(1);
  if (spec.structure_modes > available)
    v->at("count").fail("at most " + std::to_string(available) + " (structure has " + std::to_string(available) +
                        " DOFs available for modes)");
  const JsonValue k = v->at("kind", "\"axial\", \"transverse\", \"lateral\", \"torsion\" or a list of them");
  std::vector<JsonValue> names = k.json().is_array() ? k.array(1) : std::vector<JsonValue>{k};
  for (const JsonValue& n : names) {
    ModeKind kind;
    parseModeKind(n.choice({"axial", "transverse", "lateral", "torsion"}), kind);
    spec.structure_mode_kinds.push_back(kind);
  }
}

std::vector<double> readAxleLoadMasses(const JsonValue& v, int count, double g) {
  const nlohmann::json& j = v.json();
  const std::string expected = R"({"kN": [loads...]} or {"N": [loads...]}, one load per wheel)";
  if (!j.is_object() || j.size() != 1) v.fail(expected);
  const std::string unit = j.begin().key();
  if (unit != "kN" && unit != "N") v.fail("the unit \"kN\" or \"N\" as the key: " + expected);
  if (!(g > 0)) v.failMessage("axle loads need loads.gravity (the wheel masses are load / |g|)");
  const JsonValue lv = v.at(unit);
  const std::vector<JsonValue> items = lv.array(1);
  if (static_cast<int>(items.size()) != count) lv.fail(std::to_string(count) + " loads (one per offset)");
  std::vector<double> masses;
  for (const JsonValue& f : items) masses.push_back(f.positive() * (unit == "kN" ? 1e3 : 1.0) / g);
  return masses;
}

double readSpeed(const JsonValue& v) {
  const nlohmann::json& j = v.json();
  if (!j.is_object()) return v.number();
  const std::string expected = R"(a speed: a number [m/s], {"m/s": v} or {"km/h": v})";
  if (j.size() != 1) v.fail(expected);
  const std::string unit = j.begin().key();
  if (unit == "m/s") return v.at(unit).number();
  if (unit == "km/h") return v.at(unit).number() * 1000.0 / 3600.0;
  v.fail("the unit \"m/s\" or \"km/h\" as the key: " + expected);
}

/// First flexible frequency of the structure [rad/s].
double firstFlexibleOmega(const FeModel& m, const JsonValue& where) {
  const int n = m.numDofs();
  const RigidBodyModes rb = rigidBodyModes(m);
  const int k = std::min(n, rb.count() + 2);  // the rigid ones, then the first flexible one
  Modes modes;
  try {
    modes = lowestModes(m.K, m.M, k, rb.basis, &m);
  } catch (const std::exception& e) {
    where.failMessage(std::string("cannot compute the structure's first frequency: ") + e.what());
  }
  if (modes.firstFlexible() >= modes.lambda.size())
    where.failMessage("the structure has no flexible mode among its lowest " + std::to_string(k));
  return std::sqrt(std::max(0.0, modes.lambda(modes.firstFlexible())));
}

}  // namespace flextrack::detail
