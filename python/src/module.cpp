// flextrack._core: the compiled part of the Python module flextrack (docs/python.md).
// Scene (a scene and its JSON text), ReducedModel (its modes, frequencies, nondimensional
// parameters, run), write_matrix_market. Pickling: a scene as its text and path; a model as
// its scene and its structure modes, rebuilt on unpickling without the structure's eigen-solve
// (the modes checked against the re-read structure: checkModes; docs/python.md).

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>

#include "flextrack/io/matrix_market.hpp"
#include "flextrack/reduction/mode_kinds.hpp"
#include "flextrack/report/run_report.hpp"
#include "py_types.hpp"

namespace py = pybind11;
using namespace flextrack;
using namespace flextrack::python;

namespace {

constexpr int kPickleVersion = 1;

py::dict scalesDict(const SceneScales& s) {
  py::dict d;
  d["l [m]"] = s.length;
  d["rho_l [kg]"] = s.structure_mass;
  d["rho_l_source"] = s.structure_mass_source;
  d["v [m/s]"] = s.speed;
  d["m [kg]"] = s.vehicle_mass;
  d["b [m]"] = s.wheel_spacing;
  d["nondimensional"] = s.nondimensional;
  d["alpha"] = s.alpha;
  d["mu"] = s.mu;
  d["gamma"] = s.gamma;
  return d;
}

void checkPickleVersion(const py::tuple& t, std::size_t size, const char* what) {
  if (t.size() != size || t[0].cast<int>() != kPickleVersion)
    throw std::runtime_error(std::string("flextrack: cannot unpickle a ") + what +
                             " of another format (expected version " + std::to_string(kPickleVersion) + ")");
}

void bindScene(py::module_& m) {
  py::class_<PyScene>(m, "Scene",
                      "A scene read with the CLI's reader (flextrack.load_scene, flextrack.scene). Pickles "
                      "as its JSON text and path.")
      .def_static("from_text", &parseText, py::arg("text"), py::arg("path") = "<text>",
                  "Parse a scene from JSON text; `path` names it in messages and is the base of "
                  "relative file paths in it.")
      .def_static("load", &loadFile, py::arg("path"), "Read a scene file.")
      .def_readonly("text", &PyScene::text, "The scene's JSON text.")
      .def_readonly("path", &PyScene::path)
      .def_property_readonly("structure_type", [](const PyScene& s) { return s.scene->structure_type; })
      .def_property_readonly("vehicle_type", [](const PyScene& s) { return s.scene->vehicle_type; })
      .def_property_readonly("t_start", [](const PyScene& s) { return s.scene->run.t_start; })
      .def_property_readonly("t_end", [](const PyScene& s) { return s.scene->run.t_end; })
      .def_property_readonly("notes", [](const PyScene& s) { return s.scene->notes; },
                             "Plausibility warnings of the scene (also in a run's summary notes).")
      .def_property_readonly("scales", [](const PyScene& s) { return scalesDict(s.scene->scales); },
                             "Reference scales as the scene gives them (omega_1 and alpha need the model: "
                             "ReducedModel.nondimensional).")
      .def("with_run_changes", &withRunChanges, py::arg("patch_json"),
           "The scene with a JSON merge patch of run keys applied (ReducedModel.run's `changes`).")
      .def("__repr__", [](const PyScene& s) {
        return "<flextrack.Scene " + s.path + ": " + s.scene->structure_type + ", " + s.scene->vehicle_type + ">";
      })
      .def(py::pickle([](const PyScene& s) { return py::make_tuple(kPickleVersion, s.text, s.path); },
                      [](const py::tuple& t) {
                        checkPickleVersion(t, 3, "Scene");
                        return parseText(t[1].cast<std::string>(), t[2].cast<std::string>());
                      }));
}

void bindModel(py::module_& m) {
  py::class_<PyModel>(m, "ReducedModel",
                      "The reduced model of a scene (paper Eqs. 38-62): structure modes, vehicle "
                      "reduction, constant blocks. Built once; run() integrates a run on it with the "
                      "GIL released.")
      .def(py::init(&buildModel), py::arg("scene"))
      .def_readonly("scene", &PyModel::scene)
      .def_property_readonly("m1", [](const PyModel& p) { return p.model->m1(); }, "structure modes kept")
      .def_property_readonly("m2", [](const PyModel& p) { return p.model->m2(); }, "vehicle modes kept")
      .def_property_readonly("nc", [](const PyModel& p) { return p.model->nc(); }, "contact DOFs")
      .def_property_readonly("dim", [](const PyModel& p) { return p.model->dim(); })
      .def_property_readonly("rigid_modes", [](const PyModel& p) { return p.model->structureModes().rigid; })
      .def_property_readonly(
          "eigenvalues", [](const PyModel& p) { return Eigen::VectorXd(p.model->structureModes().lambda); },
          "structure eigenvalues omega^2 [rad^2/s^2], ascending")
      .def_property_readonly(
          "frequencies", [](const PyModel& p) { return Eigen::VectorXd(p.model->structureModes().omega()); },
          "structure circular frequencies omega [rad/s]")
      .def_property_readonly(
          "modes", [](const PyModel& p) { return Eigen::MatrixXd(p.model->structureModes().phi); },
          "structure mode shapes phi (DOFs x m1), M-normalised: phi^T M phi = I")
      .def_property_readonly("mode_kinds",
                             [](const PyModel& p) {
                               std::vector<std::string> out;
                               for (ModeKind k : p.model->structureModeKinds()) out.push_back(modeKindName(k));
                               return out;
                             })
      .def_property_readonly("vehicle_frequencies",
                             [](const PyModel& p) {
                               return Eigen::VectorXd(
                                   p.model->vehicleReduction().lambda2.cwiseMax(0.0).cwiseSqrt());
                             },
                             "fixed-interface vehicle frequencies [rad/s] (wheels held)")
      .def_property_readonly("omega1", [](const PyModel& p) { return firstKeptFlexibleOmega(*p.model); },
                             "first flexible structure frequency [rad/s]")
      .def_property_readonly("nondimensional",
                             [](const PyModel& p) {
                               py::dict d;
                               for (const auto& [k, v] : sceneNumbers(*p.scene.scene, *p.model)) d[py::str(k)] = v;
                               return d;
                             },
                             "the summary's scene_info numbers: l, rho_l, omega_1, v, m, b, mu, gamma, "
                             "alpha (pi v / (omega_1 l)), m1, m2, rigid_modes")
      .def_property_readonly("build_seconds", [](const PyModel& p) { return p.model->buildSeconds(); })
      .def("_run", &runModel, py::arg("run_scene"), py::arg("check") = true, py::arg("dataframe") = false)
      .def("__repr__",
           [](const PyModel& p) {
             return "<flextrack.ReducedModel " + p.scene.path + ": m1 = " + std::to_string(p.model->m1()) +
                    ", m2 = " + std::to_string(p.model->m2()) + ", omega_1 = " +
                    std::to_string(firstKeptFlexibleOmega(*p.model)) + " rad/s>";
           })
      .def(py::pickle(
          [](const PyModel& p) {
            const Modes& m = p.model->structureModes();
            return py::make_tuple(kPickleVersion, p.scene.text, p.scene.path, Eigen::VectorXd(m.lambda),
                                  Eigen::MatrixXd(m.phi), m.rigid, m.zero_energy, m.rigid_source);
          },
          [](const py::tuple& t) {
            checkPickleVersion(t, 8, "ReducedModel");
            Modes m;
            m.lambda = t[3].cast<Eigen::VectorXd>();
            m.phi = t[4].cast<Eigen::MatrixXd>();
            m.rigid = t[5].cast<int>();
            m.zero_energy = t[6].cast<int>();
            m.rigid_source = t[7].cast<std::string>();
            return buildModelWithModes(parseText(t[1].cast<std::string>(), t[2].cast<std::string>()), std::move(m));
          }));
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "flextrack's compiled part; use the package flextrack (docs/python.md)";
  registerExceptions(m);
  bindScene(m);
  bindModel(m);
  bindSweep(m);
  m.def(
      "write_matrix_market",
      [](const std::string& path, const Eigen::SparseMatrix<double>& a) { writeMatrixMarket(path, a); },
      py::arg("path"), py::arg("matrix"),
      "Write a matrix (scipy.sparse or dense numpy) as Matrix Market coordinate real general with "
      "17 significant digits (exact round trip).");
}
