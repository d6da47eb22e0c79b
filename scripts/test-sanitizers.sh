#!/usr/bin/env bash
# The test suite under sanitizers (clang 14; docs/reliability.md):
#   scripts/test-sanitizers.sh asan   whole ctest suite, AddressSanitizer + UBSan (+ LeakSanitizer)
#   scripts/test-sanitizers.sh tsan   the parallel campaign runner under ThreadSanitizer,
#                                     against a TSan-instrumented TBB (scripts/build-tbb-tsan.sh)
#   scripts/test-sanitizers.sh        both
# The asan build (build/asan) is shared with the fuzzers (scripts/fuzz-smoke.sh).
# Any sanitizer report fails the test that triggered it (halt_on_error; the
# ridgeline subprocesses the tests start inherit the options).
# JOBS=N sets the build and test jobs (default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${JOBS:-2}"
modes=("$@")
[ ${#modes[@]} -gt 0 ] || modes=(asan tsan)
for mode in "${modes[@]}"; do
  start=$(date +%s)
  case "$mode" in
    asan)
      cmake --preset asan -DRIDGELINE_BUILD_TESTS=ON > /dev/null
      cmake --build --preset asan -j "$jobs"
      ctest --preset asan -j "$jobs" | tee build/asan/ctest-asan.log | tail -n 25
      ;;
    tsan)
      JOBS="$jobs" scripts/build-tbb-tsan.sh
      cmake --preset tsan -DRIDGELINE_BUILD_TESTS=ON > /dev/null
      cmake --build --preset tsan -j "$jobs"
      ctest --preset tsan -j "$jobs" | tee build/tsan/ctest-tsan.log | tail -n 25
      ;;
    *) echo "usage: $0 [asan|tsan]..." >&2; exit 64 ;;
  esac
  echo "sanitizers: $mode clean ($(( $(date +%s) - start )) s)"
done
