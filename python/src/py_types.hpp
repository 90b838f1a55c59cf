#pragma once
// Types of the Python module's compiled part (flextrack._core): a scene with its JSON text, a
// reduced model with the scene it was built from. Bindings in module.cpp.

#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"

namespace flextrack::python {

namespace py = pybind11;

/// A scene and the JSON text it was read from (its pickled form with the path).
struct PyScene {
  std::string text;  ///< the scene's JSON text, as read
  std::string path;  ///< names it in messages; base of relative file paths inside it
  std::shared_ptr<const Scene> scene;
};

/// Parse a scene from text (parseScene), the GIL released. @throws InputError as parseScene.
PyScene parseText(std::string text, std::string path);

/// Read a scene file (loadScene, the CLI's reader). @throws InputError as loadScene.
PyScene loadFile(const std::string& path);

/// The scene `base` with `patch_json` (a JSON merge patch, RFC 7386) applied: the keys of a
/// run (motion, integrator, time, output, initial, description, nondimensional.alpha) only.
/// @throws InputError naming base.path and the first other key that the patch changes.
PyScene withRunChanges(const PyScene& base, const std::string& patch_json);

/// A reduced model built from a scene.
struct PyModel {
  PyScene scene;
  std::shared_ptr<const ReducedModel> model;
};

/// Build the model of a scene (the eigen-solves), the GIL released.
PyModel buildModel(const PyScene& scene);

/// Rebuild a model with its structure modes given (unpickling): no eigen-solve of the
/// structure; the modes are checked (checkModes). The GIL released.
PyModel buildModelWithModes(const PyScene& scene, Modes structure_modes);

/// Run `run` (a scene whose model part is that of `model`) and return
/// {"history": {column: numpy array}, "summary": dict} (history a pandas.DataFrame when
/// `dataframe`). A failed run raises flextrack.RunFailed (its `result` attribute holds the
/// partial history and summary) unless `check` is false.
py::dict runModel(const PyModel& model, const PyScene& run, bool check, bool dataframe);

/// Bind _sweep (py_sweep.cpp): a study run by the library's runSweep.
void bindSweep(py::module_& m);

/// Register the exception types and their translators (InputError, RunFailed).
void registerExceptions(py::module_& m);

}  // namespace flextrack::python
