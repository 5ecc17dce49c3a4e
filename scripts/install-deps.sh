#!/usr/bin/env bash
# Installs exactly the Debian 12 packages ASV Inspect needs. Idempotent: packages
# already present are skipped, and nothing is done when all are there.
# chromium is for the headless-browser test of summary.html (ctest
# SweepBrowser, which skips with a message where it is missing).
# Optional group as argument: `slurm` (slurm-wlm and munge, for
# `make test-slurm`'s one-node cluster).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config ccache
  libeigen3-dev libopencv-dev libceres-dev
  libpcl-dev liboctomap-dev libompl-dev
  libosmesa6-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libspdlog-dev libfmt-dev
  clang-14 libfuzzer-14-dev
  parallel chromium
)
for group in "$@"; do
  case "$group" in
    slurm) PACKAGES+=(slurm-wlm munge) ;;
    browser) ;;  # chromium is in the default list now; the group name is still accepted
    *) echo "install-deps: unknown group '$group' (known: slurm)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
