#!/usr/bin/env bash
# `make bench`: runs every Google Benchmark program of the build (bench/*_bench.cc,
# built with ASV_BUILD_BENCH=ON) briefly, as a smoke run: each benchmark for
# BENCH_MIN_TIME seconds (default 0.01). For figures worth recording in
# bench/RESULTS.md, run a program alone on an idle machine with its defaults, e.g.
#   build/bench/asv_bench_map --benchmark_filter=Voxel
# Usage: scripts/bench.sh [BUILD_DIR]   (env: BENCH_MIN_TIME, BENCH_FILTER, BENCH_OUT)
set -euo pipefail
BUILD_DIR=${1:-build}
MIN_TIME=${BENCH_MIN_TIME:-0.01}
FILTER=${BENCH_FILTER:-.}
OUT=${BENCH_OUT:-$BUILD_DIR/bench-results}

shopt -s nullglob
progs=("$BUILD_DIR"/bench/asv_bench_*)
if [ ${#progs[@]} -eq 0 ]; then
  echo "bench: no programs in $BUILD_DIR/bench (configure with -DASV_BUILD_BENCH=ON and build)" >&2
  exit 2
fi
mkdir -p "$OUT"
export LP_NUM_THREADS=${LP_NUM_THREADS:-1}
failed=()
for p in "${progs[@]}"; do
  [ -x "$p" ] || continue
  name=$(basename "$p")
  echo "== $name"
  start=$(date +%s)
  if "$p" --benchmark_min_time="$MIN_TIME" --benchmark_filter="$FILTER" \
      --benchmark_out="$OUT/$name.json" --benchmark_out_format=json; then
    echo "== $name: ok ($(( $(date +%s) - start )) s)"
  else
    echo "== $name: FAILED" >&2
    failed+=("$name")
  fi
done
if [ ${#failed[@]} -ne 0 ]; then
  echo "bench: failed: ${failed[*]}" >&2
  exit 1
fi
echo "bench: ${#progs[@]} programs ran; JSON results in $OUT"
