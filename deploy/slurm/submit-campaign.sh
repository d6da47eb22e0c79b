#!/usr/bin/env bash
# Submits a Ridgeline campaign to Slurm: a job array of N shard tasks (at
# most T running at once) and a merge job that depends on all of them.
# Usage: deploy/slurm/submit-campaign.sh SPEC OUT N [T]
# Prints the array and merge job ids. Environment: RIDGELINE (binary,
# default build/release/ridgeline), extra sbatch options in SBATCH_OPTIONS.
set -euo pipefail
spec="$(realpath "${1:?usage: submit-campaign.sh SPEC OUT N [T]}")"
out="$(realpath -m "${2:?}")"
shards="${3:?}"
throttle="${4:-$shards}"
here="$(cd "$(dirname "$0")" && pwd)"
ridgeline="$(realpath "${RIDGELINE:-$here/../../build/release/ridgeline}")"
"$ridgeline" validate "$spec" >/dev/null
mkdir -p "$out/logs" "$out/shards"
export RIDGELINE="$ridgeline" RIDGELINE_SPEC="$spec" RIDGELINE_OUT="$out" RIDGELINE_SHARDS="$shards"
# shellcheck disable=SC2086
array_job=$(sbatch --parsable ${SBATCH_OPTIONS:-} --export=ALL --array="0-$((shards - 1))%$throttle" \
  --output="$out/logs/shard-%a.log" "$here/campaign-shard.sbatch")
# shellcheck disable=SC2086
merge_job=$(sbatch --parsable ${SBATCH_OPTIONS:-} --export=ALL --dependency="afterok:$array_job" \
  --kill-on-invalid-dep=yes --output="$out/logs/merge.log" "$here/campaign-merge.sbatch")
echo "array=$array_job merge=$merge_job"
