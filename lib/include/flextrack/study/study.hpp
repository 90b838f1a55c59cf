#pragma once
/// @file
/// Studies (docs/studies.md): a base scene and axes of values for scene keys, combined as a
/// grid or zipped, one case per combination. A case's scene is the base scene's JSON with each
/// axis key (a dotted JSON path, "nondimensional.alpha", "vehicle.masses.0") set to the case's
/// value, read by the same scene reader as `flextrack run` (parseScene), so a case is exactly
/// the scene a user would write by hand.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "flextrack/scene/scene.hpp"

namespace flextrack {

/// One swept key.
struct StudyAxis {
  std::string key;                  ///< dotted JSON path into the scene, as written in the study
  std::string where;                ///< "axes[1]": where the axis is in the study file
  /// The values, each as compact JSON text ("0.25", "[20000,20000]", "\"rk45\""). Range values
  /// are rounded to 15 significant digits, so that 0.05 + 2 x 0.05 is written 0.15.
  std::vector<std::string> values;
  bool numeric = true;              ///< every value is a number (the axis can be plotted)
  /// "merge": true: each value is an object applied to the object at `key` as a JSON merge
  /// patch (RFC 7386: its keys are set, a null removes a key, the others are kept), so one
  /// axis can change several keys together ({"mu": 0, "load_mu": 0.1}, {"mu": 0.5,
  /// "load_mu": null}).
  bool merge = false;
  /// "unit": "km/h" (or "m/s"): the values are numbers in that unit, set in the scene as
  /// {"km/h": value} (a speed key, docs/scene-format.md); the cases.csv column and the plots'
  /// axis are "KEY [km/h]". Empty: values set as they are, the column is KEY.
  std::string unit;
};

/// The cases.csv column of an axis: its key, with " [unit]" when it has a unit.
std::string axisColumn(const StudyAxis& axis);

/// A horizontal line drawn on the plots of one table column.
struct StudyPlot {
  std::string column;       ///< a cases.csv column ("deck [m/s^2] max")
  bool has_limit = false;
  double limit = 0;         ///< the limit line's value
  std::string limit_label;  ///< its legend ("EN 1990 A2.4.4.2.1: 3.5 m/s^2")
};

/// A study read from a file.
struct Study {
  std::string path;          ///< the study file
  /// Path the case scenes are named by and relative scene paths resolve against: the scene
  /// file when "scene" names one, else the study file.
  std::string scene_path;
  std::string scene_text;    ///< the base scene's JSON text
  std::vector<StudyAxis> axes;
  bool zip = false;          ///< "combine": "zip" (case i takes value i of every axis), else grid
  bool keep_histories = false;
  std::vector<StudyPlot> plots;  ///< extra plots and limit lines ("plots" of the study)
  /// The study as one canonical JSON text (base scene inlined): written to DIR/study.json and
  /// compared on --resume and --merge so that cases of another study are never mixed in.
  std::string canonical;
  /// The structures the cases have read (parseStudy makes one; copies of the study share it;
  /// nullptr: every case reads its structure): a sweep reads and checks each structure once.
  std::shared_ptr<StructureCache> structures;
};

/// Read and check a study file (not its cases: validateStudy).
/// @throws InputError naming the study file, the JSON path and the value.
Study loadStudy(const std::string& path);

/// Parse a study from text; `path` names it and is the base of a relative "scene" path.
/// @throws as loadStudy.
Study parseStudy(const std::string& text, const std::string& path);

/// Whether two canonical study texts (Study::canonical) run the same cases: the same base scene,
/// axes, combination and kept histories. The plots are not part of it: they are drawn from the
/// finished table, so a corrected plot column resumes the sweep instead of starting it again.
bool sameCases(const std::string& canonical_a, const std::string& canonical_b);

/// Number of cases: the product of the axis lengths (grid) or their common length (zip).
std::size_t caseCount(const Study& study);

/// The value index on each axis of case `index` (grid: the last axis varies fastest).
std::vector<std::size_t> caseValueIndices(const Study& study, std::size_t index);

/// "case 12 (nondimensional.alpha = 0.25, nondimensional.mu = 0.5)": for messages.
std::string caseLabel(const Study& study, std::size_t index);

/// The scene JSON text of case `index`: the base scene with every axis key set.
/// @throws InputError naming the study file, the axis, its key and value when the key path
///   does not fit the scene (an index past an array's end, a key below a number).
std::string caseSceneText(const Study& study, std::size_t index);

/// Parse case `index` with parseScene.
/// @throws InputError naming the study file, the case, each axis value and the scene error.
Scene caseScene(const Study& study, std::size_t index);

}  // namespace flextrack
