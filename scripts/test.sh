#!/usr/bin/env bash
# Sets up (packages + Release build) and runs the whole test suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
ctest --test-dir "${SWARM_BUILD_DIR:-build}" --output-on-failure --parallel "$(nproc)"
