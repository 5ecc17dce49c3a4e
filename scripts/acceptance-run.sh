#!/usr/bin/env bash
# The closed loop's acceptance matrix (the long version of tests/closed_loop_run_test.cc):
# every catalogue scenario with --perception oracle --pose mocap for seeds 1 2 3,
# the pop-ups, and the vision scenarios with --perception vision --pose vo.
# Prints one Markdown table row per run from its report.json (Tp, Tr, Te, Lp,
# Nr, brakes, escapes, collisions, min clearance, realtime factor, status).
# Usage: scripts/acceptance-run.sh [BUILD_DIR] [OUT] [oracle|popup|vision|all]
# Exit 0 when every run succeeded (and plant-LL replanned on every seed).
set -uo pipefail
BUILD_DIR=${1:-build}
OUT=${2:-out/acceptance}
PART=${3:-all}
ASV="$BUILD_DIR/app/asv"
[ -x "$ASV" ] || { echo "acceptance-run: no program at $ASV (build it first)" >&2; exit 2; }
export LP_NUM_THREADS=${LP_NUM_THREADS:-1}
mkdir -p "$OUT"
fails=0
row() {
  python3 - "$1/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
clear = r.get('min_clearance_m')
clear = float('nan') if clear is None else clear
print(f"| {r['scenario']} | {r['seed']} | {r['perception']}/{r['pose']} | {'ok' if r['success'] else 'FAIL'} | "
      f"{r['tp_s']:.3f} | {r['tr_s']:.3f} | {r['te_s']:.1f} | {r['lp_m']:.1f} | {r['nr']} | {r['n_brake']} | "
      f"{r['n_escape']} | {r['collisions']} | {clear:.2f} | {r['wall_s']:.1f} | {r['realtime_factor']:.1f} | {r['status']} |")
PY
}
run() {
  local sc=$1 seed=$2 per=$3 pose=$4
  local dir="$OUT/$sc-$per-$pose-$seed"
  rm -rf "$dir"
  "$ASV" run "$sc" --seed "$seed" --perception "$per" --pose "$pose" --out "$dir" --force --quiet >/dev/null
  local rc=$?
  if [ -f "$dir/report.json" ]; then row "$dir"; else echo "| $sc | $seed | $per/$pose | no report (exit $rc) |"; fi
  [ $rc -eq 0 ] || fails=$((fails + 1))
  if [ "$sc" = plant-LL ] && [ -f "$dir/report.json" ]; then
    # Acceptance 2: replanning happens on the 15 m horizon.
    python3 -c "import json,sys; sys.exit(0 if json.load(open('$dir/report.json'))['nr'] >= 1 else 1)" ||
      { echo "plant-LL seed $seed: Nr = 0"; fails=$((fails + 1)); }
  fi
}
echo "| scenario | seed | perception/pose | result | Tp s | Tr s | Te s | Lp m | Nr | brake | escape | collisions | min clearance m | wall s | realtime x | status |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
if [ "$PART" = oracle ] || [ "$PART" = all ]; then
  for sc in indoor-test1 indoor-test2 plant-LL plant-LH plant-HL plant-HH wall-pi wall-vi; do
    for seed in 1 2 3; do run "$sc" "$seed" oracle mocap; done
  done
fi
if [ "$PART" = popup ] || [ "$PART" = all ]; then
  for sc in indoor-popup-brake indoor-popup-escape indoor-popup-replan; do run "$sc" 1 oracle mocap; done
fi
if [ "$PART" = vision ] || [ "$PART" = all ]; then
  for sc in indoor-test1 indoor-test2 wall-vi; do
    for seed in 1 2 3; do run "$sc" "$seed" vision vo; done
  done
fi
echo "acceptance-run: $fails failure(s)"
exit $((fails > 0))
