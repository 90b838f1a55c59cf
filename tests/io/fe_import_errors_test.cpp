// Malformed FE-code files (structure.type "nastran_dmig", "abaqus_matrix"): each error names
// the file, the line and the value (a bad field, an unknown DOF code, a missing GRID, an
// undefined coordinate system, an asymmetric entry, a complex or missing matrix, Abaqus internal nodes,
// a massless DOF), and scene-level errors on imported models name the FE code's node labels.

#include <boost/test/unit_test.hpp>

#include "common/fe_import_common.hpp"

using namespace fe_import;

BOOST_AUTO_TEST_CASE(dmig_bad_value_field_names_file_line_and_value) {
  const int l = lineOf("beam_g.pch", "*                   1001               1 1.050000000D+10");
  BOOST_REQUIRE(l > 0);
  const std::string p = patched("beam_g.pch", l, "*                   1001               1 1.0500000X0D+10");
  const std::string e = errorOf(importedScene(dmigG(p)));
  BOOST_TEST(contains(e, p + ":line " + std::to_string(l)));
  BOOST_TEST(contains(e, "'1.0500000X0D+10'"));
  BOOST_TEST(contains(e, "A (value)"));
}

BOOST_AUTO_TEST_CASE(dmig_unknown_dof_code) {
  const int l = lineOf("beam_g.pch", "*                   1001               2");
  const std::string p = patched("beam_g.pch", l, "*                   1001               7 3.150000000D+09");
  const std::string e = errorOf(importedScene(dmigG(p)));
  BOOST_TEST(contains(e, p + ":line " + std::to_string(l)));
  BOOST_TEST(contains(e, "is 7: an unknown DOF code"));
}

BOOST_AUTO_TEST_CASE(dmig_missing_grid) {
  const int l = lineOf("beam.bdf", "GRID,1006");
  const std::string b = patched("beam.bdf", l, "$ GRID 1006 removed");
  const std::string e = errorOf(importedScene(dmigG("beam_g.pch", b)));
  BOOST_TEST(contains(e, "beam_g.pch:line "));
  BOOST_TEST(contains(e, "names node 1006, which has no coordinates in the GRID cards of"));
  BOOST_TEST(contains(e, b));
}

// Local systems are read (fe_import_frames_test.cpp); one that no CORD card defines is an error.
BOOST_AUTO_TEST_CASE(dmig_grid_in_an_undefined_coordinate_system) {
  const int l = lineOf("beam.bdf", "GRID    1004");
  const std::string b = patched("beam.bdf", l, "GRID    1004    5       6.0     0.      0.");
  const std::string e = errorOf(importedScene(dmigG("beam_g.pch", b)));
  BOOST_TEST(contains(e, b + ":line " + std::to_string(l)));
  BOOST_TEST(contains(e, "GRID 1004 CP 5: coordinate system 5 is not defined; no CORD1R/C/S or CORD2R/C/S card of"));
}

BOOST_AUTO_TEST_CASE(dmig_asymmetric_entry) {
  // Add the mirror of an upper-triangle entry with another value: column 1002 Ux has row
  // 1001 Ux = -1.05e10; give column 1001 Ux a row 1002 Ux = -1.0e10.
  const int l = lineOf("beam_g.pch", "*                   1001               1 1.050000000D+10");
  const std::string p = patched("beam_g.pch", l,
                                "*                   1001               1 1.050000000D+10\n"
                                "*                   1002               1-1.000000000D+10");
  const std::string e = errorOf(importedScene(dmigG(p)));
  BOOST_TEST(contains(e, "is not symmetric: entry (1001 Ux, 1002 Ux) = -10500000000 but its mirror on line " +
                             std::to_string(l + 1) + " is -10000000000"));
  BOOST_TEST(contains(e, p + ":line "));
}

// IFO 1 (square storage) with only the upper triangle: the first off-diagonal entry in the
// file, (1001 Uy, 1001 Rz) in column 1001 Rz, has no mirror.
BOOST_AUTO_TEST_CASE(dmig_square_storage_without_mirror) {
  const int l = lineOf("beam_g.pch", "DMIG*   KAAX                           0");
  const std::string p = patched("beam_g.pch", l, "DMIG*   KAAX                           0               1               2");
  const int row = lineOf("beam_g.pch", "*                   1001               2 3.150000000D+09", 2);
  BOOST_REQUIRE(row > 0);
  const std::string e = errorOf(importedScene(dmigG(p)));
  BOOST_TEST(contains(e, p + ":line " + std::to_string(row) + ": DMIG KAAX is stored square but entry (1001 Uy, 1001 Rz)"));
  BOOST_TEST(contains(e, "has no mirror (1001 Rz, 1001 Uy)"));
}

BOOST_AUTO_TEST_CASE(dmig_missing_matrix_and_complex) {
  json st = dmigG();
  st["mass"] = "MGGX";
  BOOST_TEST(contains(errorOf(importedScene(st)), "no DMIG matrix named MGGX"));
  const int l = lineOf("beam_g.pch", "DMIG*   KAAX                           0");
  const std::string p = patched("beam_g.pch", l, "DMIG*   KAAX                           0               6               3");
  BOOST_TEST(contains(errorOf(importedScene(dmigG(p))), "TIN = 3: complex values"));
}

BOOST_AUTO_TEST_CASE(abaqus_malformed_lines) {
  const int l = lineOf("beam_STIF1.mtx", "1002,1,1001,1,");
  BOOST_REQUIRE(l > 0);
  struct Case {
    std::string line, expect;
  } cases[] = {
      {"1002,1,1001,1, -1.05e10x", "the value is '-1.05e10x'; expected a finite number"},
      {"1002,8,1001,1, -1.05e10", "row DOF 8 of node 1002: an unknown DOF code"},
      {"-3,1,1001,1, -1.05e10", "row node -3: an internal node"},
      {"1002,1,1001, -1.05e10", "has 4 fields; expected 5"},
      {"1001,1,1002,1, -1.0e10\n1002,1,1001,1, -1.05e10", "is not symmetric"},
      // The same entry twice in one triangle; a mirror pair and a third copy: the error names
      // the later line and the first (the entries are grouped by a sort, fe_labelled.cpp: the
      // earliest offending entry in the file is the one reported).
      {"1002,1,1001,1, -1.05e10\n1002,1,1001,1, -1.05e10",
       "(1002 Ux, 1001 Ux) = -10500000000 is given again (first on line " + std::to_string(l) + ")"},
      {"1002,1,1001,1, -1.05e10\n1001,1,1002,1, -1.05e10\n1002,1,1001,1, -1.05e10",
       "is given again (first on line " + std::to_string(l) + ")"},
  };
  for (const Case& c : cases) {
    const std::string p = patched("beam_STIF1.mtx", l, c.line);
    const std::string e = errorOf(importedScene(abaqus(p)));
    BOOST_TEST(contains(e, p + ":line "));
    BOOST_TEST(contains(e, c.expect));
  }
  const int n = lineOf("beam.inp", "1005,");
  const std::string inp = patched("beam.inp", n, "1005, 8.0, zero");
  const std::string e = errorOf(importedScene(abaqus("beam_STIF1.mtx", "beam_MASS1.mtx", inp)));
  BOOST_TEST(contains(e, inp + ":line " + std::to_string(n)));
  BOOST_TEST(contains(e, "coordinate y is 'zero'"));
}

BOOST_AUTO_TEST_CASE(labels_in_the_scene) {
  json j = importedScene(dmigG());
  j["structure"]["supports"][1]["node"] = 1012;
  BOOST_TEST(contains(errorOf(j), "node label 1012 is not a node of the matrices in"));
  j = importedScene(dmigG());
  j["rails"] = json::array({{{"nodes", {1001, 1011}}}});
  BOOST_TEST(contains(errorOf(j), "takes its rails as \"path\""));
}

BOOST_AUTO_TEST_CASE(rail_on_nodes_without_rotations) {
  // A model with translations only (as a solid model): Ux, Uy of the beam's nodes with springs
  // and masses, the rail on its nodes.
  std::ostringstream k, m;
  for (int n = 1; n <= 3; ++n)
    for (int c = 1; c <= 2; ++c) {
      k << n << "," << c << "," << n << "," << c << ", 1.0e6\n";
      m << n << "," << c << "," << n << "," << c << ", 10.0\n";
    }
  const std::string dir = tempDir();
  writeFile(dir + "solid_K.mtx", k.str());
  writeFile(dir + "solid_M.mtx", m.str());
  writeFile(dir + "solid.inp", "*NODE\n1, 0., 0.\n2, 1., 0.\n3, 2., 0.\n");
  json j = importedScene(abaqus(dir + "solid_K.mtx", dir + "solid_M.mtx", dir + "solid.inp"));
  j["structure"].erase("supports");
  j["rails"] = json::array({{{"path", {1, 2, 3}}}});
  const std::string e = errorOf(j);
  BOOST_TEST(contains(e, "rail node label 1 has translations but no rotational DOF Rz"));
  BOOST_TEST(contains(e, "rails[0].path"));
}

BOOST_AUTO_TEST_CASE(nodal_load_on_a_fixed_dof_names_the_label) {
  json j = importedScene(dmigG());
  j["loads"]["nodal"] = json::array({{{"body", "structure"}, {"node", 1011}, {"component", "Uy"}, {"value", 1.0}}});
  BOOST_TEST(contains(errorOf(j), "node label 1011 has no free Uy DOF"));
}

BOOST_AUTO_TEST_CASE(massless_dof_is_named) {
  // A lumped mass without rotary inertia: drop the mass diagonal of 1006 Rz.
  const int l = lineOf("beam_MASS1.mtx", "1006,6,1006,6,");
  BOOST_REQUIRE(l > 0);
  const std::string p = patched("beam_MASS1.mtx", l, "** removed");
  const std::string e = errorOf(importedScene(abaqus("beam_STIF1.mtx", p)));
  BOOST_TEST(contains(e, "has M(1006 Rz, 1006 Rz) = 0: a DOF without mass"));
}

// A rail with its own beam elements on a model without rotations (a "solid": bars along x,
// shear springs along y between neighbouring nodes and lumped masses, DOFs Ux, Uy only, as
// Abaqus matrices). Expected: the built-in pinned beam of
// the same section plus the solid's K and M on the shared translations, assembled here
// densely by (node, component); its crossing from the same matrices through the matrix_market
// type (with the combined gravity load as gravity_load, and rho l = solid + rail mass).