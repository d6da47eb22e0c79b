#!/usr/bin/env bash
# Kill a running campaign with SIGKILL at 20 random moments, resume it with
# --resume each time, and check that the final directory equals an
# uninterrupted run's byte for byte (diff -r) with no flight lost or
# duplicated (docs/reliability.md, "Faults").
#
# Usage: kill_resume_test.sh RIDGELINE SOURCE_DIR WORK_DIR [KILLS] [SEED]
# The kill moments come from a generator seeded with SEED (default 9) and
# are printed, so a failure is reproduced by running the script again.
set -euo pipefail
ridgeline=$1
source_dir=$2
work=$3
kills=${4:-20}
seed=${5:-9}
spec="$source_dir/tests/campaigns/data/small_campaign.json"
flights=60      # per variant; 2 variants
variants=2
threads=2

rm -rf "$work"
mkdir -p "$work"
run() { "$ridgeline" run "$spec" --flights "$flights" --threads "$threads" --no-progress "$@"; }

# The uninterrupted reference, timed to scale the kill moments.
start=$(date +%s%N)
run --out "$work/reference" >"$work/reference.log"
reference_ms=$(( ($(date +%s%N) - start) / 1000000 ))
# Start-up: the wall time of a one-flight run (spec, CSV, manifest, first flight).
start=$(date +%s%N)
"$ridgeline" run "$spec" --flights 1 --variants pid --threads 1 --no-progress --out "$work/startup" >/dev/null
startup_ms=$(( ($(date +%s%N) - start) / 1000000 ))
echo "reference run: ${reference_ms} ms for $((flights * variants)) flights; start-up + 1 flight: ${startup_ms} ms"

# Kill moments, from Python's Mersenne Twister seeded with $seed. The machine's
# load changes during a run, so a moment is taken from an event of the attempt,
# not from its start alone: "s<t>" kills t seconds after the start (t uniform
# in the start-up time: spec, manifest, resume checks), "f<t>" kills t seconds
# after the attempt's first new record (t uniform in [0, 2 flight times]: mid-
# flight, mid-write). Half of each; 20 kills use about 20 x 2 flights of 120.
flight_ms=$(( reference_ms * threads / (flights * variants) ))
mapfile -t moments < <(python3 -c "
import random
r = random.Random($seed)
for _ in range($kills):
    if r.random() < 0.5: print('s%.3f' % (r.uniform(0, $startup_ms) / 1000.0))
    else: print('f%.3f' % (r.uniform(0, 2.0 * $flight_ms) / 1000.0))")
echo "kill moments (seed $seed; s = after start, f = after the first new record; seconds): ${moments[*]}"
count_records() { (find "$work/killed/flights" -name '[0-9]*.json' 2>/dev/null || true) | wc -l; }

landed=0
finished_early=0
progressed=0
records_before=0
for i in "${!moments[@]}"; do
  if [ "$i" -eq 0 ]; then args=(--out "$work/killed"); else args=(--out "$work/killed" --resume); fi
  # Started directly (not through `run`): $! must be ridgeline itself, not a subshell.
  "$ridgeline" run "$spec" --flights "$flights" --threads "$threads" --no-progress "${args[@]}" \
    >"$work/attempt_$i.log" 2>&1 &
  pid=$!
  moment=${moments[$i]}
  if [ "${moment:0:1}" = f ]; then
    # Wait (at most 60 s) for the attempt's first new record, then the delay.
    for _ in $(seq 12000); do
      [ "$(count_records)" -gt "$records_before" ] && break
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.005
    done
  fi
  sleep "${moment:1}"
  kill -KILL "$pid" 2>/dev/null || true
  code=0
  wait "$pid" 2>/dev/null || code=$?
  # 137 = killed by SIGKILL; 0 = it finished before its moment (a zombie
  # not yet reaped takes the signal without effect).
  if [ "$code" -eq 137 ]; then
    landed=$((landed + 1))
  elif [ "$code" -eq 0 ]; then
    finished_early=$((finished_early + 1))
  else
    echo "FAIL: attempt $i exited with $code"; cat "$work/attempt_$i.log"; exit 1
  fi
  records=$(count_records)
  if [ "$records" -lt "$records_before" ]; then
    echo "FAIL: records went from $records_before to $records after kill $i"
    exit 1
  fi
  [ "$records" -gt "$records_before" ] && progressed=$((progressed + 1))
  records_before=$records
  echo "kill $((i + 1)) at $moment: $records records on disk"
done
if pgrep -f -- "--out $work/killed" >/dev/null; then echo "FAIL: a killed run is still alive"; exit 1; fi
run --out "$work/killed" --resume >"$work/final.log"
echo "final resume: $(head -1 "$work/final.log")"

status=0
if ! diff -r "$work/reference" "$work/killed" >"$work/diff.txt"; then
  echo "FAIL: the resumed directory differs from the uninterrupted run:"
  head -20 "$work/diff.txt"
  status=1
fi
# No flight lost or duplicated: every (variant, index) exactly once, each
# record holding its own index, and nothing else in the flight folders.
python3 - "$work/killed" "$flights" <<'EOF' || status=1
import json, os, sys
root, flights = sys.argv[1], int(sys.argv[2])
manifest = json.load(open(os.path.join(root, "manifest.json")))
problems, count = [], 0
for variant in manifest["variants"]:
    folder = os.path.join(root, "flights", variant)
    names = sorted(os.listdir(folder))
    expected = ["%06d.json" % k for k in range(flights)]
    if names != expected:
        problems.append("%s: files %s, expected %06d.json..%06d.json" % (variant, names[:3] + ["..."], 0, flights - 1))
    for name in names:
        record = json.load(open(os.path.join(folder, name)))
        count += 1
        if record["flight"] != int(name[:6]) or record["variant"] != variant:
            problems.append("%s/%s holds flight %s of %s" % (variant, name, record["flight"], record["variant"]))
print("records: %d (expected %d), flight indices checked" % (count, flights * len(manifest["variants"])))
if count != flights * len(manifest["variants"]) or problems:
    print("FAIL: " + "; ".join(problems))
    sys.exit(1)
EOF
echo "kills: $landed landed while running ($progressed after new records were written, the others in start-up or mid-flight), $finished_early attempts finished before their kill moment"
if [ "$landed" -lt "$kills" ]; then
  echo "FAIL: only $landed of $kills kills hit a running campaign (the moments are too late for this machine)"
  status=1
fi
[ "$status" -eq 0 ] && echo "PASS: $landed SIGKILLs survived, 0 flights lost, 0 duplicated, byte-identical to the uninterrupted run"
exit "$status"
