#!/usr/bin/env bash
# Static analysis of project code: clang-tidy 14 (.clang-tidy) and cppcheck
# 2.10 (scripts/cppcheck-suppressions.txt) over the translation units of the
# release build's compile_commands.json, 2 jobs each. Third-party headers are
# not analysed. Prints each tool's summary; exits 1 on any finding.
#   scripts/check-static.sh            # both tools
#   scripts/check-static.sh FILE.cc    # only these translation units
#   STATIC_TOOLS=cppcheck scripts/check-static.sh   # one tool (clang-tidy, cppcheck)
#   STATIC_SINCE=COMMIT scripts/check-static.sh      # only the translation units that
#       depend (ninja's recorded header dependencies of the release build) on a file
#       changed since COMMIT, committed or not; everything when the analysis set-up
#       (.clang-tidy, this script, the top-level CMake files, cmake/) changed or COMMIT is
#       not in the history; a changed DIR/CMakeLists.txt selects the translation units
#       under DIR/ (the flags of its targets).
#       CI runs clang-tidy this way from .ci/clang-tidy-clean-at, the commit of the
#       last full clean run (a full run takes about an hour of one core).
set -uo pipefail
cd "$(dirname "$0")/.."
build=build/release
jobs=${STATIC_JOBS:-2}
tools=${STATIC_TOOLS:-clang-tidy cppcheck}
if [ ! -f "$build/compile_commands.json" ] || [ CMakeLists.txt -nt "$build/compile_commands.json" ]; then
  cmake --preset release -DRIDGELINE_BUILD_TESTS=ON > /dev/null
fi
log_dir="$build/static-analysis"
rm -rf "$log_dir" && mkdir -p "$log_dir"

# Project translation units (not generated files, not third-party code).
if [ $# -gt 0 ]; then
  printf '%s\n' "$@" | sed "s|^|$PWD/|; s|^$PWD/$PWD|$PWD|" > "$log_dir/files.txt"
elif [ -n "${STATIC_SINCE:-}" ] && git cat-file -e "${STATIC_SINCE}^{commit}" 2>/dev/null; then
  { git diff --name-only "$STATIC_SINCE" HEAD; git diff --name-only HEAD; git ls-files --others --exclude-standard; } |
    sort -u > "$log_dir/changed.txt"
  ninja -C "$build" -t deps > "$log_dir/deps.txt"
  python3 - "$build" "$PWD" "$log_dir/changed.txt" "$log_dir/deps.txt" > "$log_dir/files.txt" <<'PY'
import json, os, re, sys
build, root, changed_path, deps_path = sys.argv[1:5]
changed = {line.strip() for line in open(changed_path) if line.strip()}
setup = re.compile(r"^(\.clang-tidy|scripts/check-static\.sh|CMakeLists\.txt|CMakePresets\.json|cmake/.*)$")
target_dirs = {path[: -len("CMakeLists.txt")] for path in changed if path.endswith("/CMakeLists.txt")}
entries = [e for e in json.load(open(os.path.join(build, "compile_commands.json")))
           if e["file"].startswith(root + "/") and "/build/" not in e["file"][len(root):]]
files = sorted({e["file"] for e in entries})
if any(setup.match(path) for path in changed):
    print("\n".join(files))
    sys.exit(0)
deps, current = {}, None
for line in open(deps_path):
    if not line.startswith(" ") and ": #deps" in line:
        current = line.split(": #deps")[0]
        deps[current] = set()
    elif line.strip() and current is not None:
        path = os.path.normpath(os.path.join(root, build, line.strip()))
        if path.startswith(root + "/"):
            deps[current].add(os.path.relpath(path, root))
selected = set()
for e in entries:
    match = re.search(r"\s-o\s+(\S+)", e.get("command", ""))
    output = e.get("output") or (match.group(1) if match else "")
    relative = os.path.relpath(e["file"], root)
    in_changed_target_dir = any(relative.startswith(directory) for directory in target_dirs)
    if relative in changed or deps.get(output, set()) & changed or output not in deps or in_changed_target_dir:
        selected.add(e["file"])
if selected:
    print("\n".join(sorted(selected)))
PY
  echo "static analysis: $(wc -l < "$log_dir/files.txt") translation units depend on files changed since ${STATIC_SINCE}"
else
  python3 - "$build/compile_commands.json" "$PWD" > "$log_dir/files.txt" <<'PY'
import json, sys
root = sys.argv[2] + "/"
files = sorted({e["file"] for e in json.load(open(sys.argv[1]))
                if e["file"].startswith(root) and "/build/" not in e["file"][len(root) - 1:]})
print("\n".join(files))
PY
fi
count=$(wc -l < "$log_dir/files.txt")
status=0

# --- clang-tidy ----------------------------------------------------------------
if [[ " $tools " == *" clang-tidy "* ]]; then
start=$(date +%s)
# -Wno-unknown-warning-option: the compile commands are GCC's (-Wno-restrict).
xargs -a "$log_dir/files.txt" -P "$jobs" -I{} sh -c \
  'clang-tidy-14 -p "$1" --quiet --extra-arg=-Wno-unknown-warning-option "$2" > "$3/tidy-$(basename "$2").log" 2>&1 || true' \
  _ "$build" {} "$log_dir"
cat "$log_dir"/tidy-*.log > "$log_dir/clang-tidy.log" 2>/dev/null || true
# One finding per "file:line:col: warning|error: ... [check]" line, de-duplicated (headers repeat per TU).
grep -E '^[^ ]+:[0-9]+:[0-9]+: (warning|error): .*\[[a-zA-Z0-9.,-]+\]$' "$log_dir/clang-tidy.log" | sort -u > "$log_dir/clang-tidy-findings.txt"
tidy_findings=$(wc -l < "$log_dir/clang-tidy-findings.txt")
cat "$log_dir/clang-tidy-findings.txt"
echo "clang-tidy: $tidy_findings findings in $count translation units ($(( $(date +%s) - start )) s; log $log_dir/clang-tidy.log)"
[ "$tidy_findings" -eq 0 ] || status=1
fi

# --- cppcheck ------------------------------------------------------------------
if [[ " $tools " == *" cppcheck "* ]]; then
start=$(date +%s)
cppcheck --quiet --std=c++20 --language=c++ -j "$jobs" \
  --enable=warning,performance,portability,style --inconclusive \
  --library=googletest --library=boost --library=posix \
  -I . -I "$build/generated" -D__GNUC__ -DRIDGELINE_SOURCE_DIR='"."' -DRIDGELINE_BINARY='"ridgeline"' \
  --suppressions-list=scripts/cppcheck-suppressions.txt --inline-suppr \
  --template='{file}:{line}:{column}: {severity}: {message} [{id}]' \
  --file-list="$log_dir/files.txt" 2> "$log_dir/cppcheck.log"
cppcheck_status=$?
grep -E '^[^ ]+:[0-9]+:[0-9]+: ' "$log_dir/cppcheck.log" | sort -u > "$log_dir/cppcheck-findings.txt"
cppcheck_findings=$(wc -l < "$log_dir/cppcheck-findings.txt")
cat "$log_dir/cppcheck-findings.txt"
echo "cppcheck: $cppcheck_findings findings in $count translation units ($(( $(date +%s) - start )) s; log $log_dir/cppcheck.log)"
[ "$cppcheck_findings" -eq 0 ] || status=1
if [ "$cppcheck_status" -ne 0 ]; then cat "$log_dir/cppcheck.log"; echo "cppcheck: failed to run (exit $cppcheck_status)"; status=1; fi
fi
exit $status
