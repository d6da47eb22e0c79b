#!/usr/bin/env bash
# Flightmare's quadrotor step, Quadrotor::run(cmd, 1 ms), side by side with
# Ridgeline's BM_BareDynamicsStep (README.md in this directory says what each includes).
#
#   benchmarks/peers/flightmare/compare.sh FLIGHTMARE_SRC RIDGELINE_FLIGHT_BENCHMARK [ROUNDS=3]
#
# FLIGHTMARE_SRC: a checkout of github.com/uzh-rpg/flightmare (measured at
#   d4218aedac18, 2023-05-15) or an extracted tree of it: the directory that holds
#   flightlib/ (flightlib/ itself is accepted too). Only flightlib/include and
#   flightlib/src are read; nothing is written there.
# RIDGELINE_FLIGHT_BENCHMARK: build/release/benchmarks/flight_benchmark.
#
# Builds bench.cc with flightlib's sources twice, -O3 -march=native and -O3 (both
# -std=c++17 -DNDEBUG), into $BUILD_DIR (default: a temporary directory, removed at
# exit), then runs ROUNDS rounds of: Flightmare -O3 -march=native, Flightmare -O3,
# Ridgeline BM_BareDynamicsStep, one after the other, and prints the median table and
# the ratio of Flightmare's time per step to Ridgeline's.
#
# Environment: CXX (default g++), EIGEN3_INCLUDE_DIR (default /usr/include/eigen3),
# BUILD_DIR (kept, with the raw outputs, when given).
set -euo pipefail

usage="usage: $0 FLIGHTMARE_SRC RIDGELINE_FLIGHT_BENCHMARK [ROUNDS=3]"
[[ $# -ge 2 && $# -le 3 ]] || { echo "$usage" >&2; exit 64; }
SRC=$1
BIN=$2
ROUNDS=${3:-3}
[[ $ROUNDS =~ ^[1-9][0-9]*$ ]] || { echo "ROUNDS must be a positive integer: $ROUNDS" >&2; exit 64; }
HERE=$(cd "$(dirname "$0")" && pwd)
CXX=${CXX:-g++}
EIGEN3_INCLUDE_DIR=${EIGEN3_INCLUDE_DIR:-/usr/include/eigen3}

if [[ -d $SRC/flightlib/include/flightlib ]]; then
  FL=$SRC/flightlib
elif [[ -d $SRC/include/flightlib ]]; then
  FL=$SRC
else
  echo "no flightlib/include/flightlib under $SRC: not a Flightmare tree" >&2
  exit 66
fi
FL=$(cd "$FL" && pwd)
[[ -x $BIN ]] || { echo "not executable: $BIN" >&2; exit 66; }
[[ -f $EIGEN3_INCLUDE_DIR/Eigen/Eigen ]] || { echo "no Eigen at $EIGEN3_INCLUDE_DIR (set EIGEN3_INCLUDE_DIR)" >&2; exit 66; }
command -v "$CXX" > /dev/null || { echo "no compiler $CXX (set CXX)" >&2; exit 69; }
command -v python3 > /dev/null || { echo "python3 is needed for the table" >&2; exit 69; }

if [[ -n ${BUILD_DIR:-} ]]; then
  mkdir -p "$BUILD_DIR"
  BUILD_DIR=$(cd "$BUILD_DIR" && pwd)
else
  BUILD_DIR=$(mktemp -d)
  trap 'rm -rf "$BUILD_DIR"' EXIT
fi

# The Flightmare commit: only when FLIGHTMARE_SRC is the top of a git checkout (an
# extracted tree inside some other repository must not report that repository's commit).
flightmare_commit() {
  local top
  top=$(git -C "$FL/.." rev-parse --show-toplevel 2> /dev/null) || top=
  if [[ -n $top && $(cd "$top" && pwd -P) == $(cd "$FL/.." && pwd -P) ]]; then
    git -C "$top" log -1 --format='%H (%cs)%d'
  else
    echo "unknown (not a git checkout; measured at d4218aedac18, 2023-05-15)"
  fi
}

# Flightmare includes <eigen3/Eigen/Eigen>: give it an eigen3/ directory wherever Eigen is.
mkdir -p "$BUILD_DIR/include"
ln -sfn "$EIGEN3_INCLUDE_DIR" "$BUILD_DIR/include/eigen3"

# The stand-ins in stub_include/ come first (see the headers: they replace nothing on the
# path of Quadrotor::run). -DEIGEN_STACK_ALLOCATION_LIMIT=1048576 as flightlib's own
# CMakeLists.txt sets it. Eigen as a system header, and flightlib's own sources without
# -Wall: their warnings are not ours to fix.
COMMON=(-std=c++17 -DNDEBUG -DEIGEN_STACK_ALLOCATION_LIMIT=1048576
  -I"$HERE/stub_include" -I"$FL/include" -isystem "$BUILD_DIR/include" -isystem "$EIGEN3_INCLUDE_DIR")
SOURCES=(common/command.cpp common/integrator_base.cpp common/integrator_euler.cpp common/integrator_rk4.cpp
  common/quad_state.cpp common/math.cpp common/logger.cpp common/parameter_base.cpp
  dynamics/dynamics_base.cpp dynamics/quadrotor_dynamics.cpp
  objects/object_base.cpp objects/quadrotor.cpp sensors/sensor_base.cpp sensors/imu.cpp)

for s in "${SOURCES[@]}"; do
  [[ -f $FL/src/$s ]] || { echo "missing $FL/src/$s: not a Flightmare tree this harness knows" >&2; exit 66; }
done

build() {  # name, flags...
  local name=$1 obj=$BUILD_DIR/obj/$1 objs=() s o
  shift
  mkdir -p "$obj"
  for s in "${SOURCES[@]}"; do
    o=$obj/${s//\//_}.o
    "$CXX" "$@" "${COMMON[@]}" -c "$FL/src/$s" -o "$o"
    objs+=("$o")
  done
  "$CXX" "$@" "${COMMON[@]}" -Wall -Wextra -c "$HERE/bench.cc" -o "$obj/bench.o"
  "$CXX" "$@" "$obj/bench.o" "${objs[@]}" -o "$BUILD_DIR/fm_bench_$name"
}

echo "# $(date -u '+%F %T UTC'), $(nproc) cpus, $(uname -m)"
echo "# flightmare: $FL, commit $(flightmare_commit)"
echo "# compiler: $("$CXX" --version | head -n 1)"
echo "# ridgeline: $BIN"
echo "# build dir: $BUILD_DIR"
echo "# building flightmare -O3 -march=native ..."
build native -O3 -march=native
echo "# building flightmare -O3 ..."
build nomarch -O3

RESULTS=$BUILD_DIR/results.tsv
: > "$RESULTS"
: > "$BUILD_DIR/ridgeline_bin_ids.txt"
# The Ridgeline binary may be rebuilt while this runs: record which one each round ran.
bin_id() { echo "$(sha256sum "$BIN" | cut -c1-12) mtime $(stat -c %y "$BIN" | cut -c1-19)"; }

fm_run() {  # label round
  local out=$BUILD_DIR/$1.r$2.txt
  "$BUILD_DIR/fm_bench_${1#fm_}" 2 5 > "$out"
  awk -v l="$1" -v r="$2" '/^MEDIAN/ {printf "%s\t%s\t%s\t%s\t%s\t%s\n", r, l, $3, $5, $7, $9}' "$out" >> "$RESULTS"
}

rl_run() {  # round
  local out=$BUILD_DIR/ridgeline.r$1.json
  echo "$1 $(bin_id)" >> "$BUILD_DIR/ridgeline_bin_ids.txt"
  "$BIN" --benchmark_filter=BM_BareDynamicsStep --benchmark_min_time=1 \
    --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
    --benchmark_out="$out" --benchmark_out_format=json > "$BUILD_DIR/ridgeline.r$1.txt" 2>&1
  python3 - "$out" "$1" >> "$RESULTS" << 'PY'
import json, sys
d = json.load(open(sys.argv[1]))
for b in d["benchmarks"]:
    if b.get("aggregate_name") == "median" and b["run_name"] == "BM_BareDynamicsStep":
        scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]
        rt, ct = b["real_time"] * scale, b["cpu_time"] * scale
        print(f"{sys.argv[2]}\tridgeline\t{rt:.3f}\t{1e3/rt:.4f}\t{ct:.3f}\t{1e3/ct:.4f}")
PY
}

echo "# uptime before: $(uptime)"
for r in $(seq 1 "$ROUNDS"); do
  echo "# round $r/$ROUNDS: flightmare -O3 -march=native ..."
  fm_run fm_native "$r"
  echo "# round $r/$ROUNDS: flightmare -O3 ..."
  fm_run fm_nomarch "$r"
  echo "# round $r/$ROUNDS: ridgeline BM_BareDynamicsStep ..."
  rl_run "$r"
done
echo "# uptime after:  $(uptime)"
echo "# ridgeline binary per round: $(tr '\n' ';' < "$BUILD_DIR/ridgeline_bin_ids.txt")"
if [[ $(cut -d' ' -f2- "$BUILD_DIR/ridgeline_bin_ids.txt" | sort -u | wc -l) -gt 1 ]]; then
  echo "# WARNING: the Ridgeline binary changed between rounds; its rounds are not comparable" >&2
fi
echo
python3 - "$RESULTS" << 'PY'
import sys, statistics as st
rows = [l.split("\t") for l in open(sys.argv[1]).read().split("\n") if l]
names = {"fm_native": "Flightmare run(cmd,1ms) -O3 -march=native (float)",
         "fm_nomarch": "Flightmare run(cmd,1ms) -O3 (float)",
         "ridgeline": "Ridgeline BM_BareDynamicsStep (double)"}
print(f"{'':52s} {'round medians, wall ns/step':>30s} | {'median of rounds':>36s}")
print(f"{'':52s} {'':>30s} | {'wall ns':>8s} {'M/s':>7s} {'cpu ns':>8s} {'M/s':>7s}")
for key, label in names.items():
    rs = [r for r in rows if r[1] == key]
    if not rs:
        continue
    w = [float(r[2]) for r in rs]
    c = [float(r[4]) for r in rs]
    mw, mc = st.median(w), st.median(c)
    per = " ".join(f"{x:8.1f}" for x in w)
    print(f"{label:52s} {per:>30s} | {mw:8.1f} {1e3/mw:7.3f} {mc:8.1f} {1e3/mc:7.3f}")
rl = [float(r[2]) for r in rows if r[1] == "ridgeline"]
if rl:
    for key, label in (("fm_native", "-O3 -march=native"), ("fm_nomarch", "-O3")):
        fm = [float(r[2]) for r in rows if r[1] == key]
        if fm:
            print(f"ratio Flightmare ({label}) / Ridgeline, wall ns/step, median of rounds: "
                  f"{st.median(fm) / st.median(rl):.2f}")
PY
