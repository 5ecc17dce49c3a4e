#!/usr/bin/env bash
# The merge after a campaign's job array (submit.sh submits it with
# --dependency=afterany:<array job>, so a summary is written, listing the runs
# without a report, even when a task failed).
# Usage: ASV=/path/to/asv sbatch --dependency=afterany:JOBID scripts/slurm/merge.sbatch DIR SUMMARY
#SBATCH --job-name=asv-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=asv-merge-%j.out
set -euo pipefail
: "${1:?usage: merge.sbatch DIR SUMMARY}" "${2:?SUMMARY missing}"
exec "${ASV:-asv}" sweep merge "$1" --out "$2" --force
