#!/usr/bin/env bash
# `make demo`: renders the default scenario until the closed loop lands.
set -euo pipefail
BUILD_DIR=${1:-build}
OUT=out/demo-indoor-test1
"$BUILD_DIR/app/asv" scenarios
echo "demo: scenarios listed; rendering comes with the render module"
