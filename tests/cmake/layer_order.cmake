# Layer order of the library's folders (docs/architecture.md, "The layers"): an include of a
# folder later in FLEXTRACK_SOURCE_FOLDERS than the includer fails the test, naming the file and
# line (tools/dev/layer_order.py). Skipped (exit 77) when python3 is not on PATH.
add_test(NAME layer_order
  COMMAND sh -c "command -v python3 >/dev/null || exit 77; python3 '${PROJECT_SOURCE_DIR}/tools/dev/layer_order.py' '${PROJECT_SOURCE_DIR}'")
set_tests_properties(layer_order PROPERTIES SKIP_RETURN_CODE 77)
