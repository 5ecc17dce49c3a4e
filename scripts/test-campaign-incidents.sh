#!/usr/bin/env bash
# scripts/campaign-incidents.py on a campaign folder written here: one run
# with a let-go of a turn at 10 s and a clearance violation then a collision
# with the same object at 12 s and 12.5 s (reported once, as the violation,
# 2 s after the let-go, with the climb since), one run without incidents
# (nothing printed) and one without files (skipped).
# Usage: scripts/test-campaign-incidents.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run="$tmp/camp/indoor-test1-1"
mkdir -p "$run" "$tmp/camp/indoor-test1-2" "$tmp/camp/indoor-test1-3"
cat > "$run/events.jsonl" <<'JSON'
{"t": 1.0, "type": "micro_start", "micro": "follow_path"}
{"t": 10.0, "type": "unknown_stall", "hold": "turn", "bearing_deg": -140.0, "elevation_deg": -15.6, "distance_m": 0.37, "seen": false}
{"t": 12.0, "type": "clearance_violation", "object": "crate_a", "map_unknown_distance_m": 0.1, "map_obstacle_distance_m": 0.47}
{"t": 12.5, "type": "collision", "object": "crate_a"}
JSON
# Hovering at (1, 1, 1) until 10 s, then climbing at 0.1 m/s; 10 Hz.
python3 - "$run/trajectory_gt.tum" <<'PY'
import sys
with open(sys.argv[1], 'w') as f:
    f.write('# t x y z qx qy qz qw\n')
    for i in range(141):
        t = i * 0.1
        f.write(f'{t:.1f} 1.0 1.0 {1.0 + max(0.0, t - 10.0) * 0.1:.3f} 0 0 0 1\n')
PY
echo '{"t": 1.0, "type": "micro_start"}' > "$tmp/camp/indoor-test1-2/events.jsonl"
cp "$run/trajectory_gt.tum" "$tmp/camp/indoor-test1-2/"
out=$(python3 "$here/campaign-incidents.py" "$tmp/camp" 2>"$tmp/err")
python3 - "$out" <<'PY'
import json, sys
rows = [json.loads(l) for l in sys.argv[1].splitlines() if l.strip()]
assert len(rows) == 1, rows
r = rows[0]
assert r['object'] == 'crate_a' and r['first'] == 'clearance_violation', r
assert r['run'].endswith('indoor-test1-1'), r
assert r['let_go']['hold'] == 'turn' and r['let_go']['seen'] is False, r
assert abs(r['since_let_go']['s'] - 2.0) < 1e-9, r
assert abs(r['since_let_go']['dz'] - 0.2) < 0.011, r
assert r['since_let_go']['dh'] == 0.0 and r['since_let_go']['dyaw_deg'] == 0, r
assert abs(r['last_1s']['dz'] - 0.1) < 0.011, r
PY
grep -q "^1 incident(s)$" "$tmp/err"
if python3 "$here/campaign-incidents.py" 2>/dev/null; then echo "no usage error" >&2; exit 1; fi
echo "campaign-incidents: ok"
