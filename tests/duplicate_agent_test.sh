#!/bin/bash
# A second agent for a UAV that already has one (started by hand mid-run,
# with another policy) is ignored: the simulator takes UAV 1's actions and
# uplinks only from the process it joined as UAV 1's agent, the run's digest
# is that of the run without the intruder, and the summary counts what was
# ignored. Before this, the first action to arrive won, and the digest
# depended on the race.
#
#   duplicate_agent_test.sh <swarm> <source-dir> <out-dir> <domain>
set -euo pipefail
swarm=$1 source=$2 out=$3 domain=$4
scenario=$source/scenarios/default.yaml
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAILED: $*" >&2; exit 1; }

expected=$("$swarm" episode "$scenario" --episodes 6 | grep '^digest')
# 5 ms a decision: the run lasts ~5 s, time for the intruder to join.
"$swarm" run "$scenario" --episodes 6 --domain "$domain" --quiet --decision-delay-ms 5 >"$out/run.txt" 2>"$out/run.err" &
run=$!
intruder=
trap 'kill $run $intruder 2>/dev/null || true' EXIT
sleep 1
"$(dirname "$swarm")/swarm-agent" --uav 1 --policy random --domain "$domain" >"$out/intruder.txt" 2>&1 &
intruder=$!
wait $run || fail "swarm run failed: $(cat "$out/run.err")"
kill $intruder 2>/dev/null || true
wait $intruder 2>/dev/null || true
got=$(grep '^digest' "$out/run.txt") || fail "no digest in: $(cat "$out/run.txt")"
[ "$got" = "$expected" ] || fail "with a second agent for UAV 1: $got; without: $expected"
grep -q "uplinks from processes that do not host their UAV" "$out/run.txt" ||
  fail "the summary does not count the ignored messages: $(cat "$out/run.txt")"
echo "a second agent for UAV 1: $(grep -o 'ignored [0-9]* actions and [0-9]* uplinks' "$out/run.txt" | head -2 | tr '\n' ';')... digest unchanged ($expected)"
