#!/usr/bin/env bash
# `make test-slurm`: the Slurm path for real on a one-node cluster
# (one-node-cluster.sh): the 2-scenario x 6-seed oracle campaign submitted as a
# 3-task job array plus the dependent merge (submit.sh, sbatch --wait), its
# summary compared with an unsharded sweep of the same campaign apart from the
# wall-clock metrics. Exit 0 pass, 1 fail, 77 skipped (no slurm-wlm / munge,
# not root).
# Usage: scripts/slurm/test-slurm.sh BUILD_DIR [WORK_DIR]
set -euo pipefail
BUILD_DIR=$(cd "${1:?usage: test-slurm.sh BUILD_DIR [WORK_DIR]}" && pwd)
ASV="$BUILD_DIR/app/asv"
[ -x "$ASV" ] || { echo "test-slurm: no program at $ASV (build it first)" >&2; exit 1; }
HERE=$(cd "$(dirname "$0")" && pwd)
for p in munged slurmctld slurmd sbatch; do
  command -v "$p" >/dev/null || { echo "test-slurm: SKIPPED: $p is missing (bash scripts/install-deps.sh slurm)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "test-slurm: SKIPPED: the one-node cluster needs root"; exit 77; }
KEEP=${2:-}
WORK=${2:-$(mktemp -d /tmp/asv_slurm.XXXXXX)}
mkdir -p "$WORK"
cleanup() { bash "$HERE/one-node-cluster.sh" stop "$WORK/cluster"; [ -n "$KEEP" ] || rm -rf "$WORK"; }
trap cleanup EXIT
cp "$HERE/../sweep/campaign-2x6.yaml" "$WORK/campaign.yaml"
eval "$(bash "$HERE/one-node-cluster.sh" start "$WORK/cluster")"
sinfo
start=$(date +%s)
ASV="$ASV" bash "$HERE/submit.sh" "$WORK/campaign.yaml" "$WORK/sweep" 3 "$WORK/summary" --wait
echo "test-slurm: array and merge done in $(( $(date +%s) - start )) s"
cat "$WORK"/asv-sweep-*.out | grep "finished" || true
[ -f "$WORK/summary/summary.json" ] || { echo "test-slurm: FAIL: no summary.json"; exit 1; }
n=$(ls "$WORK"/asv-sweep-*_*.out | wc -l)
[ "$n" -eq 3 ] || { echo "test-slurm: FAIL: $n array task outputs, expected 3"; exit 1; }
for i in 0 1 2; do
  grep -q "shard $i/3 (SLURM_ARRAY_TASK_ID)" "$WORK"/asv-sweep-*_*.out ||
    { echo "test-slurm: FAIL: no task ran shard $i/3 from the array variables"; exit 1; }
done
"$ASV" sweep "$WORK/campaign.yaml" --out "$WORK/whole" --jobs 2 2>/dev/null
"$ASV" sweep merge "$WORK/whole" --out "$WORK/sum_whole" 2>/dev/null
python3 "$HERE/../sweep/compare-summaries.py" "$WORK/sum_whole/summary.json" "$WORK/summary/summary.json" ||
  { echo "test-slurm: FAIL: the Slurm summary differs from the unsharded sweep"; exit 1; }
echo "test-slurm: PASS (3 array tasks + dependent merge; summary equal to the unsharded sweep)"
