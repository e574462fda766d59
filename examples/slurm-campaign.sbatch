#!/usr/bin/env bash
# A touchdown campaign as a Slurm job array: one shard per array task, then
# one merge job that runs after every shard has finished.
#
#   sbatch --array=0-15 examples/slurm-campaign.sbatch            # 16 shards
#   sbatch --dependency=afterok:<array job id> --wrap \
#     "touchdown merge out/shards/*.csv --rows out/rows.csv --json -o out/summary.json"
#
# A task that failed or was cancelled is resubmitted alone, saying how many
# shards the run has (an array of one task would otherwise be a split of 1):
#
#   sbatch --array=2 --export=ALL,SHARDS=16 examples/slurm-campaign.sbatch
#
# Every task must see the same touchdown binary and campaign file (a shared
# file system, or a container image); the outputs go under out/ in the
# directory sbatch was run from (or --chdir). Shard I of N lands samples
# [I S / N, (I + 1) S / N); the merge checks that all of them are there once
# and names a shard that is missing. Tested end to end on a one-node Slurm
# 22.05 cluster by tests/slurm.rs (docs/guide/campaigns.md).
#SBATCH --job-name=touchdown-campaign
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
# Slurm opens the log before the script runs: in the working directory,
# which exists (a log under out/ would fail the task before out/ is made).
#SBATCH --output=%x-%A_%a.log
set -euo pipefail

CAMPAIGN=${CAMPAIGN:-dispersed-s2}   # a shipped name, or a campaign file
MODEL=${MODEL:-3d}
SAMPLES=${SAMPLES:-1000}
TOUCHDOWN=${TOUCHDOWN:-touchdown}
# SLURM_ARRAY_TASK_COUNT is set by Slurm >= 20.11 for --array jobs.
SHARDS=${SHARDS:-${SLURM_ARRAY_TASK_COUNT}}

mkdir -p out/shards
"$TOUCHDOWN" batch \
  --campaign "$CAMPAIGN" --model "$MODEL" --samples "$SAMPLES" \
  --threads "${SLURM_CPUS_PER_TASK:-2}" --quiet \
  --shard "${SLURM_ARRAY_TASK_ID}/${SHARDS}" \
  --rows "out/shards/shard-${SLURM_ARRAY_TASK_ID}.csv" \
  --json -o "out/shards/summary-${SLURM_ARRAY_TASK_ID}.json"
