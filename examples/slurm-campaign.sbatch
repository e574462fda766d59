#!/usr/bin/env bash
# A touchdown campaign as a Slurm job array: one shard per array task, then
# one merge job that runs after every shard has finished.
#
#   sbatch --array=0-15 examples/slurm-campaign.sbatch            # 16 shards
#   sbatch --dependency=afterok:<array job id> --wrap \
#     "touchdown merge out/shards/*.csv --rows out/rows.csv --json -o out/summary.json"
#
# Every task must see the same touchdown binary and campaign file (a shared
# file system, or a container image). Shard I of N lands samples
# [I S / N, (I + 1) S / N); the merge checks that all of them are there once.
#SBATCH --job-name=touchdown-campaign
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
#SBATCH --output=out/logs/%x-%A_%a.log
set -euo pipefail

CAMPAIGN=${CAMPAIGN:-campaigns/dispersed-s2.toml}
MODEL=${MODEL:-3d}
SAMPLES=${SAMPLES:-1000}
TOUCHDOWN=${TOUCHDOWN:-touchdown}

mkdir -p out/shards out/logs
# SLURM_ARRAY_TASK_COUNT is set by Slurm >= 20.11 for --array jobs.
"$TOUCHDOWN" batch \
  --campaign "$CAMPAIGN" --model "$MODEL" --samples "$SAMPLES" \
  --threads "${SLURM_CPUS_PER_TASK:-2}" --quiet \
  --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
  --rows "out/shards/shard-${SLURM_ARRAY_TASK_ID}.csv" \
  --json -o "out/shards/summary-${SLURM_ARRAY_TASK_ID}.json"
