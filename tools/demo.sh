#!/usr/bin/env bash
# The main job: the paper's example 1 (a two-wheel vehicle crossing a pinned-pinned beam).
# Sets itself up (dependencies, build), runs the scene, says where the results are.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

tools/build.sh
out=out/example1
build/flextrack run reference_models/example1.json --out "$out" --plot

echo
echo "example 1 (reference_models/example1.json) results:"
status=0
for entry in "history.csv:time history (CSV)" "summary.json:summary (JSON)" "plot.png:plot (PNG)"; do
  file="$out/${entry%%:*}"
  if [[ -s "$file" ]]; then
    printf '  %-19s %s\n' "${entry#*:}" "$(pwd)/$file"
  else
    echo "demo.sh: flextrack did not write $file" >&2
    status=1
  fi
done
exit $status
