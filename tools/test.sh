#!/usr/bin/env bash
# Install missing dependencies, build, and run every test. Exit status is ctest's.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

tools/build.sh
ctest --test-dir build --output-on-failure -j2
