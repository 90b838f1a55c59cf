# Function length in the library: a function of lib/ over 100 lines (from its signature's line to
# its closing brace, as tools/dev/function_lengths.py counts them) fails the test; those over 80,
# the length to aim below, are listed in its output. Skipped (exit 77) when python3 is not on PATH.
add_test(NAME function_lengths
  COMMAND sh -c "command -v python3 >/dev/null || exit 77; python3 '${PROJECT_SOURCE_DIR}/tools/dev/function_lengths.py' --limit 80 --fail-over 100 '${PROJECT_SOURCE_DIR}/lib'")
set_tests_properties(function_lengths PROPERTIES SKIP_RETURN_CODE 77)
