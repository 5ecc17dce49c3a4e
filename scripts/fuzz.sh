#!/usr/bin/env bash
# The libFuzzer targets of tests/fuzz (one per parser), built with clang-14,
# ASan and UBSan in build-fuzz/.
#   scripts/fuzz.sh [SECONDS]   `make fuzz FUZZ_SECONDS=N`: each target runs for
#                               SECONDS (default 60) on its seed corpus
#                               tests/fuzz/corpus/<target>/; new inputs go to
#                               build-fuzz/corpus/<target>/, crashes to
#                               build-fuzz/artifacts/ (a crash fails the run).
#                               Prints executions and exec/s per target.
#   scripts/fuzz.sh --replay    `make fuzz-replay` (CI): every corpus file of
#                               every target through every target once.
#   scripts/fuzz.sh --unit      `make sanitize-ci` (CI): the unit tests of core,
#                               datasets and mapping (the modules the parsers
#                               live in) built in the same ASan + UBSan tree and
#                               run; the whole suite under the sanitizers is
#                               `make sanitize` (more than an hour on 2 cores).
# Environment: BUILD_DIR (default build-fuzz), JOBS (default nproc),
# FUZZ_TARGETS (space-separated subset, default all), FUZZ_RUNS (each target
# stops after this many executions instead of after SECONDS; with SECONDS given
# too, at whichever comes first: `make fuzz FUZZ_RUNS=1000000`).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build-fuzz}
JOBS=${JOBS:-$(nproc)}
MODE=run
SECONDS_PER_TARGET=60
case "${1:-}" in
  --replay) MODE=replay ;;
  --unit) MODE=unit ;;
  "") ;;
  *[!0-9]*) echo "fuzz.sh: SECONDS must be a whole number, got '$1'" >&2; exit 2 ;;
  *) SECONDS_PER_TARGET=$1 ;;
esac
limits=(-max_total_time="$SECONDS_PER_TARGET")
if [ -n "${FUZZ_RUNS:-}" ]; then
  case "$FUZZ_RUNS" in
    *[!0-9]*) echo "fuzz.sh: FUZZ_RUNS must be a whole number, got '$FUZZ_RUNS'" >&2; exit 2 ;;
  esac
  limits=(-runs="$FUZZ_RUNS")
  if [ -n "${1:-}" ]; then limits+=(-max_total_time="$SECONDS_PER_TARGET"); fi
fi
command -v clang++-14 > /dev/null || { echo "fuzz.sh: clang++-14 not found (scripts/install-deps.sh)" >&2; exit 2; }

mkdir -p "$BUILD_DIR"
CC=clang-14 CXX=clang++-14 cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DASV_FUZZ=ON -DASV_WERROR=OFF -DASV_BUILD_TESTS=ON -DASV_BUILD_BENCH=OFF > "$BUILD_DIR/configure.log" 2>&1 ||
  { cat "$BUILD_DIR/configure.log" >&2; exit 1; }
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp}
if [ "$MODE" = unit ]; then
  cmake --build "$BUILD_DIR" -j "$JOBS" --target asv_core_tests asv_datasets_tests asv_mapping_tests
  for m in core datasets mapping; do
    echo "== sanitizers: $m unit tests"
    LP_NUM_THREADS=1 "$BUILD_DIR/$m/asv_${m}_tests" --gtest_brief=1
  done
  exit 0
fi
cmake --build "$BUILD_DIR" -j "$JOBS" --target asv_fuzz

targets=${FUZZ_TARGETS:-$(cd tests/fuzz && ls fuzz_*.cc | sed 's/\.cc$//')}
mkdir -p "$BUILD_DIR/artifacts"
# The targets write each input to a file: a tmpfs keeps that off the disk.
if [ -z "${TMPDIR:-}" ] && [ -d /dev/shm ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi
status=0
for t in $targets; do
  bin="$BUILD_DIR/tests/fuzz/$t"
  if [ "$MODE" = replay ]; then
    # -runs=0 with folders: each file once, then exit.
    if ! "$bin" -runs=0 -rss_limit_mb=2048 tests/fuzz/corpus/*/ > "$BUILD_DIR/artifacts/$t.replay.log" 2>&1; then
      echo "fuzz replay: $t FAILED (log: $BUILD_DIR/artifacts/$t.replay.log)" >&2
      tail -30 "$BUILD_DIR/artifacts/$t.replay.log" >&2
      status=1
    else
      echo "fuzz replay: $t ok ($(ls tests/fuzz/corpus/*/* | wc -l) files)"
    fi
    continue
  fi
  mkdir -p "$BUILD_DIR/corpus/$t"
  log="$BUILD_DIR/artifacts/$t.log"
  started=$(date +%s)
  if ! "$bin" "${limits[@]}" -print_final_stats=1 -rss_limit_mb=2048 -max_len=65536 \
      -timeout=10 -artifact_prefix="$BUILD_DIR/artifacts/$t-" "$BUILD_DIR/corpus/$t" "tests/fuzz/corpus/$t" \
      > "$log" 2>&1; then
    echo "fuzz: $t FAILED (log: $log; the input is in $BUILD_DIR/artifacts/$t-*)" >&2
    grep -E "ERROR|SUMMARY|==[0-9]+==" "$log" | head -20 >&2 || true
    status=1
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  echo "fuzz: $t executions ${execs:-?} (${rate:-?}/s) in $(($(date +%s) - started)) s"
done
exit $status
