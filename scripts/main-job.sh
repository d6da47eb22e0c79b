#!/usr/bin/env bash
# Installs what is missing, builds Ridgeline, and runs the main job: the
# shipped carton-box campaign (the paper's experiment, both controllers).
# Usage: scripts/main-job.sh [OUTPUT_DIR]   (default out/carton_box)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset release -DRIDGELINE_BUILD_TESTS=ON >/dev/null
cmake --build --preset release --target ridgeline
out="${1:-out/carton_box}"
./build/release/ridgeline run campaigns/specs/carton_box.json --out "$out" --force
