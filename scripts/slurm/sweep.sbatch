#!/usr/bin/env bash
# One shard of a campaign per task of a Slurm job array: `asv sweep` reads its
# shard from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT (and
# SLURM_ARRAY_TASK_MIN), so an array of N tasks cuts the campaign into N shards.
# Resumable: resubmitting the array redoes only the runs without a complete report.
# Usage (submit.sh does this and the dependent merge):
#   ASV=/path/to/asv sbatch --array=0-$((N-1)) scripts/slurm/sweep.sbatch CAMPAIGN.yaml DIR
# DIR must be on a file system every node shares. Each task runs
# SLURM_CPUS_PER_TASK runs at a time (--jobs).
#SBATCH --job-name=asv-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=asv-sweep-%A_%a.out
set -euo pipefail
: "${1:?usage: sbatch --array=0-(N-1) sweep.sbatch CAMPAIGN.yaml DIR}" "${2:?DIR missing}"
export LP_NUM_THREADS=${LP_NUM_THREADS:-1}
exec "${ASV:-asv}" sweep "$1" --out "$2" --jobs "${SLURM_CPUS_PER_TASK:-1}"
