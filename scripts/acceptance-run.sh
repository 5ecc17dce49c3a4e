#!/usr/bin/env bash
# Issue 7 acceptance matrix (the long version of tests/closed_loop_run_test.cc):
# every catalogue scenario with --perception oracle --pose mocap for seeds 1 2 3,
# the vision scenarios with --perception vision --pose vo, and the pop-ups.
# Prints one line per run (status, Te, Lp, Nr, brakes, escapes, collisions,
# realtime factor) from each report.json. Usage: scripts/acceptance-run.sh [BUILD_DIR] [OUT]
set -uo pipefail
BUILD_DIR=${1:-build}
OUT=${2:-out/acceptance}
ASV="$BUILD_DIR/app/asv"
export LP_NUM_THREADS=${LP_NUM_THREADS:-1}
mkdir -p "$OUT"
fails=0
row() {
  local dir=$1
  python3 - "$dir/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print(f"{r['scenario']:<22} seed {r['seed']} {r['perception']:>6}/{r['pose']:<5} "
      f"{'OK  ' if r['success'] else 'FAIL'} Te {r['te_s']:7.1f} s  Lp {r['lp_m']:6.1f} m  Nr {r['nr']:2d}  "
      f"brake {r['n_brake']}  escape {r['n_escape']}  coll {r['collisions']}  "
      f"clear {r['min_clearance_m'] if r['min_clearance_m'] is not None else float('nan'):.2f} m  x{r['realtime_factor']:.1f}  {r['status']}")
PY
}
run() {
  local sc=$1 seed=$2 per=$3 pose=$4
  local dir="$OUT/$sc-$per-$pose-$seed"
  "$ASV" run "$sc" --seed "$seed" --perception "$per" --pose "$pose" --out "$dir" --quiet
  local rc=$?
  if [ -f "$dir/report.json" ]; then row "$dir"; else echo "$sc seed $seed: no report (exit $rc)"; fi
  [ $rc -eq 0 ] || fails=$((fails + 1))
}
SCENARIOS=$("$ASV" scenarios | awk '{print $1}' | grep -v popup)
for sc in $SCENARIOS; do
  for seed in 1 2 3; do run "$sc" "$seed" oracle mocap; done
done
for sc in indoor-popup-brake indoor-popup-escape indoor-popup-replan; do run "$sc" 1 oracle mocap; done
for sc in indoor-test1 indoor-test2 wall-vi; do
  for seed in 1 2 3; do run "$sc" "$seed" vision vo; done
done
echo "acceptance-run: $fails run(s) failed"
exit $((fails > 0))
