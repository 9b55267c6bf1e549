#!/usr/bin/env bash
# Installs every Debian package swarm-dds needs and builds it in Release.
# Idempotent and non-interactive; run as root on Debian 12.
#   scripts/setup.sh            install packages, configure and build into build/
#   SWARM_SKIP_APT=1 scripts/setup.sh   build only
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libyaml-cpp-dev catch2
  libcairo2-dev fonts-dejavu-core
  cyclonedds-dev cyclonedds-tools iproute2 libssl-dev openssl
  libtorch-dev libopenblas0-pthread python3-torch
  python3-matplotlib python3-scipy
  fastddsgen libfastrtps-dev
  pybind11-dev python3-dev python3-numpy python3-pytest python3-venv python3-pip python3-setuptools python3-wheel
  libcpp-httplib-dev chromium
  slurm-wlm munge
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [[ ${#missing[@]} -gt 0 && -z "${SWARM_SKIP_APT:-}" ]]; then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The browser test (tests/browser) drives Debian's chromium with npm's
# playwright-core, which downloads no browser. Node comes from Debian unless
# the machine has one already.
if ! command -v npm >/dev/null && [[ -z "${SWARM_SKIP_APT:-}" ]]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends nodejs npm
fi

BUILD_DIR="${SWARM_BUILD_DIR:-build}"
if [[ ! -d "$BUILD_DIR/browser/node_modules/playwright-core" ]] && command -v npm >/dev/null; then
  mkdir -p "$BUILD_DIR/browser"
  cp tests/browser/package.json "$BUILD_DIR/browser/"
  (cd "$BUILD_DIR/browser" && npm install --no-audit --no-fund --loglevel=error)
fi
# SWARM_CMAKE_ARGS: extra configuration, e.g. scripts/test.sh --sanitize's.
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE="${SWARM_BUILD_TYPE:-Release}" ${SWARM_CMAKE_ARGS:-}
cmake --build "$BUILD_DIR" --parallel "$(nproc)"
echo "setup: built $BUILD_DIR/bin/swarm"
