#!/bin/bash
# The ground-station restart test again and again (issue 40, item 4): each
# pass of tests/gs_restart_test.sh is 4 lockstep runs with 5 SIGKILLs of the
# ground station each (--respawn), every run's digest that of the
# uninterrupted one and every acknowledged record fused. Runs it until
# `runs` runs (4 a pass) are done, and reports how many passed; a failing
# pass keeps its outputs in <out>/fail-N.
#   scripts/gs_restart_loop.sh <build-dir> <runs> <out-dir> [wire-loss per mille] [domain]
# Run it beside load (e.g. two trainings) to shake out races.
set -uo pipefail
cd "$(dirname "$0")/.."
build=$1 runs=$2 out=$3 loss=${4:-0} domain=${5:-141}
mkdir -p "$out"
passed=0 failed=0 pass=0
while [ $((4 * pass)) -lt "$runs" ]; do
  pass=$((pass + 1))
  if SWARM_DDS_WIRE_LOSS=$loss tests/gs_restart_test.sh "$build/bin/swarm" "$PWD" "$out/pass" "$domain" >"$out/pass.log" 2>&1; then
    passed=$((passed + 4))
  else
    done_rounds=$(grep -c '^round .*: 5 kills' "$out/pass.log" || true)
    passed=$((passed + done_rounds))
    failed=$((failed + 1))
    cp -r "$out/pass" "$out/fail-$pass" && cp "$out/pass.log" "$out/fail-$pass/log"
    echo "pass $pass failed: $(tail -1 "$out/pass.log")"
  fi
done
echo "wire loss ${loss} per mille: $passed of $((4 * pass)) runs passed ($failed failing passes; 5 ground-station kills a run)"
[ "$failed" = 0 ]
