#!/usr/bin/env bash
# End-to-end test of Ridgeline on a real Slurm cluster: installs Debian's
# slurm-wlm and munge if missing, starts a single-node cluster on this
# machine (loopback only), and checks that
#   1. a 3-task job array and its dependent merge job give a merged
#      campaign byte-identical to a local unsharded run;
#   2. a shard task killed with SIGKILL makes the dependent merge job
#      never run, `ridgeline merge` refuses the incomplete shards and names
#      the missing flights, and re-running that one shard (it resumes)
#      then merging gives the same byte-identical result;
#   3. a 2-task array of `estimate` shards sharing one directory gives the
#      records and estimate.json of a local unsharded estimate, byte for byte.
# Fails (never skips) when Slurm cannot be started, saying why.
# Usage: deploy/slurm/e2e-test.sh [RIDGELINE_BINARY]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
ridgeline="$(realpath "${1:-$root/build/release/ridgeline}")"
passed=0
failed=0
pass() { echo "slurm-e2e: PASS $* (${SECONDS}s)"; passed=$((passed + 1)); }
fail() { echo "slurm-e2e: FAIL $* (${SECONDS}s)"; failed=$((failed + 1)); }
finish() {
  echo "slurm-e2e: $passed passed, $failed failed"
  [ "$failed" -eq 0 ]
}

[ -x "$ridgeline" ] || { echo "slurm-e2e: no ridgeline binary at $ridgeline (build first)" >&2; exit 1; }
missing=()
for package in slurm-wlm munge; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "slurm-e2e: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

work="$(mktemp -d /tmp/ridgeline-slurm-e2e.XXXXXX)"
started_munge=0
pgrep -x munged >/dev/null || started_munge=1
cleanup() {
  scontrol shutdown >/dev/null 2>&1 || true
  sleep 1
  [ -f "$work/cluster/slurmd.pid" ] && kill "$(cat "$work/cluster/slurmd.pid")" 2>/dev/null || true
  [ -f "$work/cluster/slurmctld.pid" ] && kill "$(cat "$work/cluster/slurmctld.pid")" 2>/dev/null || true
  [ "$started_munge" -eq 1 ] && pkill -x munged 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

if ! conf_line="$("$here/start-local-cluster.sh" "$work/cluster")"; then
  echo "slurm-e2e: FAIL Slurm could not be started (see the messages above)"
  failed=1
  finish
  exit 1
fi
export "${conf_line?}"
echo "slurm-e2e: cluster up ($SLURM_CONF)"

# A small campaign: the carton box, two variants, 24 flights each, one gate.
spec="$work/campaign.json"
python3 - "$root/campaigns/specs/carton_box.json" "$spec" <<'PY'
import json, sys
spec = json.load(open(sys.argv[1]))
spec["name"] = "slurm_e2e"
spec["flights"] = 24
spec["variants"] = {name: spec["variants"][name] for name in ("pid", "cascade")}
# The merge job runs the gates; one that 24 crash-free flights decide.
spec["gates"] = [{"name": "crash rate", "metric": "crash", "statistic": "rate",
                  "comparison": "<=", "threshold": 0.5, "confidence": 0.9}]
json.dump(spec, open(sys.argv[2], "w"), indent=2)
PY

"$ridgeline" run "$spec" --out "$work/local" --threads 2 --no-progress >/dev/null

# Waits until job $1 leaves the queue; prints its final state.
wait_job() {
  local job="$1" deadline=$((SECONDS + 300)) state
  while [ $SECONDS -lt $deadline ]; do
    state="$(scontrol show job "$job" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | sort -u | tr '\n' ' ')"
    case "$state" in
      *PENDING*|*RUNNING*|*CONFIGURING*|*COMPLETING*|"") sleep 0.5 ;;
      *) echo "$state"; return 0 ;;
    esac
  done
  echo "TIMEOUT"
}

same_as_local() {
  if diff -r "$work/local" "$1" >"$work/diff.txt"; then return 0; fi
  head -n 20 "$work/diff.txt"
  return 1
}

# 1. Array + dependent merge, through the user-facing submit script.
export RIDGELINE="$ridgeline"
submitted="$("$here/submit-campaign.sh" "$spec" "$work/run1" 3 2)"
array_job="$(sed -n 's/.*array=\([0-9]*\).*/\1/p' <<<"$submitted")"
merge_job="$(sed -n 's/.*merge=\([0-9]*\).*/\1/p' <<<"$submitted")"
if [ -z "$array_job" ] || [ -z "$merge_job" ]; then
  fail "submit-campaign.sh did not submit: $submitted"
  finish
  exit 1
fi
echo "slurm-e2e: submitted array $array_job and merge $merge_job"
array_state="$(wait_job "$array_job")"
merge_state="$(wait_job "$merge_job")"
if [ "$merge_state" = "COMPLETED " ] && same_as_local "$work/run1/merged"; then
  pass "3-task array + afterok merge equals the unsharded run byte for byte (array: $array_state)"
else
  fail "array $array_state / merge $merge_state, or merged differs from the local run"
  tail -n 20 "$work"/run1/logs/*.log || true
fi

# 2. A shard killed mid-way.
export RIDGELINE="$ridgeline" RIDGELINE_SPEC="$spec" RIDGELINE_OUT="$work/run2" RIDGELINE_SHARDS=3
mkdir -p "$work/run2/logs" "$work/run2/shards"
array_job="$(sbatch --parsable --export=ALL --array=0-2 --output="$work/run2/logs/shard-%a.log" "$here/campaign-shard.sbatch")"
merge_job="$(sbatch --parsable --export=ALL --dependency="afterok:$array_job" --kill-on-invalid-dep=yes \
  --output="$work/run2/logs/merge.log" "$here/campaign-merge.sbatch")"
killed=0
for _ in $(seq 1 600); do
  if [ -n "$(ls "$work/run2/shards/1/flights"/*/* 2>/dev/null | head -n 1)" ]; then
    scancel --signal=KILL --full "${array_job}_1" && killed=1
    break
  fi
  sleep 0.05
done
wait_job "$array_job" >/dev/null
merge_state="$(wait_job "$merge_job")"
if [ "$killed" -eq 1 ] && [ "$merge_state" != "COMPLETED " ]; then
  pass "killing shard 1 (SIGKILL) kept the dependent merge from running ($merge_state)"
else
  fail "kill sent: $killed; merge state after the kill: $merge_state"
fi
set +e
"$ridgeline" merge "$work"/run2/shards/* --out "$work/run2/premature" >"$work/premature.txt" 2>&1
premature=$?
set -e
if [ "$premature" -ne 0 ] && grep -qi "missing" "$work/premature.txt"; then
  pass "merge of the incomplete shards refused (exit $premature): $(grep -i -m1 missing "$work/premature.txt")"
else
  fail "merge of incomplete shards exited $premature: $(head -c 300 "$work/premature.txt")"
fi
rerun_job="$(sbatch --parsable --export=ALL --array=1 --output="$work/run2/logs/shard-%a.log" "$here/campaign-shard.sbatch")"
merge_job="$(sbatch --parsable --export=ALL --dependency="afterok:$rerun_job" --kill-on-invalid-dep=yes \
  --output="$work/run2/logs/merge.log" "$here/campaign-merge.sbatch")"
wait_job "$rerun_job" >/dev/null
merge_state="$(wait_job "$merge_job")"
if [ "$merge_state" = "COMPLETED " ] && same_as_local "$work/run2/merged"; then
  pass "re-run of shard 1 resumed; merged result equals the unsharded run byte for byte"
else
  fail "after re-running shard 1: merge $merge_state, or merged differs"
  tail -n 20 "$work"/run2/logs/*.log || true
fi

# 3. A rare-event estimate sharded over a 2-task array into one shared directory.
estimate_args="--variant cascade --requirement floor_breach --budget 300 --batch 100"
# shellcheck disable=SC2086
"$ridgeline" estimate "$root/tests/campaigns/data/rare_flat.json" --out "$work/estimate-local" --no-progress \
  $estimate_args >/dev/null
export RIDGELINE_SPEC="$root/tests/campaigns/data/rare_flat.json" RIDGELINE_OUT="$work/estimate-shared" \
  RIDGELINE_ESTIMATE_ARGS="$estimate_args"
mkdir -p "$work/estimate-logs"
estimate_job="$(sbatch --parsable --export=ALL --array=0-1 --output="$work/estimate-logs/shard-%a.log" \
  "$here/estimate-shard.sbatch")"
estimate_state="$(wait_job "$estimate_job")"
if [ "$estimate_state" = "COMPLETED " ] && diff -r "$work/estimate-local" "$work/estimate-shared" >"$work/diff.txt" &&
  grep -q "by the other shards; this is shard 0/2" "$work/estimate-logs/shard-0.log" &&
  grep -q "by the other shards; this is shard 1/2" "$work/estimate-logs/shard-1.log"; then
  pass "2-task estimate array sharing one directory equals the unsharded estimate byte for byte"
else
  fail "estimate array $estimate_state, or its directory differs from the local estimate"
  head -n 20 "$work/diff.txt" || true
  tail -n 20 "$work"/estimate-logs/*.log || true
fi
finish
