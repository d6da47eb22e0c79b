#!/usr/bin/env bash
# Installs what is missing, builds Ridgeline with its tests, and runs them.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset release -DRIDGELINE_BUILD_TESTS=ON >/dev/null
cmake --build --preset release
ctest --preset release
