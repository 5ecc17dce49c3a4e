#!/usr/bin/env bash
# The closed loop with vision over many seeds: every scenario given (catalogue
# names or YAML paths) for seeds FIRST..LAST with --perception vision --pose vo,
# JOBS missions at a time. Prints one Markdown row per run from its report.json
# and, per scenario, successes, collisions and clearance violations.
# Usage: scripts/vision-campaign.sh BUILD_DIR OUT FIRST LAST JOBS SCENARIO... [-- EXTRA RUN FLAGS]
# Exit 0 when every run succeeded with no collision and no clearance violation.
set -uo pipefail
BUILD_DIR=$1 OUT=$2 FIRST=$3 LAST=$4 JOBS=$5
shift 5
SCENARIOS=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do SCENARIOS+=("$1"); shift; done
[ "${1:-}" = "--" ] && shift
EXTRA=("$@")
ASV="$BUILD_DIR/app/asv"
[ -x "$ASV" ] || { echo "vision-campaign: no program at $ASV (build it first)" >&2; exit 2; }
export LP_NUM_THREADS=${LP_NUM_THREADS:-1}
mkdir -p "$OUT"
jobs_file="$OUT/jobs.txt"
: > "$jobs_file"
for sc in "${SCENARIOS[@]}"; do
  tag=$(basename "$sc" .yaml)
  for seed in $(seq "$FIRST" "$LAST"); do echo "$sc $tag $seed" >> "$jobs_file"; done
done
run_one() {
  local sc=$1 tag=$2 seed=$3
  local dir="$OUT/$tag-$seed"
  rm -rf "$dir"
  "$ASV" run "$sc" --seed "$seed" --perception vision --pose vo --out "$dir" --quiet "${EXTRA[@]}" >/dev/null 2>"$OUT/$tag-$seed.err"
}
while read -r sc tag seed; do
  while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do wait -n; done
  run_one "$sc" "$tag" "$seed" &
done < "$jobs_file"
wait
python3 - "$OUT" "$jobs_file" <<'PY'
import json, os, sys
from collections import defaultdict
out, jobs = sys.argv[1], sys.argv[2]
agg = defaultdict(lambda: dict(n=0, ok=0, coll=0, viol=0, missing=0))
bad = 0
print("| scenario | seed | result | Te s | Lp m | Nr | brake | escape | collisions | clearance viol. | min clearance m | vo failures | realtime x | status |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for line in open(jobs):
    sc, tag, seed = line.split()
    a = agg[tag]; a['n'] += 1
    p = os.path.join(out, f"{tag}-{seed}", "report.json")
    if not os.path.exists(p):
        a['missing'] += 1; bad += 1
        print(f"| {tag} | {seed} | no report | | | | | | | | | | | |"); continue
    r = json.load(open(p))
    viol = r.get('clearance_violations', 0)
    a['ok'] += bool(r['success']); a['coll'] += r['collisions']; a['viol'] += viol
    if not r['success'] or r['collisions'] or viol: bad += 1
    mc = r.get('min_clearance_m'); mc = float('nan') if mc is None else mc
    print(f"| {tag} | {seed} | {'ok' if r['success'] else 'FAIL'} | {r['te_s']:.1f} | {r['lp_m']:.1f} | {r['nr']} | "
          f"{r['n_brake']} | {r['n_escape']} | {r['collisions']} | {viol} | {mc:.3f} | {r.get('vo_failures', '')} | "
          f"{r['realtime_factor']:.2f} | {r['status']} |")
print()
print("| scenario | runs | successes | collisions | clearance violations | no report |")
print("|---|---|---|---|---|---|")
for tag, a in agg.items():
    print(f"| {tag} | {a['n']} | {a['ok']} | {a['coll']} | {a['viol']} | {a['missing']} |")
print(f"vision-campaign: {bad} run(s) short of success without contact")
sys.exit(1 if bad else 0)
PY
