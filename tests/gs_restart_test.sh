#!/bin/bash
# The ground station survives its own death (swarm run --respawn): 4 lockstep
# runs, the ground station SIGKILLed 5 times in each at random moments (20
# kills), each time started again, recovering from its journal. Every run
# completes with the digest of the uninterrupted run, no acknowledged record
# lost (records fused = the sum of the highest acknowledged sequence numbers)
# and none fused twice (0 duplicates), and reports each restart.
#
# With a scenario (default: scenarios/default.yaml), e.g. field.yaml, whose
# claims speak for the observation step of their evidence: a recovered ground
# station rebuilds each cell's step from the journaled records' own.
#
#   gs_restart_test.sh <swarm> <source-dir> <out-dir> <domain> [scenario]
set -euo pipefail
swarm=$1 source=$2 out=$3 domain=$4
scenario=${5:-$source/scenarios/default.yaml}
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAILED: $*" >&2; exit 1; }
source "$(dirname "$0")/ground_counts.sh"
RANDOM=7  # the same kill moments every time
run=
trap '[ -n "$run" ] && kill $run 2>/dev/null || true' EXIT
for round in 1 2 3 4; do
  seed=$((round * 10))
  expected=$("$swarm" episode "$scenario" --episodes 6 --seed $seed | grep '^digest')
  # 2 ms a decision: ~4 s of stepping, time for five kills.
  "$swarm" run "$scenario" --episodes 6 --seed $seed --domain "$domain" --quiet --respawn --decision-delay-ms 2 \
    >"$out/run$round.txt" 2>"$out/run$round.err" &
  run=$!
  kills=0
  sleep 0.5
  while [ $kills -lt 5 ] && kill -0 $run 2>/dev/null; do
    sleep "0.$((2 + RANDOM % 5))"
    gs=$(pgrep -f "swarm-gs .*--domain $domain( |$)" | head -1) || continue
    kill -KILL "$gs" 2>/dev/null && kills=$((kills + 1))
  done
  wait $run || fail "round $round: swarm run failed: $(cat "$out/run$round.err")"
  run=
  [ $kills -eq 5 ] || fail "round $round: only $kills kills before the run ended"
  summary=$(cat "$out/run$round.txt")
  [ "$(grep '^digest' <<<"$summary")" = "$expected" ] ||
    fail "round $round: $(grep '^digest' <<<"$summary"), uninterrupted: $expected"
  ground_counts "$summary" || fail "round $round: no ground-station counts in: $summary"
  [ "$DUPLICATES" = 0 ] || fail "round $round: $DUPLICATES records fused twice"
  [ "$FUSED" = "$ACKED" ] || fail "round $round: fused $FUSED records, acknowledged $ACKED"
  restarts=$(grep -c "restarted (--respawn): swarm-gs" <<<"$summary" || true)
  [ "$restarts" = 5 ] || fail "round $round: $restarts restarts reported for 5 kills: $summary"
  echo "round $round: 5 kills, 5 restarts, $FUSED records fused = acknowledged, 0 duplicates, $expected"
done
