# The own-model example (docs/own-model.md): tools/two_span_beam.py, re-run at test time, writes
# exactly the files shipped in reference_models/two_span/ (which are committed so that the
# example runs without Python). Skipped (exit 77) when python3 is not on PATH.
set(FT_OWN_DIR ${CMAKE_CURRENT_BINARY_DIR}/own_model)
add_test(NAME own_model_writer_reproduces_the_files
  COMMAND sh -c "command -v python3 >/dev/null || exit 77; d='${FT_OWN_DIR}'; rm -rf \"$d\"; python3 '${PROJECT_SOURCE_DIR}/tools/two_span_beam.py' --outdir \"$d\" || exit 1; for f in two_span_M.mtx two_span_K.mtx two_span_mesh.json; do cmp \"$d/$f\" '${PROJECT_SOURCE_DIR}/reference_models/two_span/'$f || exit 1; done")
set_tests_properties(own_model_writer_reproduces_the_files PROPERTIES SKIP_RETURN_CODE 77)

# flextrack modes on the example: the first two frequencies of two equal continuous spans,
# (pi/L)^2 sqrt(EI/m) = 35.7560 and (3.9266/L)^2 sqrt(EI/m) = 55.8578 rad/s, as 10 Hermite
# elements per span give them (35.7563, 55.8587: the FE error (lambda h)^4/1440, checked
# against the closed form with its tolerance in own_model_test), and rho l = 2 L m = 40000 kg
# from r^T M r along y (the model has no Ux DOFs).
if(TARGET flextrack_cli)
  add_test(NAME cli_modes_two_span
    COMMAND $<TARGET_FILE:flextrack_cli> modes ${PROJECT_SOURCE_DIR}/reference_models/two_span.json)
  set_tests_properties(cli_modes_two_span PROPERTIES
    PASS_REGULAR_EXPRESSION "0 rigid-body.*\n +1 +35\\.7563 .*\n +2 +55\\.8587 .*rho l = 40000 kg \\(r\\^T M r, the mass of a unit rigid translation along y")

  # The run: gravity from the full M before the supports. The static self-weight deflection at
  # midspan of one of two equal continuous spans (each span pinned-clamped under a uniform
  # load) is q L^4 / (192 EI) = 9810 x 20^4 / (192 x 2.1e9) = 0.00389286 m, exact at the nodes
  # for Hermite elements with the consistent load; the run completes with no warning.
  add_test(NAME cli_run_two_span
    COMMAND sh -c "d='${FT_OWN_DIR}_run'; rm -rf \"$d\"; \"$0\" run '${PROJECT_SOURCE_DIR}/reference_models/two_span.json' --out \"$d\" > \"$d.log\" 2> \"$d.err\"; rc=$?; cat \"$d.log\" \"$d.err\"; test $rc -eq 0 && grep -q 'span1_mid: static deflection self-weight -0.00389286 m' \"$d.log\" && grep -q 'span2_mid: static deflection self-weight -0.00389286 m' \"$d.log\" && ! grep -q warning \"$d.err\" && grep -q '\"complete\": true' \"$d/summary.json\""
            $<TARGET_FILE:flextrack_cli>)
  set_tests_properties(cli_run_two_span PROPERTIES TIMEOUT 60)
endif()
