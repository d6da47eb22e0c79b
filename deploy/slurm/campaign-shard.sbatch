#!/usr/bin/env bash
# One shard of a Ridgeline campaign, as one task of a Slurm job array.
# Submitted by deploy/slurm/submit-campaign.sh; each array index I of N
# flies the deterministic subset of flights `--shard I/N` and writes
# OUT/shards/I. A re-run of the same index resumes where it stopped.
#SBATCH --job-name=ridgeline-shard
#SBATCH --cpus-per-task=1
#SBATCH --requeue
#SBATCH --open-mode=append
set -euo pipefail
: "${RIDGELINE:?path to the ridgeline binary}"
: "${RIDGELINE_SPEC:?campaign spec}"
: "${RIDGELINE_OUT:?campaign output directory}"
index="${SLURM_ARRAY_TASK_ID:?not running as an array task}"
count="${RIDGELINE_SHARDS:-${SLURM_ARRAY_TASK_COUNT:?}}"
shard_dir="$RIDGELINE_OUT/shards/$index"
resume=()
[ -f "$shard_dir/manifest.json" ] && resume=(--resume)
exec "$RIDGELINE" run "$RIDGELINE_SPEC" --out "$shard_dir" --shard "$index/$count" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" "${resume[@]}"
