#!/usr/bin/env bash
# GNU parallel as the engine of a campaign (README, "Campaigns"): a 2-scenario x
# 6-seed campaign run unsharded and as 3 shards through `parallel --sshlogin`
# (the local host ':' stands for the hosts of a cluster that share a file
# system), both merged and compared apart from the wall-clock metrics; then one
# shard killed midway (its whole process group, as a scheduler does) and rerun:
# the rerun must redo exactly the runs without a complete report and leave the
# others' files untouched, and the merge must still equal the unsharded one.
# Usage: scripts/sweep/test-parallel.sh BUILD_DIR [WORK_DIR]
# Exit 0 pass, 1 fail, 77 skipped (no GNU parallel: scripts/install-deps.sh).
set -euo pipefail
BUILD_DIR=$(cd "${1:?usage: test-parallel.sh BUILD_DIR [WORK_DIR]}" && pwd)
ASV="$BUILD_DIR/app/asv"
[ -x "$ASV" ] || { echo "test-parallel: no program at $ASV (build it first)" >&2; exit 1; }
if ! command -v parallel >/dev/null || ! parallel --version 2>/dev/null | grep -q "GNU parallel"; then
  echo "test-parallel: SKIPPED: GNU parallel is not installed (bash scripts/install-deps.sh installs it)"
  exit 77
fi
WORK=${2:-$(mktemp -d /tmp/asv_sweep_parallel.XXXXXX)}
mkdir -p "$WORK"
[ -z "${2:-}" ] && trap 'rm -rf "$WORK"' EXIT
HERE=$(cd "$(dirname "$0")" && pwd)
export LP_NUM_THREADS=1
cp "$HERE/campaign-2x6.yaml" "$WORK/campaign.yaml"
fail() { echo "test-parallel: FAIL: $*" >&2; exit 1; }
trap 'echo "test-parallel: FAIL: line $LINENO: $BASH_COMMAND" >&2' ERR

start=$(date +%s)
"$ASV" sweep "$WORK/campaign.yaml" --out "$WORK/whole" --jobs 2 2> "$WORK/whole.log" || fail "unsharded sweep (see $WORK/whole.log)"
t_whole=$(( $(date +%s) - start ))

start=$(date +%s)
parallel --sshlogin 3/: --halt now,fail=1 \
  "$ASV" sweep "$WORK/campaign.yaml" --out "$WORK/sharded" --shard {}/3 '2>' "$WORK/shard{}.log" ::: 0 1 2 ||
  fail "a shard failed under parallel (see $WORK/shard*.log)"
t_sharded=$(( $(date +%s) - start ))
"$ASV" sweep merge "$WORK/whole" --out "$WORK/sum_whole" 2>/dev/null || fail "merge of the unsharded sweep"
"$ASV" sweep merge "$WORK/sharded" --out "$WORK/sum_sharded" 2>/dev/null || fail "merge of the shards"
python3 "$HERE/compare-summaries.py" "$WORK/sum_whole/summary.json" "$WORK/sum_sharded/summary.json" ||
  fail "the merged shards differ from the unsharded sweep"
echo "test-parallel: 12 runs unsharded in ${t_whole} s, as 3 shards under parallel in ${t_sharded} s; summaries equal"

# A shard killed midway: shard 1 of 3 alone, one run at a time, killed once it
# has finished at least one run and started another.
K="$WORK/killed"
setsid "$ASV" sweep "$WORK/campaign.yaml" --out "$K" --shard 1/3 2> "$WORK/killed1.log" &
pid=$!
for _ in $(seq 1 600); do
  # Complete runs only: a staging folder (.<id>.tmp-<pid>) holds a report.json before its rename.
  done_runs=$( (cd "$K" 2>/dev/null && ls -d -- */report.json 2>/dev/null || true) | wc -l)
  staging=$( (find "$K" -mindepth 1 -maxdepth 1 -name '.*.tmp-*' 2>/dev/null || true) | wc -l)
  [ "$done_runs" -ge 1 ] && [ "$staging" -ge 1 ] && break
  sleep 0.05
done
kill -KILL -- "-$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
before=$(cd "$K" && ls -d -- */report.json | sort)
n_before=$(echo "$before" | grep -c report.json || true)
n_shard=$(sed -n 's/.*shard 1\/3 ([^)]*): \([0-9]*\) of the campaign.*/\1/p' "$WORK/killed1.log" | head -1)
[ "$n_before" -ge 1 ] && [ "$n_before" -lt "$n_shard" ] || fail "the kill did not land midway ($n_before of $n_shard runs done)"
sums_before=$(cd "$K" && echo "$before" | xargs md5sum)
"$ASV" sweep "$WORK/campaign.yaml" --out "$K" --shard 1/3 2> "$WORK/killed2.log" || fail "rerun of the killed shard"
grep -q "$n_before complete already, $((n_shard - n_before)) to run" "$WORK/killed2.log" ||
  fail "the rerun did not redo exactly the $((n_shard - n_before)) unfinished runs: $(head -1 "$WORK/killed2.log")"
[ "$(cd "$K" && echo "$before" | xargs md5sum)" = "$sums_before" ] || fail "the rerun rewrote a complete run"
[ -z "$(find "$K" -mindepth 1 -maxdepth 1 -name '.*.tmp-*')" ] || fail "a staging folder is left after the rerun"
for i in 0 2; do "$ASV" sweep "$WORK/campaign.yaml" --out "$K" --shard $i/3 2>/dev/null || fail "shard $i into $K"; done
"$ASV" sweep merge "$K" --out "$WORK/sum_killed" 2>/dev/null || fail "merge after the kill"
python3 "$HERE/compare-summaries.py" "$WORK/sum_whole/summary.json" "$WORK/sum_killed/summary.json" ||
  fail "the summary after a kill and rerun differs from the unsharded sweep"
echo "test-parallel: shard 1/3 killed after $n_before of its $n_shard runs; the rerun redid $((n_shard - n_before)); summary equal"
echo "test-parallel: PASS"
