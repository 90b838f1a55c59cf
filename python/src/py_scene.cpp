// Scenes for the Python module (py_types.hpp): the CLI's reader, the run keys that a model's
// run may change.

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>
#include <utility>

#include "flextrack/common/errors.hpp"
#include "py_types.hpp"

namespace flextrack::python {

namespace {

using json = nlohmann::ordered_json;

/// Top-level keys of a scene that define only the run, not the reduced model.
const char* const kRunKeys[] = {"motion", "integrator", "time", "output", "initial", "description"};

/// The scene document without the run keys (and nondimensional.alpha, which sets the speed).
json modelPart(json doc) {
  for (const char* k : kRunKeys) doc.erase(k);
  if (doc.contains("nondimensional") && doc["nondimensional"].is_object()) doc["nondimensional"].erase("alpha");
  return doc;
}

}  // namespace

PyScene parseText(std::string text, std::string path) {
  PyScene out;
  {
    py::gil_scoped_release release;  // a nondimensional scene solves for omega_1
    out.scene = std::make_shared<const Scene>(parseScene(text, path));
  }
  out.text = std::move(text);
  out.path = std::move(path);
  return out;
}

PyScene loadFile(const std::string& path) {
  PyScene out;
  {
    py::gil_scoped_release release;
    out.scene = std::make_shared<const Scene>(loadScene(path));  // the CLI's reader and errors
    std::ifstream in(path, std::ios::binary);
    std::ostringstream os;
    os << in.rdbuf();
    if (!in || in.bad()) throw InputError(path, "", "cannot read the scene file");
    out.text = os.str();
  }
  out.path = path;
  return out;
}

PyScene withRunChanges(const PyScene& base, const std::string& patch_json) {
  json doc, patch;
  try {
    doc = json::parse(base.text);
    patch = json::parse(patch_json);
  } catch (const json::exception& e) {
    throw InputError(base.path, "", std::string("cannot apply the run changes: ") + e.what());
  }
  if (!patch.is_object()) throw InputError(base.path, "", "the run changes must be a dict of scene keys");
  json changed = doc;
  changed.merge_patch(patch);
  const json before = modelPart(doc), after = modelPart(changed);
  if (before != after) {
    std::string key;
    for (auto it = after.begin(); it != after.end() && key.empty(); ++it)
      if (!before.contains(it.key()) || before[it.key()] != it.value()) key = it.key();
    for (auto it = before.begin(); it != before.end() && key.empty(); ++it)
      if (!after.contains(it.key())) key = it.key();
    throw InputError(base.path, key,
                     "a run may change only motion, integrator, time, output, initial and "
                     "nondimensional.alpha; this changes the reduced model: build a new ReducedModel "
                     "from the changed scene");
  }
  return parseText(changed.dump(2), base.path);
}

}  // namespace flextrack::python
