#!/usr/bin/env bash
# Submits a campaign to Slurm: an array of SHARDS tasks (sweep.sbatch), then the
# merge (merge.sbatch) depending on the whole array. With --wait, waits for the
# merge to end (sbatch --wait) and exits with its code.
# Usage: scripts/slurm/submit.sh CAMPAIGN.yaml DIR SHARDS SUMMARY [--wait] [-- EXTRA SBATCH FLAGS]
# ASV names the asv program (default: asv on PATH); DIR and SUMMARY must be on a
# shared file system. Extra flags (a partition, an account) go to both sbatch calls.
set -euo pipefail
CAMPAIGN=${1:?usage: submit.sh CAMPAIGN.yaml DIR SHARDS SUMMARY [--wait] [-- SBATCH FLAGS]}
DIR=${2:?DIR missing} SHARDS=${3:?SHARDS missing} SUMMARY=${4:?SUMMARY missing}
shift 4
WAIT=()
if [ "${1:-}" = --wait ]; then WAIT=(--wait); shift; fi
[ "${1:-}" = -- ] && shift
case "$SHARDS" in '' | *[!0-9]* | 0) echo "submit.sh: SHARDS must be a positive integer, not '$SHARDS'" >&2; exit 2 ;; esac
HERE=$(cd "$(dirname "$0")" && pwd)
CAMPAIGN=$(realpath "$CAMPAIGN") DIR=$(realpath -m "$DIR") SUMMARY=$(realpath -m "$SUMMARY")
export ASV=${ASV:-$(command -v asv)}
array=$(sbatch --parsable "$@" --array=0-$((SHARDS - 1)) --chdir="$(dirname "$DIR")" \
  "$HERE/sweep.sbatch" "$CAMPAIGN" "$DIR")
array=${array%%;*}
echo "submit.sh: array job $array ($SHARDS shards of $CAMPAIGN into $DIR)"
merge=$(sbatch --parsable "$@" "${WAIT[@]}" --dependency=afterany:"$array" --chdir="$(dirname "$DIR")" \
  "$HERE/merge.sbatch" "$DIR" "$SUMMARY")
echo "submit.sh: merge job ${merge%%;*} -> $SUMMARY"
