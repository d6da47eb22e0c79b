#!/usr/bin/env bash
# CI fuzz smoke: every libFuzzer harness over its checked-in corpus plus 2,000
# mutated inputs (scripts/fuzz.sh --runs 2000). Fails on any crash or report.
set -euo pipefail
exec "$(dirname "$0")/fuzz.sh" --runs "${RIDGELINE_FUZZ_SMOKE_RUNS:-2000}" "$@"
