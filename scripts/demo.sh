#!/usr/bin/env bash
# `make demo`: the default mission (indoor-test1, Inspect the target) in closed
# loop, then where the report is.
set -euo pipefail
BUILD_DIR=${1:-build}
OUT=out/indoor-test1-1
"$BUILD_DIR/app/asv" run --out "$OUT" --force  # the demo replaces its own previous result
echo "demo: report in $OUT/report.json (also topdown.png, events.jsonl, trajectories, map.bt, cloud.pcd)"
