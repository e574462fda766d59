#!/usr/bin/env bash
# A touchdown stability envelope as a Slurm job array: one shard of the
# grid's lines per array task, then one job that puts them back together.
#
#   sbatch --array=0-4 examples/slurm-envelope.sbatch             # 5 shards
#   sbatch --dependency=afterok:<array job id> --wrap \
#     "touchdown envelope --envelope slope-drift --merge out/envelope/lines-*.csv --json -o out/envelope.json"
#
# A failed task is resubmitted alone with its split named:
#
#   sbatch --array=2 --export=ALL,SHARDS=5 examples/slurm-envelope.sbatch
#
# The merge refuses lines of another envelope (grid, inputs, laws,
# iterations, vehicle, scenario, engine) and names a line that is missing.
# Tested end to end by tests/slurm.rs, as the campaign's array is.
#SBATCH --job-name=touchdown-envelope
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
#SBATCH --output=%x-%A_%a.log
set -euo pipefail

ENVELOPE=${ENVELOPE:-slope-drift}   # a shipped name, or an envelope file
TOUCHDOWN=${TOUCHDOWN:-touchdown}
SHARDS=${SHARDS:-${SLURM_ARRAY_TASK_COUNT}}

mkdir -p out/envelope
"$TOUCHDOWN" envelope \
  --envelope "$ENVELOPE" \
  --threads "${SLURM_CPUS_PER_TASK:-2}" --quiet \
  --shard "${SLURM_ARRAY_TASK_ID}/${SHARDS}" \
  --rows "out/envelope/lines-${SLURM_ARRAY_TASK_ID}.csv" \
  --json -o "out/envelope/part-${SLURM_ARRAY_TASK_ID}.json"
