#!/bin/bash
# swarm run --respawn starts a killed agent again: the run reports the
# restart, the UAV rejoins, and no acknowledged record is lost or fused twice.
#
#   agent_respawn_test.sh <swarm> <source-dir> <out-dir> <domain>
set -euo pipefail
swarm=$1 source=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAILED: $*" >&2; exit 1; }
source "$(dirname "$0")/ground_counts.sh"
SWARM_TRACE_MAPS="$out/maps" "$swarm" run "$source/scenarios/default.yaml" --episodes 6 --domain "$domain" --quiet \
  --respawn --decision-delay-ms 2 --agent-timeout-ms 1000 >"$out/run.txt" 2>"$out/run.err" &
run=$!
trap 'kill $run 2>/dev/null || true' EXIT
# The kill must come while the run steps: one while the processes still
# gather makes the restarted agent a plain join (no loss, no rejoin). A fixed
# 1.5 s was too short for a slow start (the sanitizer build, a loaded
# machine). The ground station's map trace (SWARM_TRACE_MAPS) has lines once
# it has fused steps.
for _ in $(seq 600); do [ -s "$out/maps.gs" ] || ! kill -0 $run 2>/dev/null && break; sleep 0.1; done
[ -s "$out/maps.gs" ] || fail "the run did not start stepping: $(cat "$out/run.err")"
agent=$(pgrep -f "swarm-agent --uav 1 .*--domain $domain( |$)" | head -1) || fail "no agent for UAV 1"
kill -KILL "$agent"
wait $run || fail "swarm run failed: $(cat "$out/run.err")"
summary=$(cat "$out/run.txt")
grep -q "restarted (--respawn): swarm-agent --uav 1 (pid $agent) was killed by signal 9" <<<"$summary" ||
  fail "the restart is not reported: $summary"
grep -q "UAV 1 rejoined at step" <<<"$summary" || fail "UAV 1 did not rejoin: $summary"
ground_counts "$summary" || fail "no ground-station counts in: $summary"
[ "$DUPLICATES" = 0 ] && [ "$FUSED" = "$ACKED" ] ||
  fail "duplicates $DUPLICATES, fused $FUSED, acknowledged $ACKED"
echo "agent for UAV 1 killed, started again, rejoined; $FUSED records fused = acknowledged, 0 duplicates"
