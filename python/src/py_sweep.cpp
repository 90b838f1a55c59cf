// flextrack._core._sweep: a study run on this machine by the library's runSweep, the same
// function `flextrack sweep` calls (study_sweep.hpp), with the GIL released while the cases run
// on the thread pool. The Python side (flextrack.sweep in __init__.py) reads the table back as
// numpy arrays.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <thread>

#include "flextrack/study/study.hpp"
#include "flextrack/study/study_sweep.hpp"
#include "py_types.hpp"

namespace flextrack::python {

namespace {

/// Run the study file `path`, or the study given as JSON `text` (then `path` names it and is
/// the base of its relative paths).
py::dict sweepStudy(const std::optional<std::string>& text, const std::string& path, const std::string& out, int jobs, bool resume,
                   bool plots, bool progress) {
  SweepRun run;
  std::size_t cases = 0, groups = 0, structures = 0;
  {
    py::gil_scoped_release release;
    const Study study = text ? parseStudy(*text, path) : loadStudy(path);
    const int threads = jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const SweepPlan plan = planSweep(study, threads);
    cases = caseCount(study);
    groups = plan.groups.size();
    structures = plan.structures;
    SweepOptions o;
    o.out = out;
    o.jobs = threads;
    o.resume = resume;
    o.plots = plots;
    o.progress = progress;
    run = runSweep(plan, o);
  }
  py::dict d;
  d["cases"] = cases;
  d["ran"] = run.todo.size();
  d["failed"] = run.failed;
  d["threads"] = run.threads;
  d["reduced_models"] = groups;
  d["structures"] = structures;
  d["models_built"] = run.models_built;
  d["structure_solves"] = run.structure_solves;
  d["missing"] = run.table.missing;
  d["table"] = run.table.table;
  d["plots"] = run.table.plots;
  d["notes"] = run.table.notes;
  return d;
}

}  // namespace

void bindSweep(py::module_& m) {
  m.def("_sweep", &sweepStudy, py::arg("text"), py::arg("path"), py::arg("out"), py::arg("jobs") = 0,
        py::arg("resume") = false, py::arg("plots") = true, py::arg("progress") = false,
        "Run a study (a file, or JSON text) into `out` as `flextrack sweep` does; returns what was done and "
        "the path of cases.csv (flextrack.sweep reads it).");
}

}  // namespace flextrack::python
