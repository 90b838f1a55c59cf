#!/usr/bin/env bash
# The main job: the paper's example 1 (a two-wheel vehicle crossing a pinned-pinned beam).
# Sets itself up (dependencies, build), runs the scene, says where the results are.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

tools/build.sh
out=out/example1
build/flextrack run reference_models/example1.json --out "$out" --plot

echo
echo "example 1 results (in $(pwd)/$out):"
found=0
for f in "$out"/*.csv "$out"/*summary*.json "$out"/*.png; do
  if [[ -e "$f" ]]; then
    case "$f" in
      *.csv) kind="time history (CSV)" ;;
      *.json) kind="summary" ;;
      *.png) kind="plot (PNG)" ;;
    esac
    printf '  %-20s %s\n' "$kind" "$(pwd)/$f"
    found=1
  fi
done
if [[ $found -eq 0 ]]; then
  echo "demo.sh: flextrack wrote nothing into $out" >&2
  exit 1
fi
