#!/usr/bin/env bash
# The sanitizer step of CI (`make sanitize-ci`), sized for a 2-core machine: an
# AddressSanitizer + UBSan build (build-asan/, RelWithDebInfo, no benchmarks)
# of asv, the core / datasets / mapping unit tests and the integration test
# binary, then those unit tests and the command-line tests of hostile input,
# map build, eval traj and plan (HostileCli, MapBuildCommand, EvalTraj, PlanCli).
# The whole suite under the sanitizers (`make sanitize`) takes more than an hour
# on 2 cores; this subset is where files and flags from users enter.
# Environment: BUILD_DIR (default build-asan), JOBS (default nproc).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build-asan}
JOBS=${JOBS:-$(nproc)}
step() { echo "== sanitize-ci: $* ($(date -u +%H:%M:%S))"; }

step "configure $BUILD_DIR"
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DASV_SANITIZE=ON -DASV_BUILD_BENCH=OFF > /dev/null
step "build"
cmake --build "$BUILD_DIR" -j "$JOBS" --target asv asv_core_tests asv_datasets_tests asv_mapping_tests \
  asv_integration_tests
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp}
export LP_NUM_THREADS=1
for m in core datasets mapping; do
  step "unit tests: $m"
  "$BUILD_DIR/$m/asv_${m}_tests" --gtest_brief=1
done
step "integration: hostile input and command-line tests"
"$BUILD_DIR/tests/asv_integration_tests" --gtest_brief=1 --gtest_filter='HostileCli.*:MapBuildCommand.*:EvalTraj.*:PlanCli.*'
step "done"
