# Models from FE codes (docs/own-model.md, "Straight from NASTRAN, Abaqus or ANSYS"):
# tools/dev/fe_code_fixtures.py, re-run at test time, writes exactly the fixture files shipped in
# tests/fixtures/fe_codes/ (committed so that the tests and examples run without Python).
# Skipped (exit 77) when no python3 with numpy is found (Debian's /usr/bin/python3 has it).
set(FT_FE_DIR ${CMAKE_CURRENT_BINARY_DIR}/fe_codes)
add_test(NAME fe_code_fixtures_writer_reproduces_the_files
  COMMAND sh -c "py=''; for p in /usr/bin/python3 python3; do if $p -c 'import numpy' 2>/dev/null; then py=$p; break; fi; done; test -n \"$py\" || exit 77; d='${FT_FE_DIR}'; rm -rf \"$d\"; $py '${PROJECT_SOURCE_DIR}/tools/dev/fe_code_fixtures.py' --outdir \"$d\" || exit 1; for f in beam_g.pch beam_a.pch beam.bdf beam_STIF1.mtx beam_MASS1.mtx beam.inp beam_stiff.matrix beam_mass.matrix beam_stiff.mapping beam_mass.mapping beam.cdb; do cmp \"$d/$f\" '${PROJECT_SOURCE_DIR}/tests/fixtures/fe_codes/'$f || exit 1; done")
set_tests_properties(fe_code_fixtures_writer_reproduces_the_files PROPERTIES SKIP_RETURN_CODE 77)

# flextrack run on the shipped DMIG example: the static self-weight deflection at midspan of
# the pinned beam, 5 q l^4 / (384 EI) = 5 x 9810 x 20^4 / (384 x 2.1e9) = 0.00973214 m (exact at
# the nodes for Hermite elements with the consistent load, here the PAX columns of the a-set).
if(TARGET flextrack_cli)
  add_test(NAME cli_run_example1_dmig
    COMMAND sh -c "d='${FT_FE_DIR}_run'; rm -rf \"$d\"; \"$0\" run '${PROJECT_SOURCE_DIR}/tests/fixtures/fe_codes/example1_dmig.json' --out \"$d\" > \"$d.log\" 2> \"$d.err\"; rc=$?; cat \"$d.log\" \"$d.err\"; test $rc -eq 0 && grep -q 'midspan: static deflection self-weight -0.00973214 m' \"$d.log\" && grep -q '\"complete\": true' \"$d/summary.json\""
            $<TARGET_FILE:flextrack_cli>)
  set_tests_properties(cli_run_example1_dmig PROPERTIES TIMEOUT 60)
endif()

# The same on the shipped ANSYS HBMAT example (unconstrained matrices, the supports in the
# scene: the consistent load is M r of the full M).
if(TARGET flextrack_cli)
  add_test(NAME cli_run_example1_ansys
    COMMAND sh -c "d='${FT_FE_DIR}_ansys_run'; rm -rf \"$d\"; \"$0\" run '${PROJECT_SOURCE_DIR}/tests/fixtures/fe_codes/example1_ansys.json' --out \"$d\" > \"$d.log\" 2> \"$d.err\"; rc=$?; cat \"$d.log\" \"$d.err\"; test $rc -eq 0 && grep -q 'midspan: static deflection self-weight -0.00973214 m' \"$d.log\" && grep -q '\"complete\": true' \"$d/summary.json\""
            $<TARGET_FILE:flextrack_cli>)
  set_tests_properties(cli_run_example1_ansys PROPERTIES TIMEOUT 60)
endif()
