#!/usr/bin/env bash
# Installs what is missing, builds Ridgeline, and runs the main job: the
# shipped carton-box campaign (the paper's experiment, every controller
# variant), its release gates and its report.
# Usage: scripts/main-job.sh [OUTPUT_DIR]   (default out/carton_box)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset release -DRIDGELINE_BUILD_TESTS=ON >/dev/null
cmake --build --preset release --target ridgeline
out="${1:-out/carton_box}"
ridgeline=build/release/ridgeline
"$ridgeline" run campaigns/specs/carton_box.json --out "$out" --force --no-progress
"$ridgeline" report "$out"
# The gate verdict (0 pass, 1 fail, 2 inconclusive) is a result, not an error.
status=0
"$ridgeline" gate "$out" || status=$?
if [ "$status" -gt 2 ]; then
  echo "main-job: ridgeline gate failed with exit $status" >&2
  exit "$status"
fi
echo "main-job: records in $out/flights, report in $out/report/report.html, gates in $out/gates.md"
