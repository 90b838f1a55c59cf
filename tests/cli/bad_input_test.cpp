// Bad input, end to end: every case of the table below is run through the library
// (loadScene -> ReducedModel -> simulate -> writeHistoryCsv/writeSummaryJson) and through the
// `flextrack run` command line (path from the FLEXTRACK_CLI environment variable, set by
// tests/cmake/bad_input.cmake). Each case checks
//   - the exit status of the CLI (2 bad input, 1 run failed),
//   - that the message (library exception text, CLI stderr) names the offending file and holds
//     every expected fragment (JSON path or matrix entry, the value found, what was expected),
//   - that no output file that looks complete is left: no history.csv, no summary.json saying
//     "complete": true, no *.tmp file; a failed run (exit 1) leaves history.incomplete.csv.
//
// A case is a base scene (below) with edits, or a raw text, or a file in tests/bad_inputs/.
// An edit replaces the value at a JSON pointer by a raw text (which may be invalid JSON such as
// NaN, to reach the parser), adds the key if it is absent, or deletes it ("DELETE"). "@DATA@"
// in any text is replaced by the absolute path of tests/bad_inputs.

#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "flextrack/common/errors.hpp"
#include "flextrack/report/output.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kData = std::string(FLEXTRACK_SOURCE_DIR) + "/tests/bad_inputs";

// ---- base scenes (each runs cleanly: see the test "bases_run") -----------------------------

/// A 10 m simply supported steel beam crossed by a 100 kg point mass at 10 m/s for 0.5 s.
const char* kBeam = R"({
  "structure": {"type": "beam", "length": 10.0, "elements": 10, "E": 2.0e11, "A": 0.01,
                "I": 1.0e-4, "rho": 7800.0, "modes": 6, "damping": {"modal_ratio": 0.01}},
  "vehicle": {"type": "point_mass", "mass": 100.0},
  "rails": [{"along": "beam"}],
  "motion": {"type": "constant_speed", "speed": 10.0},
  "loads": {"gravity": [0.0, -9.81]},
  "initial": {"type": "rest"},
  "integrator": {"type": "generalized_alpha", "dt": 1e-3},
  "time": {"start": 0.0, "end": 0.5},
  "output": {"samples": 10, "probes": [{"label": "mid", "rail": 0, "fraction": 0.5}]}
})";

/// The same beam (4 elements, pinned-pinned) read from Matrix Market files
/// (tests/bad_inputs/beam4_{M,K}.mtx, beam4_mesh.json, written by writeFeModel), crossed by
/// a two-wheel sprung vehicle read from Matrix Market files too (vehicle2_*: wheels at nodes 0,
/// 1, a body at node 2 on two springs, Uy only is not enough for contact in 2D, so every node
/// has Ux, Uy; the body is restrained by the springs in both directions).
const char* kMatrixMarket = R"({
  "structure": {"type": "matrix_market", "mass": "@DATA@/beam4_M.mtx",
                "stiffness": "@DATA@/beam4_K.mtx", "mesh": "@DATA@/beam4_mesh.json", "modes": 4},
  "vehicle": {"type": "matrix_market", "mass": "@DATA@/vehicle2_M.mtx",
              "stiffness": "@DATA@/vehicle2_K.mtx", "mesh": "@DATA@/vehicle2_mesh.json",
              "wheels": [{"node": 0}, {"node": 1}], "modes": 1},
  "rails": [{"elements": [0, 1, 2, 3]}],
  "motion": {"type": "constant_speed", "speed": 10.0},
  "loads": {"gravity": [0.0, -9.81]},
  "integrator": {"type": "generalized_alpha", "dt": 1e-3},
  "time": {"end": 0.5},
  "output": {"samples": 10, "probes": [{"label": "mid", "rail": 0, "fraction": 0.5}]}
})";

/// A planar truss (4 bays, bar web) with the rail on the bottom chord.
const char* kTruss = R"({
  "structure": {"type": "planar_truss", "bays": 4, "bay_length": 2.0, "depth": 1.0,
                "chord": {"E": 2.0e11, "A": 0.01, "I": 1.0e-5, "rho": 7800.0},
                "web": {"E": 2.0e11, "A": 0.005, "rho": 7800.0},
                "supports": [{"node": 0, "fix": ["Ux", "Uy"]}, {"node": 4, "fix": ["Uy"]}],
                "modes": 6},
  "vehicle": {"type": "point_mass", "mass": 100.0},
  "rails": [{"chord": "bottom"}],
  "motion": {"type": "constant_speed", "speed": 10.0},
  "loads": {"gravity": [0.0, -9.81]},
  "integrator": {"dt": 1e-3},
  "time": {"end": 0.5}
})";

struct Edit {
  std::string pointer;  ///< JSON pointer into the base
  std::string value;    ///< raw replacement text, or "DELETE"
};

struct BadInput {
  std::string id;                      ///< case name; the scene is written to ID.json
  const char* base;                    ///< kBeam, kMatrixMarket, kTruss, or nullptr (raw)
  std::vector<Edit> edits;             ///< applied to the base
  std::string raw;                     ///< the whole scene text when base is nullptr
  int exit_code;                       ///< CLI exit status
  std::vector<std::string> fragments;  ///< all must appear in the message
  std::string file = "";               ///< the file the message must name (default ID.json)
  std::string cli_out = "";            ///< --out DIR (default the case's out/ directory)
  /// The library message names the file too. false for checks made after the scene is read
  /// (ReducedModel, simulate): they name the JSON path, and the CLI adds the scene file.
  bool library_names_file = true;
};

// ---- THE TABLE --------------------------------------------------------------------------
// Fragments: the JSON path (or matrix file and entry/line), the value found, what was expected.
const std::vector<BadInput> kCases = {
    // -- malformed JSON: line and column
    {"malformed_double_comma", nullptr, {}, "{\n  \"structure\": {\n    \"type\": \"beam\",,\n  }\n}\n", 2,
     {"line 3, column 20", "malformed JSON"}},
    {"malformed_truncated", nullptr, {}, "{\n  \"structure\": {\"type\": \"beam\",\n   \"length\": 10", 2,
     {"line 3, column 16", "malformed JSON", "unexpected end of input"}},
    {"malformed_nan_literal", kBeam, {{"/structure/E", "NaN"}}, "", 2, {"line 36, column 10", "malformed JSON", "invalid literal", "\"E\": N"}},
    {"not_an_object", nullptr, {}, "[1, 2, 3]", 2, {"found [1,2,3]", "expected a JSON object at the top level"}},
    {"duplicate_key", nullptr, {}, R"({"structure": {"type": "beam", "type": "beam"}})", 2,
     {"structure.type", "duplicate key \"type\" (only one may be given)"}},
    // -- unknown keys, with the nearest valid key
    {"unknown_key_top", kBeam, {{"/integrater", "{}"}}, "", 2,
     {"json:integrater", "unknown key \"integrater\"", "did you mean \"integrator\"?"}},
    {"unknown_key_nested", kBeam, {{"/structure/length", "DELETE"}, {"/structure/lenght", "10.0"}}, "", 2,
     {"structure.lenght", "unknown key \"lenght\"", "did you mean \"length\"?"}},
    {"unknown_type_value", kBeam, {{"/structure/type", "\"bean\""}}, "", 2,
     {"structure.type", "\"bean\"", "did you mean \"beam\""}},
    {"unknown_type_value_near_modal", kBeam, {{"/structure/type", "\"modall\""}}, "", 2,
     {"structure.type", "\"modall\"", "\"ansys_hbmat\", \"modal\"", "did you mean \"modal\""}},
    // "matrix" damping on a body without a damping matrix: the advice names a key that body has.
    {"damping_matrix_on_a_beam", kBeam, {{"/structure/damping", R"({"matrix": true})"}}, "", 2,
     {"structure.damping.matrix", "a structure of type \"beam\" has no damping matrix",
      "give \"modal_ratio\", \"modal_ratios\" or \"rayleigh\""}},
    {"damping_matrix_on_a_truss", kTruss, {{"/structure/damping", R"({"matrix": true})"}}, "", 2,
     {"structure.damping.matrix", "a structure of type \"planar_truss\" has no damping matrix"}},
    {"damping_matrix_on_a_point_mass", kBeam, {{"/vehicle/damping", R"({"matrix": true})"}}, "", 2,
     {"vehicle.damping.matrix", "a vehicle of type \"point_mass\" has no damping matrix"}},
    {"damping_matrix_not_given_mm", kMatrixMarket, {{"/structure/damping", R"({"matrix": true})"}}, "", 2,
     {"structure.damping.matrix", "the structure has no damping matrix: give structure.damping_matrix"}},
    {"unknown_integrator", kBeam, {{"/integrator/type", "\"generalised_alpha\""}}, "", 2,
     {"integrator.type", "\"generalised_alpha\"", "generalized_alpha"}},
    // -- missing or wrongly typed fields
    {"missing_structure", kBeam, {{"/structure", "DELETE"}}, "", 2, {"structure: missing required key (expected an object)"}},
    {"missing_length", kBeam, {{"/structure/length", "DELETE"}}, "", 2, {"structure.length: missing required key (expected beam length > 0 [m])"}},
    {"missing_time_end", kBeam, {{"/time/end", "DELETE"}}, "", 2, {"time.end: missing required key"}},
    {"length_is_string", kBeam, {{"/structure/length", "\"10\""}}, "", 2,
     {"structure.length", "found \"10\"", "expected a number"}},
    {"elements_fraction", kBeam, {{"/structure/elements", "2.5"}}, "", 2,
     {"structure.elements", "found 2.5", "expected an integer"}},
    {"gravity_not_array", kBeam, {{"/loads/gravity", "9.81"}}, "", 2, {"loads.gravity", "found 9.81", "expected an array [x, y] or [x, y, z]"}},
    // -- zero or negative lengths, masses, stiffnesses, steps
    {"length_negative", kBeam, {{"/structure/length", "-10"}}, "", 2,
     {"structure.length", "found -10", "expected a number > 0"}},
    {"length_zero", kBeam, {{"/structure/length", "0"}}, "", 2, {"structure.length", "found 0", "> 0"}},
    {"elements_zero", kBeam, {{"/structure/elements", "0"}}, "", 2, {"structure.elements", "found 0", ">= 1"}},
    {"E_zero", kBeam, {{"/structure/E", "0"}}, "", 2, {"structure.E", "found 0", "> 0"}},
    {"I_negative", kBeam, {{"/structure/I", "-1e-4"}}, "", 2, {"structure.I", "found -0.0001", "> 0"}},
    {"rho_negative", kBeam, {{"/structure/rho", "-7800"}}, "", 2, {"structure.rho", "found -7800", "> 0"}},
    {"vehicle_mass_zero", kBeam, {{"/vehicle/mass", "0"}}, "", 2, {"vehicle.mass", "found 0", "> 0"}},
    {"vehicle_mass_negative", kBeam, {{"/vehicle/mass", "-100"}}, "", 2, {"vehicle.mass", "found -100", "> 0"}},
    {"dt_zero", kBeam, {{"/integrator/dt", "0"}}, "", 2, {"integrator.dt", "found 0", "> 0"}},
    {"dt_negative", kBeam, {{"/integrator/dt", "-1e-3"}}, "", 2, {"integrator.dt", "found -0.001", "> 0"}},
    {"dt_longer_than_span", kBeam, {{"/integrator/dt", "2"}}, "", 2, {"integrator.dt", "found 2", "time span 0.5 s"}},
    {"samples_zero", kBeam, {{"/output/samples", "0"}}, "", 2, {"output.samples", "found 0", ">= 1"}},
    {"damping_ratio_above_1", kBeam, {{"/structure/damping/modal_ratio", "1.5"}}, "", 2,
     {"structure.damping.modal_ratio", "found 1.5", "expected a number in [0, 1)"}},
    {"rho_inf_above_1", kBeam, {{"/integrator/rho_inf", "1.5"}}, "", 2, {"integrator.rho_inf", "found 1.5", "expected a number in [0, 1]"}},
    {"stages_too_many", kBeam, {{"/integrator/type", "\"gauss\""}, {"/integrator/stages", "6"}}, "", 2,
     {"integrator.stages", "found 6", "1..5"}},
    {"stages_without_collocation", kBeam, {{"/integrator/stages", "3"}}, "", 2,
     {"integrator.stages", "only used with", "gauss", "radau"}},
    // A parameter of another method than the chosen one is refused, naming the methods that read it.
    {"rtol_on_generalized_alpha", kBeam, {{"/integrator/rtol", "1e-3"}}, "", 2,
     {"integrator.rtol", "\"rtol\" is only used with \"type\": \"rk45\", \"rk8pd\" or \"bdf\"",
      "\"type\": \"generalized_alpha\" does not read it", "\"rho_inf\""}},
    {"max_steps_on_generalized_alpha", kBeam, {{"/integrator/max_steps", "5"}}, "", 2,
     {"integrator.max_steps", "\"max_steps\" is only used with", "\"generalized_alpha\" does not read it"}},
    {"atol_on_newmark", kBeam, {{"/integrator/type", "\"newmark\""}, {"/integrator/atol", "1e-9"}}, "", 2,
     {"integrator.atol", "\"atol\" is only used with", "\"newmark\" does not read it", "\"beta\""}},
    {"beta_on_generalized_alpha", kBeam, {{"/integrator/beta", "0.25"}}, "", 2,
     {"integrator.beta", "\"beta\" is only used with \"type\": \"newmark\";"}},
    {"gamma_on_generalized_alpha", kBeam, {{"/integrator/gamma", "0.5"}}, "", 2,
     {"integrator.gamma", "\"gamma\" is only used with \"type\": \"newmark\";"}},
    {"rho_inf_on_newmark", kBeam, {{"/integrator/type", "\"newmark\""}, {"/integrator/rho_inf", "0.9"}}, "", 2,
     {"integrator.rho_inf", "\"rho_inf\" is only used with \"type\": \"generalized_alpha\";", "\"newmark\" does not read it"}},
    {"rho_inf_on_rk45", kBeam, {{"/integrator/type", "\"rk45\""}, {"/integrator/rho_inf", "0.9"}}, "", 2,
     {"integrator.rho_inf", "\"rk45\" does not read it", "\"rtol\""}},
    {"stages_on_bdf", kBeam, {{"/integrator/type", "\"bdf\""}, {"/integrator/stages", "2"}}, "", 2,
     {"integrator.stages", "\"stages\" is only used with \"type\": \"gauss\" or \"radau\"", "\"bdf\" does not read it"}},
    // -- time span
    {"end_before_start", kBeam, {{"/time/start", "1.0"}, {"/time/end", "0.5"}}, "", 2,
     {"time.end", "found 0.5", "an end time > time.start = 1 s"}},
    {"end_equal_start", kBeam, {{"/time/start", "0.5"}}, "", 2, {"time.end", "found 0.5", "> time.start = 0.5 s"}},
    // -- modes
    {"more_modes_than_dofs", kBeam, {{"/structure/modes", "1000"}}, "", 2,
     {"structure.modes", "found 1000", "at most 30 (structure has 30 DOFs"}},
    {"modes_kind_misspelt", kBeam, {{"/structure/modes", R"({"count": 4, "kind": "transversal"})"}}, "", 2,
     {"structure.modes.kind", "transversal", "did you mean \"transverse\""}},
    {"modes_kind_not_in_a_planar_model", kBeam, {{"/structure/modes", R"({"count": 2, "kind": "lateral"})"}}, "", 2,
     {"structure.modes.kind", "found 0 lateral mode(s) among the lowest 30", "expected count = 2"}, "", "", false},
    {"modes_count_missing", kBeam, {{"/structure/modes", R"({"kind": "transverse"})"}}, "", 2,
     {"structure.modes.count", "missing"}},
    {"axle_loads_and_masses", kBeam,
     {{"/vehicle", R"({"type": "wheels", "masses": [50, 50], "axle_loads": {"kN": [1, 1]}, "offsets": [0, -1]})"}}, "", 2,
     {"vehicle", "masses", "axle_loads", "only one of them"}},
    {"axle_loads_unit_unknown", kBeam,
     {{"/vehicle", R"({"type": "wheels", "axle_loads": {"t": [1, 1]}, "offsets": [0, -1]})"}}, "", 2,
     {"vehicle.axle_loads", "\"t\"", "\"kN\" or \"N\""}},
    {"axle_loads_without_gravity", kBeam,
     {{"/vehicle", R"({"type": "wheels", "axle_loads": {"kN": [1, 1]}, "offsets": [0, -1]})"}, {"/loads", "DELETE"}},
     "", 2, {"vehicle.axle_loads", "loads.gravity"}},
    {"vehicle_more_modes_than_internal_dofs", kMatrixMarket, {{"/vehicle/modes", "3"}}, "", 2,
     {"vehicle.modes", "found 3", "at most 2 (vehicle (internal DOFs) has 2 DOFs"}},
    {"initial_mode_not_kept", kBeam, {{"/initial", R"({"type": "mode", "mode": 9, "amplitude": 0.01})"}}, "", 2,
     {"initial.mode", "found 9", "<= structure.modes = 6"}},
    // -- NaN / Inf anywhere (JSON has no NaN literal; 1e999 overflows a double: the parser stops
    //    there, and the message names the JSON path of the number)
    {"inf_modulus", kBeam, {{"/structure/E", "1e999"}}, "", 2,
     {"json:structure.E: found 1e999, expected a finite number (it overflows a double)"}},
    {"inf_speed", kBeam, {{"/motion/speed", "-1e999"}}, "", 2,
     {"json:motion.speed: found -1e999, expected a finite number (it overflows a double)"}},
    {"inf_gravity", kBeam, {{"/loads/gravity/1", "1e999"}}, "", 2,
     {"json:loads.gravity[1]: found 1e999, expected a finite number (it overflows a double)"}},
    {"inf_probe_fraction", kBeam, {{"/output/probes/0/fraction", "1e999"}}, "", 2,
     {"json:output.probes[0].fraction: found 1e999, expected a finite number (it overflows a double)"}},
    {"inf_after_an_object_in_a_list", kBeam,
     {{"/output/probes", R"([{"label": "mid", "rail": 0, "fraction": 0.5}, 1e999])"}}, "", 2,
     {"json:output.probes[1]: found 1e999, expected a finite number (it overflows a double)"}},
    // -- rails and wheels
    {"rail_not_connected", kBeam, {{"/rails/0", R"({"elements": [0, 1, 3, 4]})"}}, "", 2,
     {"rails[0].elements", "rail element 3 does not continue the chain at node 2"}},
    {"rail_not_in_order", kBeam, {{"/rails/0", R"({"elements": [0, 2, 1]})"}}, "", 2,
     {"rails[0].elements", "rail elements 0 and 2 do not share a node"}},
    {"rail_element_out_of_range", kBeam, {{"/rails/0", R"({"elements": [0, 1, 10]})"}}, "", 2,
     {"rails[0].elements[2]", "found 10", "[0, 10)"}},
    {"rail_on_bars", kTruss, {{"/rails/0", R"({"path": [0, 6]})"}}, "", 2,
     {"rails[0].path", "element 13 is a bar (axial only): rails must run on beam elements"}},
    {"wheel_on_no_rail", kBeam, {{"/vehicle/rail", "1"}}, "", 2, {"vehicle.rail", "found 1", "[0, 1)"}},
    {"wheel_not_on_rail_mm", kMatrixMarket, {{"/vehicle/mesh", "\"@DATA@/vehicle2_mesh_offrail.json\""}}, "", 2,
     {"vehicle", "wheel 1 (vehicle node 1) is not on rail 0"}},
    {"probe_off_rail", kBeam, {{"/output/probes/0/fraction", "1.5"}}, "", 2,
     {"output.probes[0].fraction", "found 1.5", "expected a number in [0, 1]"}},
    {"motion_leaves_all_track", kBeam, {{"/rails/0/exit", "0.5"}, {"/time/end", "2.0"}}, "", 2,
     {"rails[0].exit", "found 0.5", "expected at least 10 m"}},
    {"motion_never_exits", kBeam,
     {{"/motion", R"({"type": "trapezoidal", "distance": 5, "v_max": 10, "accel": 5, "decel": 5})"},
      {"/time/end", "\"exit\""}},
     "", 2, {"time.end", "the motion never takes wheel 0 off the structure (it must reach s = 10 m)"}},
    // A negative speed from s0 = 0 runs away from the structure: the message names the speed.
    {"negative_speed_never_on_structure", kBeam, {{"/motion/speed", "-10.0"}, {"/time/end", "\"exit\""}}, "", 2,
     {"motion.speed", "found -10", "runs backwards", "never reaches the structure"}},
    // Speed 0 with time.end "exit": the speed is the field to change, not time.end.
    {"zero_speed_never_exits", kBeam, {{"/motion/speed", "0.0"}, {"/time/end", "\"exit\""}}, "", 2,
     {"motion.speed", "found 0", "as time.end \"exit\" needs", "never takes wheel 0 off the structure"}},
    // A planar NASTRAN punch without structure.dim is read as 3D: [gx, gy] names structure.dim.
    {"dmig_without_dim", kBeam,
     {{"/structure", R"({"type": "nastran_dmig", "punch": "@DATA@/../fixtures/fe_codes/beam_g.pch",
                         "bulk": "@DATA@/../fixtures/fe_codes/beam.bdf", "modes": 4, "rho_l": 20000,
                         "supports": [{"node": 1001, "fix": ["Ux", "Uy"]}, {"node": 1011, "fix": ["Uy"]}]})"},
      {"/rails", R"([{"path": [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011]}])"}},
     "", 2, {"loads.gravity", "structure.dim is not given", "defaults to dim 3", "give \"dim\": 2"}},
    {"static_on_free_structure", kBeam, {{"/structure/ends", "\"free-free\""}, {"/initial/type", "\"static\""}}, "", 2,
     {"initial.type", "'static' needs a supported structure, found 3 rigid-body modes"}, "", "", false},
    // -- runs that cannot be trusted: exit 1, partial history kept under the incomplete name
    {"integrator_gives_up", kBeam,
     {{"/integrator", R"({"type": "rk45", "dt": 1e-4, "max_steps": 3})"}}, "", 1,
     {"rkf45 failed at t=", "after 3 steps (max_steps=3", "Likely cause", "(use the \"bdf\" integrator: \"type\": \"bdf\")"}, "integrator_gives_up.json", "", false},
    // -- Matrix Market and mesh files: each message names the matrix file and the entry or line
    {"mm_wrong_header", kMatrixMarket, {{"/structure/mass", "\"@DATA@/bad_header_M.mtx\""}}, "", 2,
     {"line 1", "field 'complex' is not supported, expected 'real', 'integer' or 'double'"}, "bad_header_M.mtx"},
    {"mm_size_mismatch", kMatrixMarket, {{"/structure/stiffness", "\"@DATA@/bad_size_K.mtx\""}}, "", 2,
     {"K is 13 x 13 but the mesh indexes 12 DOFs"}, "bad_size_K.mtx"},
    {"mm_index_out_of_range", kMatrixMarket, {{"/structure/stiffness", "\"@DATA@/bad_index_K.mtx\""}}, "", 2,
     {"line 4", "index (14, 1) is out of range, expected rows 1..12 and columns 1..12"}, "bad_index_K.mtx"},
    {"mm_entry_count", kMatrixMarket, {{"/structure/stiffness", "\"@DATA@/bad_count_K.mtx\""}}, "", 2,
     {"line 45", "the file ends after 42 entries, but 43 were announced at line 3"}, "bad_count_K.mtx"},
    {"mm_nan_entry", kMatrixMarket, {{"/structure/mass", "\"@DATA@/bad_nan_M.mtx\""}}, "", 2,
     {"line 4", "expected a finite real value, got 'nan'"}, "bad_nan_M.mtx"},
    {"mm_M_not_symmetric", kMatrixMarket, {{"/structure/mass", "\"@DATA@/nonsym_M.mtx\""}}, "", 2,
     {"entry (3, 1)", "M is not symmetric: A(3,1) = 22.6339", "but A(1,3) = 15.0892857", "expected |difference| <= 1e-10 max|A|"}, "nonsym_M.mtx"},
    {"mm_M_not_positive_definite", kMatrixMarket, {{"/structure/mass", "\"@DATA@/notpd_M.mtx\""}}, "", 2,
     {"M is not positive definite: its Cholesky factorisation", "non-positive pivot", "expected > 0"}, "notpd_M.mtx"},
    {"mm_K_indefinite", kMatrixMarket, {{"/structure/stiffness", "\"@DATA@/indefinite_K.mtx\""}}, "", 2,
     {"entry (1, 1)", "K is not positive semidefinite: diagonal entry -32000000, expected >= 0"}, "indefinite_K.mtx"},
    {"mm_mesh_missing_node", kMatrixMarket, {{"/structure/mesh", "\"@DATA@/beam4_mesh_missing_node.json\""}}, "", 2,
     {"dofs[11][0]", "node 9 does not exist, expected 0..4"}, "beam4_mesh_missing_node.json"},
    {"mm_file_missing", kMatrixMarket, {{"/structure/mass", "\"@DATA@/no_such_file.mtx\""}}, "", 2,
     {"structure.mass", "found \"", "no_such_file.mtx\", expected an existing file"}},
    // -- the unit-acceleration load file of a structure exported already constrained
    {"mm_gravity_load_missing", kMatrixMarket, {{"/structure/gravity_load", "\"@DATA@/no_such_load.mtx\""}}, "", 2,
     {"structure.gravity_load", "found \"", "no_such_load.mtx\", expected an existing file"}},
    {"mm_gravity_load_wrong_size", kMatrixMarket, {{"/structure/gravity_load", "\"@DATA@/bad_size_gravity_load.mtx\""}},
     "", 2, {"the gravity load is 11 x 2, expected 12 x 2", "one row per DOF of the model (12, as M and K)",
            "(the file given as structure.gravity_load in "},
     "bad_size_gravity_load.mtx"},
    {"mm_gravity_load_not_finite", kMatrixMarket, {{"/structure/gravity_load", "\"@DATA@/bad_inf_gravity_load.mtx\""}},
     "", 2, {"line 19", "expected a finite real value, got 'inf'", "(the file given as structure.gravity_load in "}, "bad_inf_gravity_load.mtx"},
    {"gravity_load_on_a_beam", kBeam, {{"/structure/gravity_load", "\"@DATA@/beam4_gravity_load.mtx\""}}, "", 2,
     {"structure.gravity_load", "unknown key \"gravity_load\""}},
    // -- contact offset (rails[r].offset)
    {"rail_offset_inf", kBeam, {{"/rails/0/offset", R"({"normal": 1e999})"}}, "", 2,
     {"json:rails[0].offset.normal: found 1e999, expected a finite number (it overflows a double)"}},
    {"rail_offset_lateral_on_a_planar_model", kBeam, {{"/rails/0/offset", R"({"normal": 0.2, "lateral": 0.1})"}}, "", 2,
     {"rails[0].offset.lateral", "found 0.1", "expected 0 on a planar (dim 2) model"}},
    {"rail_offset_not_an_object", kBeam, {{"/rails/0/offset", "[0, 0.2, 0]"}}, "", 2,
     {"rails[0].offset", "found [0,0.2,0]", "expected an object {\"normal\": h, \"lateral\": e}"}},
    {"rail_offset_without_rotations", kTruss,
     {{"/structure/supports", R"([{"node": 0, "fix": ["Ux", "Uy", "Rz"]}, {"node": 1, "fix": ["Rz"]}, {"node": 2, "fix": ["Rz"]},
                                  {"node": 3, "fix": ["Rz"]}, {"node": 4, "fix": ["Uy", "Rz"]}])"},
      {"/rails/0/offset", R"({"normal": 0.2})"}}, "", 2,
     {"rails[0].offset", "found {\"normal\":0.2}", "no node of rail 0 has a free rotational DOF"}},
    // -- rigid-body modes that do not match the supports
    {"rigid_modes_mechanism", kBeam,
     {{"/structure/ends", "\"free-free\""}, {"/structure/supports", R"([{"node": 0, "fix": ["Uy"]}])"}}, "", 2,
     {"structure", "the structure has 2 rigid-body (zero-frequency) modes, expected 0 for a structure with supports",
      "a mechanism"}},
    {"rigid_modes_declared_but_supported", kMatrixMarket, {{"/structure/rigid_body_modes", "3"}}, "", 2,
     {"structure.rigid_body_modes", "the structure has 0 rigid-body (zero-frequency) modes, expected 3", "more supports than meant"}},
    {"rigid_modes_negative", kBeam, {{"/structure/rigid_body_modes", "-1"}}, "", 2,
     {"structure.rigid_body_modes", "-1"}},
    {"mm_K2ii_singular", kMatrixMarket,
     {{"/vehicle/stiffness", "\"@DATA@/vehicle2_K_singular.mtx\""}, {"/vehicle/mass", "\"@DATA@/vehicle2_M.mtx\""}}, "",
     2, {"vehicle: K_2ii (stiffness of the internal DOFs with the contact DOFs held) is singular", "expected the vehicle to be restrained"}, "", "", false},
    // -- wheels that roll along the rail: vehicle constrain
    {"constrain_unknown_component", kBeam, {{"/vehicle/constrain", R"(["normal", "axial"])"}}, "", 2,
     {"vehicle.constrain[1]", "found \"axial\"", "one of", "\"along\""}},
    {"constrain_no_wheel_along_track", kBeam, {{"/vehicle/constrain", R"(["normal"])"}}, "", 2,
     {"vehicle.constrain", "found [\"normal\"]", "constrained \"along\" the track", "no wheel is constrained along the track"}},
    {"constrain_no_wheel_along_track_wheels", kBeam,
     {{"/vehicle", R"({"type": "wheels", "masses": [50, 50], "offsets": [0, -1], "constrain": [["Uy"], ["normal"]]})"}}, "", 2,
     {"vehicle.constrain", "found [[\"Uy\"],[\"normal\"]]", "no wheel is constrained along the track"}},
    {"constrain_lateral_in_2d", kBeam, {{"/vehicle/constrain", R"(["along", "lateral"])"}}, "", 2,
     {"vehicle.constrain[1]", "found \"lateral\"", "one of"}},
    {"constrain_listed_twice", kBeam, {{"/vehicle/constrain", R"(["along", "normal", "Uy"])"}}, "", 2,
     {"vehicle.constrain[2]", "found \"Uy\"", "the y translation is listed twice"}},
    {"constrain_wrong_count", kBeam,
     {{"/vehicle", R"({"type": "wheels", "masses": [50, 50], "offsets": [0, -1], "constrain": [["along", "normal"]]})"}}, "", 2,
     {"vehicle.constrain", "2 lists of components (one per wheel)"}},
    {"constrain_mm_wheel_unknown", kMatrixMarket,
     {{"/vehicle/wheels", R"([{"node": 0}, {"node": 1, "constrain": ["normol"]}])"}}, "", 2,
     {"vehicle.wheels[1].constrain[0]", "found \"normol\"", "did you mean \"normal\""}},
    {"constrain_mm_no_wheel_along", kMatrixMarket,
     {{"/vehicle/wheels", R"([{"node": 0, "constrain": ["normal"]}, {"node": 1, "constrain": ["Uy"]}])"}}, "", 2,
     {"vehicle.wheels", "no wheel is constrained along the track"}},
    // -- track irregularity (track.irregularity)
    {"irregularity_table_not_increasing", kBeam,
     {{"/track", R"({"irregularity": {"type": "table", "sigma": [0, 5, 4, 12], "r": [0, 0.001, 0, 0]}})"}}, "", 2,
     {"track.irregularity.sigma[2]", "found 4", "expected a rail coordinate greater than the previous one, 5 m"}},
    {"irregularity_negative_wavelength", kBeam,
     {{"/track", R"({"irregularity": {"type": "harmonics", "components": [{"amplitude": 0.001, "wavelength": -2}]}})"}}, "", 2,
     {"track.irregularity.components[0].wavelength", "found -2", "expected a number > 0"}},
    {"irregularity_unknown_class", kBeam,
     {{"/track", R"({"irregularity": {"type": "psd", "spectrum": "iso8608", "class": "Z"}})"}}, "", 2,
     {"track.irregularity.class", "found \"Z\""}},
    {"irregularity_unknown_spectrum", kBeam,
     {{"/track", R"({"irregularity": {"type": "psd", "spectrum": "german_medium", "wavelength_min": 1, "wavelength_max": 80}})"}}, "", 2,
     {"track.irregularity.spectrum", "found \"german_medium\"", "german_"}},
    {"irregularity_table_shorter_than_run", kBeam,
     {{"/track", R"({"irregularity": {"type": "table", "sigma": [0, 2, 4], "r": [0, 0.001, 0]}})"}}, "", 2,
     {"track.irregularity.sigma", "the table covers sigma = 0 .. 4 m", "the profile is shorter than the run"}},
    {"irregularity_file_bad_line", kBeam,
     {{"/track", R"({"irregularity": {"type": "table", "file": "@DATA@/profile_bad_line.csv"}})"}}, "", 2,
     {"line 4", "found \"five  0\"", "expected two numbers"}, kData + "/profile_bad_line.csv"},
    {"irregularity_file_not_increasing", kBeam,
     {{"/track", R"({"irregularity": {"type": "table", "file": "@DATA@/profile_not_increasing.csv"}})"}}, "", 2,
     {"line 4", "found sigma = 4 m after 5 m", "expected strictly increasing"}, kData + "/profile_not_increasing.csv"},
};

// ---- helpers ------------------------------------------------------------------------------

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  return s;
}

/// The scene text of a case: base + edits (raw text substituted after dumping), or raw.
std::string sceneText(const BadInput& c) {
  std::string text;
  if (!c.base) {
    text = c.raw;
  } else {
    json j = json::parse(c.base);
    std::vector<std::pair<std::string, std::string>> raw;
    for (std::size_t k = 0; k < c.edits.size(); ++k) {
      const json::json_pointer ptr(c.edits[k].pointer);
      if (c.edits[k].value == "DELETE") {
        j.at(ptr.parent_pointer()).erase(ptr.back());
      } else {
        const std::string mark = "@@EDIT" + std::to_string(k) + "@@";
        j[ptr] = mark;
        raw.push_back({"\"" + mark + "\"", c.edits[k].value});
      }
    }
    text = j.dump(2);
    for (const auto& [mark, value] : raw) text = replaceAll(text, mark, value);
  }
  return replaceAll(text, "@DATA@", kData);
}

fs::path caseDir(const std::string& id) {
  const fs::path d = fs::path(FLEXTRACK_BINARY_DIR) / "bad_input_cases" / id;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string writeScene(const BadInput& c, const fs::path& dir) {
  const fs::path p = dir / (c.id + ".json");
  std::ofstream(p) << sceneText(c);
  return p.string();
}

/// The library pipeline as the CLI runs it. Returns the error text ("" if it all succeeded).
std::string runLibrary(const std::string& scene_path, const std::string& out_dir) {
  try {
    const flextrack::Scene scene = flextrack::loadScene(scene_path);
    const flextrack::ReducedModel model(scene.model);
    const flextrack::RunResult result = flextrack::simulate(model, scene.run);
    flextrack::writeHistoryCsv(out_dir, result);
    flextrack::writeSummaryJson(out_dir, result, {});
    return result.ok ? "" : result.message;
  } catch (const std::exception& e) {
    return e.what();
  }
}

struct CliResult {
  int status = -1;
  std::string output;  ///< stdout and stderr
};

std::string quote(const std::string& s) { return "'" + replaceAll(s, "'", "'\\''") + "'"; }

CliResult runCli(const std::vector<std::string>& args) {
  const char* cli = std::getenv("FLEXTRACK_CLI");
  BOOST_REQUIRE_MESSAGE(cli && *cli, "FLEXTRACK_CLI is not set (tests/cmake/bad_input.cmake sets it)");
  std::string cmd = quote(cli);
  for (const std::string& a : args) cmd += " " + quote(a);
  cmd += " 2>&1";
  CliResult r;
  FILE* p = popen(cmd.c_str(), "r");
  BOOST_REQUIRE(p);
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// No file in `dir` that looks like a complete output.
void checkNoCompleteOutput(const fs::path& dir, int exit_code) {
  if (!fs::exists(dir)) return;
  BOOST_CHECK_MESSAGE(!fs::exists(dir / "history.csv"), dir << ": history.csv left by a failed run");
  if (fs::exists(dir / "summary.json"))
    BOOST_CHECK_MESSAGE(slurp(dir / "summary.json").find("\"complete\": false") != std::string::npos,
                        dir << ": summary.json does not say complete false");
  for (const auto& e : fs::directory_iterator(dir))
    BOOST_CHECK_MESSAGE(e.path().extension() != ".tmp", e.path() << ": temporary file left");
  if (exit_code == 1) BOOST_CHECK_MESSAGE(fs::exists(dir / "history.incomplete.csv"), dir << ": no partial history");
}

void checkFragments(const std::string& where, const std::string& msg, const BadInput& c, const std::string& file,
                    bool names_file) {
  BOOST_TEST_INFO(where << " message: " << msg);
  if (names_file)
    BOOST_CHECK_MESSAGE(msg.find(file) != std::string::npos, c.id << ": " << where << " message does not name " << file);
  for (const std::string& f : c.fragments)
    BOOST_CHECK_MESSAGE(msg.find(f) != std::string::npos, c.id << ": " << where << " message lacks \"" << f << "\"");
  BOOST_CHECK_MESSAGE(msg.find("nan\n") == std::string::npos || c.id == "mm_nan_entry", c.id << ": NaN in message");
}

}  // namespace

// The base scenes are good: every case fails because of its edit, not because of the base.
BOOST_AUTO_TEST_CASE(bases_run) {
  for (const char* base : {kBeam, kMatrixMarket, kTruss}) {
    BadInput c{"base", base, {}, "", 0, {}};
    const fs::path dir = caseDir(std::string("base_") + std::to_string(base == kBeam ? 0 : base == kTruss ? 2 : 1));
    const std::string scene = writeScene(c, dir);
    const std::string err = runLibrary(scene, (dir / "lib").string());
    BOOST_CHECK_MESSAGE(err.empty(), scene << ": " << err);
    const CliResult r = runCli({"run", scene, "--out", (dir / "out").string()});
    BOOST_CHECK_MESSAGE(r.status == 0, scene << ": exit " << r.status << "\n" << r.output);
    BOOST_CHECK(fs::exists(dir / "out" / "history.csv"));
  }
}

// The table itself: each case writes to its own directory (a repeated id would let a case
// overwrite another's scene and outputs), checks at least one fragment of the message (else
// any message would do), and each edit changes its base scene (else the case would run the
// base, which bases_run shows is good, and pass only through another defect).
BOOST_AUTO_TEST_CASE(table_cases_are_distinct_and_each_edit_changes_the_base) {
  std::set<std::string> ids;
  for (const BadInput& c : kCases) {
    BOOST_TEST_CONTEXT("case " << c.id) {
      BOOST_CHECK_MESSAGE(ids.insert(c.id).second, c.id << ": the id is used twice");
      BOOST_CHECK_MESSAGE(!c.fragments.empty(), c.id << ": no fragment to look for in the message");
      if (c.base) {
        const BadInput base{c.id, c.base, {}, "", 0, {}};
        BOOST_CHECK_MESSAGE(!c.edits.empty() && sceneText(c) != sceneText(base), c.id << ": the edits leave the base unchanged");
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(every_case_through_library_and_cli) {
  for (const BadInput& c : kCases) {
    BOOST_TEST_CONTEXT("case " << c.id) {
      const fs::path dir = caseDir(c.id);
      const std::string scene = writeScene(c, dir);
      const std::string file = c.file.empty() ? c.id + ".json" : c.file;
      const std::string lib_msg = runLibrary(scene, (dir / "lib").string());
      BOOST_CHECK_MESSAGE(!lib_msg.empty(), c.id << ": the library accepted the input");
      checkFragments("library", lib_msg, c, file, c.library_names_file);
      checkNoCompleteOutput(dir / "lib", c.exit_code);
      const fs::path out = c.cli_out.empty() ? dir / "out" : fs::path(c.cli_out);
      const CliResult r = runCli({"run", scene, "--out", out.string()});
      BOOST_CHECK_MESSAGE(r.status == c.exit_code, c.id << ": exit " << r.status << ", expected " << c.exit_code);
      checkFragments("cli", r.output, c, file, true);
      BOOST_CHECK_MESSAGE(r.output.find("flextrack: ") != std::string::npos, c.id << ": no flextrack: prefix");
      checkNoCompleteOutput(out, c.exit_code);
    }
  }
}

// Files that do not exist or cannot be written.
BOOST_AUTO_TEST_CASE(scene_file_missing) {
  const fs::path dir = caseDir("scene_file_missing");
  const std::string missing = (dir / "no_such_scene.json").string();
  const std::string lib_msg = runLibrary(missing, (dir / "lib").string());
  BOOST_CHECK(lib_msg.find("no_such_scene.json") != std::string::npos);
  BOOST_CHECK(lib_msg.find("cannot open the scene file") != std::string::npos);
  const CliResult r = runCli({"run", missing, "--out", (dir / "out").string()});
  BOOST_CHECK_EQUAL(r.status, 2);
  BOOST_CHECK_MESSAGE(r.output.find("no_such_scene.json: cannot open the scene file") != std::string::npos, r.output);
  BOOST_CHECK(!fs::exists(dir / "out"));
}

BOOST_AUTO_TEST_CASE(output_directory_not_writable) {
  // --out names a path below a regular file: neither the directory nor the files can be made.
  const fs::path dir = caseDir("output_not_writable");
  BadInput c{"good", kBeam, {}, "", 0, {}};
  const std::string scene = writeScene(c, dir);
  std::ofstream(dir / "a_file") << "not a directory\n";
  const std::string out = (dir / "a_file" / "out").string();
  const std::string lib_msg = runLibrary(scene, out);
  BOOST_CHECK_MESSAGE(lib_msg.find("a_file") != std::string::npos, lib_msg);
  const CliResult r = runCli({"run", scene, "--out", out});
  BOOST_CHECK_MESSAGE(r.status != 0, "exit " << r.status);
  BOOST_CHECK_MESSAGE(r.output.find("a_file/out") != std::string::npos, r.output);
  BOOST_CHECK_EQUAL(slurp(dir / "a_file"), "not a directory\n");
}

BOOST_AUTO_TEST_CASE(unreadable_scene) {
  // A directory given as the scene: it exists but cannot be read as a file.
  const fs::path dir = caseDir("unreadable_scene");
  const CliResult r = runCli({"run", dir.string(), "--out", (dir / "out").string()});
  BOOST_CHECK_EQUAL(r.status, 2);
  BOOST_CHECK_MESSAGE(r.output.find(dir.string()) != std::string::npos, r.output);
  BOOST_CHECK(!fs::exists(dir / "out" / "history.csv"));
}
