#!/usr/bin/env bash
# Sets up (packages + Release build) and runs the whole test suite with ctest.
#
# --sanitize: a separate build (build-sanitize/) with AddressSanitizer and
# UndefinedBehaviorSanitizer and without libtorch, then the unit and DDS tests
# under it; any report fails the test it happens in. Not part of CI (the
# build takes ~15 minutes on 2 cores).
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ "${1:-}" == "--sanitize" ]]; then
  export SWARM_BUILD_DIR="${SWARM_BUILD_DIR:-build-sanitize}" SWARM_BUILD_TYPE=RelWithDebInfo
  export SWARM_CMAKE_ARGS="-DSWARM_SANITIZE=ON"
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
  export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
  scripts/setup.sh
  # catch_discover_tests registers no unit test, silently, when swarm_tests
  # cannot list its cases (it once crashed before main under ASan).
  listed=$("$SWARM_BUILD_DIR/bin/swarm_tests" --list-test-names-only 2>/dev/null | grep -c . || true)
  if [[ "$listed" -eq 0 ]]; then
    echo "test.sh: $SWARM_BUILD_DIR/bin/swarm_tests lists no test cases; run it to see why" >&2
    exit 1
  fi
  # The browser test drives chromium, whose start-up is not ours to sanitize.
  # (It is excluded by name: it has no "browser" label.) This build has no
  # libtorch, so the tests that fly a shipped torch policy cannot run, and
  # the Python tests would load an instrumented extension into an
  # uninstrumented interpreter (ASan must come first): both excluded by label.
  exec ctest --test-dir "$SWARM_BUILD_DIR" --output-on-failure --parallel "$(nproc)" -E '^view\.browser$' \
    -LE 'torch|python'
fi
scripts/setup.sh
ctest --test-dir "${SWARM_BUILD_DIR:-build}" --output-on-failure --parallel "$(nproc)"
