#!/usr/bin/env bash
# Runs the libFuzzer harnesses of tests/fuzz (asan preset: clang, ASan + UBSan).
#   scripts/fuzz.sh [--runs N] [--seconds S] [TARGET...]
# TARGET: spec dem heightmap octomap record manifest (default: all). Each
# target runs N executions (default 1,000,000) one after another, starting
# from the checked-in corpus tests/fuzz/corpus/TARGET; new inputs go to
# build/asan/fuzz-corpus/TARGET, a crash to build/asan/fuzz-artifacts/.
# Prints executions and exec/s per target; exits non-zero on any crash, hang
# (-timeout 10 s per input), leak or sanitizer report. Inputs are at most 256 KiB
# for the JSON targets (spec, record, manifest) and libFuzzer's default (the
# largest seed) for the others.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=1000000
seconds=0
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(spec dem heightmap octomap record manifest)
if [ "${RIDGELINE_FUZZ_NO_BUILD:-0}" != 1 ]; then
  cmake --preset asan -DRIDGELINE_BUILD_TESTS=ON > /dev/null
  cmake --build --preset fuzz -j 2
fi
build=build/asan
mkdir -p "$build/fuzz-artifacts"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
printf '%-10s %12s %10s %8s %8s\n' target executions exec/s seconds corpus > "$build/fuzz-summary.txt"
failed=()
for target in "${targets[@]}"; do
  corpus="$build/fuzz-corpus/$target"
  mkdir -p "$corpus"
  log="$build/fuzz-$target.log"
  start=$(date +%s)
  limit=()
  [ "$seconds" = 0 ] || limit=(-max_total_time="$seconds")
  # JSON targets: long enough for the 100,000-level seeds (regression_deep_nesting.json)
  # to be read whole, far past limits::kMaxJsonDepth and kMaxEchoBytes.
  case "$target" in spec|record|manifest) limit+=(-max_len=262144) ;; esac
  if ! "$build/fuzz/${target}_fuzzer" -runs="$runs" "${limit[@]}" -timeout=10 -rss_limit_mb=2048 \
       -print_final_stats=1 -artifact_prefix="$build/fuzz-artifacts/${target}-" \
       "$corpus" "tests/fuzz/corpus/$target" > "$log" 2>&1; then
    grep -E -A 12 'ERROR|runtime error|what\(\)' "$log" | head -n 40
    echo "fuzz: $target FAILED (log $log, reproducer in $build/fuzz-artifacts/)" >&2
    failed+=("$target")
    continue
  fi
  elapsed=$(( $(date +%s) - start ))
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)
  files=$(find "$corpus" "tests/fuzz/corpus/$target" -type f | wc -l)
  printf '%-10s %12s %10s %8s %8s\n' "$target" "$executions" "$rate" "$elapsed" "$files" | tee -a "$build/fuzz-summary.txt"
done
cat "$build/fuzz-summary.txt"
if [ ${#failed[@]} -gt 0 ]; then echo "fuzz: FAILED: ${failed[*]}"; exit 1; fi
echo "fuzz: all ${#targets[@]} targets clean"
