#!/usr/bin/env bash
# Merges the shards of a Ridgeline campaign and runs its gates. Submitted
# with --dependency=afterok on the shard array, so it starts only when
# every shard task succeeded; `ridgeline merge` still checks that every
# flight index is present exactly once and refuses otherwise.
#SBATCH --job-name=ridgeline-merge
#SBATCH --cpus-per-task=1
set -euo pipefail
: "${RIDGELINE:?path to the ridgeline binary}"
: "${RIDGELINE_OUT:?campaign output directory}"
shopt -s nullglob
shards=("$RIDGELINE_OUT"/shards/*)
[ ${#shards[@]} -gt 0 ] || { echo "campaign-merge: no shards under $RIDGELINE_OUT/shards" >&2; exit 65; }
"$RIDGELINE" merge "${shards[@]}" --out "$RIDGELINE_OUT/merged" --force
if [ "${RIDGELINE_GATES:-1}" = 1 ]; then
  mkdir -p "$RIDGELINE_OUT/gates"
  "$RIDGELINE" gate "$RIDGELINE_OUT/merged" --force --junit "$RIDGELINE_OUT/gates/junit.xml" \
    --markdown "$RIDGELINE_OUT/gates/summary.md"
fi
