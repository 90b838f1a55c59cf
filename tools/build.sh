#!/usr/bin/env bash
# Install missing dependencies, configure and build flextrack (Release) in build/, the library's
# sources compiled 8 to a translation unit (FLEXTRACK_UNITY_BUILD, CMakeLists.txt).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

tools/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DFLEXTRACK_UNITY_BUILD=ON
cmake --build build -j2
