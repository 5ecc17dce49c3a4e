#!/usr/bin/env python3
# The incidents of closed-loop campaigns (scripts/vision-campaign.sh output
# folders), one line per object a run touched or came too near: the first
# collision or clearance_violation with it, the last let-go of the speed bound
# before it (unknown_stall: what was held, turn or translation, and where the
# held point lay from the reference), the time since that let-go, how the
# true pose moved from the let-go to the incident (dz, horizontal distance,
# heading change), its motion in the last second, and the map's unknown and
# obstacle distances at the incident.
# Usage: scripts/campaign-incidents.py CAMPAIGN_DIR...
# Reads each run's events.jsonl and trajectory_gt.tum; prints nothing for a
# run without incidents and skips runs without those files.
import bisect
import glob
import json
import math
import os
import sys


def yaw_of(q):
    x, y, z, w = q
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def yaw_change_deg(a, b):
    return math.degrees(abs((yaw_of(b[4:8]) - yaw_of(a[4:8]) + math.pi) % (2 * math.pi) - math.pi))


def load_tum(path):
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith('#') or not line.strip():
                continue
            rows.append([float(v) for v in line.split()])
    return rows


def incidents(run_dir):
    ev_path = os.path.join(run_dir, 'events.jsonl')
    gt_path = os.path.join(run_dir, 'trajectory_gt.tum')
    if not (os.path.exists(ev_path) and os.path.exists(gt_path)):
        return
    with open(ev_path) as f:
        events = [json.loads(line) for line in f if line.strip()]
    gt = load_tum(gt_path)
    if not gt:
        return
    ts = [r[0] for r in gt]

    def pose_at(t):
        return gt[min(bisect.bisect_left(ts, t), len(gt) - 1)]

    done = set()
    for e in events:
        if e['type'] not in ('collision', 'clearance_violation'):
            continue
        obj = e.get('object', '?')
        if obj in done:
            continue
        done.add(obj)
        t = e['t']
        b, c = pose_at(t), pose_at(t - 1.0)
        last = [s for s in events if s['type'] == 'unknown_stall' and s['t'] <= t]
        row = {'run': os.path.relpath(run_dir), 'object': obj, 'first': e['type'], 't': round(t, 2),
               'unknown_m': e.get('map_unknown_distance_m'), 'obstacle_m': e.get('map_obstacle_distance_m'),
               'last_1s': {'dz': round(b[3] - c[3], 2), 'dh': round(math.hypot(b[1] - c[1], b[2] - c[2]), 2),
                           'dyaw_deg': round(yaw_change_deg(c, b))}}
        if last:
            s = last[-1]
            a = pose_at(s['t'])
            row['let_go'] = {k: (round(s[k], 2) if isinstance(s.get(k), float) else s.get(k))
                             for k in ('hold', 'bearing_deg', 'elevation_deg', 'distance_m', 'seen')}
            row['since_let_go'] = {'s': round(t - s['t'], 2), 'dz': round(b[3] - a[3], 2),
                                   'dh': round(math.hypot(b[1] - a[1], b[2] - a[2]), 2),
                                   'dyaw_deg': round(yaw_change_deg(a, b))}
        yield row


def main(argv):
    if len(argv) < 2:
        print('usage: campaign-incidents.py CAMPAIGN_DIR...', file=sys.stderr)
        return 2
    n = 0
    for d in argv[1:]:
        for run_dir in sorted(glob.glob(os.path.join(d, '*', ''))):
            for row in incidents(run_dir.rstrip('/')):
                print(json.dumps(row))
                n += 1
    print(f'{n} incident(s)', file=sys.stderr)
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
