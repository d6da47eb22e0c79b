#!/usr/bin/env bash
# One shard of a Ridgeline rare-event estimate, as one task of a Slurm job
# array. Every task writes the same shared directory RIDGELINE_OUT (a file
# system all nodes see): task I of N flies the flights k = I (mod N) of each
# batch, reads the others' records as they appear, and every task ends with
# the same estimate.json. A re-run of a task rejoins the directory.
#   RIDGELINE_ESTIMATE_ARGS: the rest of the command line, e.g.
#     "--variant cascade --requirement floor_breach --budget 10000"
#SBATCH --job-name=ridgeline-estimate
#SBATCH --cpus-per-task=1
#SBATCH --requeue
#SBATCH --open-mode=append
set -euo pipefail
: "${RIDGELINE:?path to the ridgeline binary}"
: "${RIDGELINE_SPEC:?campaign spec}"
: "${RIDGELINE_OUT:?shared output directory}"
: "${RIDGELINE_ESTIMATE_ARGS:?variant, requirement and options of the estimate}"
: "${SLURM_ARRAY_TASK_ID:?not running as an array task}"
# shellcheck disable=SC2086  # the options are words
exec "$RIDGELINE" estimate "$RIDGELINE_SPEC" --out "$RIDGELINE_OUT" --no-progress \
  --threads "${SLURM_CPUS_PER_TASK:-1}" $RIDGELINE_ESTIMATE_ARGS
