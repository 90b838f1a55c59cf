# Command-line tests of the flextrack tool (included by tests/CMakeLists.txt).
# Each test is a POSIX sh one-liner so that exit codes and files can be checked together;
# $0 is the flextrack executable.
if(TARGET flextrack_cli)
  set(FT_CLI_DIR ${CMAKE_CURRENT_BINARY_DIR}/cli_tests)
  file(MAKE_DIRECTORY ${FT_CLI_DIR})
  set(FT_MODELS ${PROJECT_SOURCE_DIR}/reference_models)

  # A scene with a misspelt key: exit 2, message names the file, the path and the suggestion.
  file(WRITE ${FT_CLI_DIR}/bad_key.json [=[
{
  "structure": {"type": "beam", "lenght": 10.0, "elements": 10, "E": 2e11, "A": 0.01,
                "I": 1e-4, "rho": 7800},
  "vehicle": {"type": "point_mass", "mass": 100},
  "motion": {"type": "constant_speed", "speed": 10},
  "integrator": {"dt": 1e-3},
  "time": {"end": 1.0}
}
]=])
  # A run whose integrator gives up (adaptive RK45 limited to 3 steps per output interval):
  # exit 1, partial history under the incomplete name, summary marked incomplete.
  file(WRITE ${FT_CLI_DIR}/fails.json [=[
{
  "structure": {"type": "beam", "length": 10.0, "elements": 10, "E": 2e11, "A": 0.01,
                "I": 1e-4, "rho": 7800, "modes": 6},
  "vehicle": {"type": "point_mass", "mass": 100},
  "motion": {"type": "constant_speed", "speed": 10},
  "loads": {"gravity": [0, -9.81]},
  "integrator": {"type": "rk45", "dt": 1e-4, "max_steps": 3},
  "time": {"end": "exit"},
  "output": {"samples": 100, "probes": [{"label": "mid", "rail": 0, "fraction": 0.5}]}
}
]=])
  # Offsets of the wrong sign: the run completes (exit 0) with a warning on stderr
  # that names the wheels and where they start, and the same note in the summary.
  file(WRITE ${FT_CLI_DIR}/positive_offsets.json [=[
{
  "structure": {"type": "beam", "length": 30.0, "elements": 15, "E": 2.1e11, "A": 0.1,
                "I": 0.05, "mass_per_length": 5000.0, "modes": 6},
  "vehicle": {"type": "wheels", "masses": [20000, 20000, 20000], "offsets": [0, 2.5, 10.5]},
  "motion": {"type": "constant_speed", "speed": 20},
  "loads": {"gravity": [0, -9.81]},
  "initial": {"type": "static"},
  "integrator": {"dt": 2e-3},
  "time": {"end": "exit"}
}
]=])
  # Malformed JSON: exit 2 with line and column.
  file(WRITE ${FT_CLI_DIR}/malformed.json "{\n  \"structure\": {\n    \"type\": \"beam\",,\n  }\n}\n")

  # Example 1 runs, writes a complete history and summary, and prints its outputs. The static
  # self-weight deflection at midspan printed for the ratio is 5 q l^4 / (384 EI) with
  # q = 1000 kg/m x 9.81 m/s^2, l = 20 m, EI = 2.1e9 N m^2: 0.00973214 m (Hermite elements with
  # work-equivalent loads give it exactly at the nodes).
  add_test(NAME cli_run_example1
    COMMAND sh -c "d='${FT_CLI_DIR}/example1'; rm -rf \"$d\"; \"$0\" run '${FT_MODELS}/example1.json' --out \"$d\" > \"$d.log\" 2>&1 || { cat \"$d.log\"; exit 1; }; cat \"$d.log\"; test -s \"$d/history.csv\" && test -s \"$d/summary.json\" && test ! -e \"$d/history.incomplete.csv\" && head -n 1 \"$d/history.csv\" | grep -q '^t \\[s\\],tau \\[-\\],s \\[m\\],midspan \\[m\\],quarter \\[m\\],F_w0_x \\[N\\]' && grep -q '\"complete\": true' \"$d/summary.json\" && grep -q 'max |midspan \\[m\\]|' \"$d.log\" && grep -q 'terms used: M0' \"$d.log\" && grep -q 'midspan: static deflection self-weight -0.00973214 m' \"$d.log\" && ! ls \"$d\" | grep -q 'tmp$'"
            $<TARGET_FILE:flextrack_cli>)
  set_tests_properties(cli_run_example1 PROPERTIES TIMEOUT 60)

  # The history of example 1 ends at tau = 1 + gamma = 1.1 (the rear wheel leaves) and holds
  # 400 samples plus the initial row.
  add_test(NAME cli_example1_history_span
    COMMAND sh -c "f='${FT_CLI_DIR}/example1/history.csv'; test \"$(wc -l < \"$f\")\" -eq 402 && tail -n 1 \"$f\" | awk -F, '{ if ($2 < 1.0999999 || $2 > 1.1000001) exit 1 }'")
  set_tests_properties(cli_example1_history_span PROPERTIES DEPENDS cli_run_example1)

  # flextrack plot on the finished run (only when gnuplot is installed: else the test is skipped).
  add_test(NAME cli_plot_example1
    COMMAND sh -c "command -v gnuplot >/dev/null || exit 77; d='${FT_CLI_DIR}/example1'; \"$0\" plot \"$d\" && test -s \"$d/plot.png\" && test -s \"$d/plot.gp\""
            $<TARGET_FILE:flextrack_cli>)
  set_tests_properties(cli_plot_example1 PROPERTIES DEPENDS cli_run_example1 SKIP_RETURN_CODE 77)

  add_test(NAME cli_bad_key_exits_2
    COMMAND sh -c "out=$(\"$0\" run '${FT_CLI_DIR}/bad_key.json' --out '${FT_CLI_DIR}/bad_out' 2>&1); rc=$?; echo \"$out\"; test $rc -eq 2 && echo \"$out\" | grep -q 'bad_key.json:structure.lenght: unknown key \"lenght\" (did you mean \"length\"?)' && test ! -e '${FT_CLI_DIR}/bad_out/history.csv'"
            $<TARGET_FILE:flextrack_cli>)

  add_test(NAME cli_failed_run_exits_1
    COMMAND sh -c "d='${FT_CLI_DIR}/fails_out'; rm -rf \"$d\"; mkdir -p \"$d\"; echo stale > \"$d/history.csv\"; out=$(\"$0\" run '${FT_CLI_DIR}/fails.json' --out \"$d\" 2>&1); rc=$?; echo \"$out\"; test $rc -eq 1 && echo \"$out\" | grep -q 'run failed' && test -s \"$d/history.incomplete.csv\" && test ! -e \"$d/history.csv\" && grep -q '\"complete\": false' \"$d/summary.json\""
            $<TARGET_FILE:flextrack_cli>)

  add_test(NAME cli_warning_positive_offsets
    COMMAND sh -c "d='${FT_CLI_DIR}/positive_offsets_out'; rm -rf \"$d\"; \"$0\" run '${FT_CLI_DIR}/positive_offsets.json' --out \"$d\" > \"$d.log\" 2> \"$d.err\"; rc=$?; cat \"$d.log\" \"$d.err\"; test $rc -eq 0 && grep -q 'flextrack: warning: .*positive_offsets.json: 2 wheels start on the structure .*wheel 1 at rail coordinate 2.5 m, wheel 2 at rail coordinate 10.5 m' \"$d.err\" && grep -q 'vehicle.offsets \\[0, -2.5, -10.5\\]' \"$d.err\" && grep -q 'wheel 1 at rail coordinate 2.5 m' \"$d/summary.json\" && grep -q '\"complete\": true' \"$d/summary.json\""
            $<TARGET_FILE:flextrack_cli>)

  add_test(NAME cli_malformed_json_exits_2
    COMMAND sh -c "out=$(\"$0\" modes '${FT_CLI_DIR}/malformed.json' 2>&1); rc=$?; echo \"$out\"; test $rc -eq 2 && echo \"$out\" | grep -q 'malformed.json:line 3, column 20: malformed JSON'"
            $<TARGET_FILE:flextrack_cli>)

  add_test(NAME cli_usage_exits_2
    COMMAND sh -c "\"$0\" run '${FT_MODELS}/example1.json' 2>/dev/null; test $? -eq 2 && { \"$0\" frobnicate x 2>/dev/null; test $? -eq 2; } && { \"$0\" 2>/dev/null; test $? -eq 2; } && \"$0\" --help | grep -q usage"
            $<TARGET_FILE:flextrack_cli>)

  # Modes of example 1: omega_1 of the pinned-pinned beam is (pi/l)^2 sqrt(EI/rho) =
  # 35.756039 rad/s (40 Hermite elements agree to ~1e-7); the point-mass wheels have no
  # internal DOFs.
  add_test(NAME cli_modes_example1
    COMMAND $<TARGET_FILE:flextrack_cli> modes ${FT_MODELS}/example1.json)
  set_tests_properties(cli_modes_example1 PROPERTIES
    PASS_REGULAR_EXPRESSION "omega \\[rad/s\\].*\n +1 +35\\.756 +5\\.6907.*0 internal DOFs")

  # The free-free steel beam (10 m, E 2.1e11, A 0.01, I 1e-5, rho 7850) at 1500 elements has
  # 3 rigid-body modes, counted from the geometry (the command says so), and its first flexible
  # mode is the analytic 22.373 sqrt(EI / (rho A L^4)) = 36.5936 rad/s (Hermite FE error
  # 2e-10, round-off 5e-6 at this size). A count by a threshold on the eigenvalues instead of
  # the geometry finds 6 "rigid" modes at this mesh.
  file(WRITE ${FT_CLI_DIR}/free_beam_1500.json [=[
{
  "structure": {"type": "beam", "length": 10.0, "elements": 1500, "E": 2.1e11, "A": 0.01,
                "I": 1e-5, "rho": 7850, "ends": "free-free", "modes": 5},
  "vehicle": {"type": "point_mass", "mass": 100},
  "motion": {"type": "constant_speed", "speed": 10},
  "integrator": {"dt": 1e-3},
  "time": {"end": 1.0}
}
]=])
  add_test(NAME cli_modes_free_beam_fine_mesh
    COMMAND $<TARGET_FILE:flextrack_cli> modes ${FT_CLI_DIR}/free_beam_1500.json)
  set_tests_properties(cli_modes_free_beam_fine_mesh PROPERTIES
    PASS_REGULAR_EXPRESSION "3 rigid-body\n  rigid-body modes from the geometry: 3 of 3 rigid-body fields strain free.*\n +3 +0 +0  rigid +[0-9. ]+\n +4 +36\.593")

  # Modes of the 3D transporter: 6 fixed-interface vehicle modes listed, structure supported.
  add_test(NAME cli_modes_transporter3d
    COMMAND $<TARGET_FILE:flextrack_cli> modes ${FT_MODELS}/transporter3d.json)
  set_tests_properties(cli_modes_transporter3d PROPERTIES
    PASS_REGULAR_EXPRESSION "0 rigid-body.*6 fixed-interface modes kept.*\n +6 +[0-9.e+]+ +[0-9.e+]+\n")
endif()
