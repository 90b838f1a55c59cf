#!/usr/bin/env bash
# Install missing dependencies, build, run every test and the quick validation matrix.
# Exit status: non-zero when a test or the validation fails.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

tools/build.sh
ctest --test-dir build --output-on-failure -j2
# The validation harness's quick matrix (what the CI runs), into the build tree so that a
# test run leaves the committed report in docs/validation/quick alone; two processes (--jobs 2:
# cases 0 and 2, case 1) beside the figures program. About 2.5 minutes of CPU.
tools/validate.sh --quick --jobs 2 --out build/validation-quick
