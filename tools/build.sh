#!/usr/bin/env bash
# Install missing dependencies, configure and build flextrack (Release) in build/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

tools/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
