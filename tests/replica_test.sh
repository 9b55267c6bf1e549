#!/bin/bash
# Every replica equals the ground station's map: in real time with agents
# that miss some deadlines, each agent writes its replica's digest whenever it
# applies a step's downlink (delta or snapshot), and the ground station its
# map's digest after each step (SWARM_TRACE_MAPS); every replica digest must
# equal the map's of the same step. (Issue 11 item 7's two agent races, a
# snapshot dropped when it comes before its step's frame and a downlink
# overtaken by the next frame, need timings this run does not force: they
# are for unit tests of the agent's protocol, once it is out of the main.)
#
#   replica_test.sh <swarm> <source-dir> <out-dir> <domain>
set -euo pipefail
swarm=$1 source=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAILED: $*" >&2; exit 1; }
SWARM_TRACE_MAPS="$out/maps" "$swarm" run "$source/scenarios/default.yaml" --mode realtime --episodes 2 \
  --domain "$domain" --quiet --decision-delay-ms 12 >"$out/run.txt" 2>"$out/run.err" ||
  fail "swarm run failed: $(cat "$out/run.err")"
[ -s "$out/maps.gs" ] || fail "the ground station traced nothing"
cat "$out"/maps.agent-* >"$out/replicas"
read -r compared differ < <(awk 'NR == FNR { map[$1 " " $2] = $4; next }
  ($1 " " $2) in map { n++; if (map[$1 " " $2] != $4) { d++; if (d <= 5) print "step " $1 "/" $2 " UAV " $3 ": replica " $4 ", map " map[$1 " " $2] > "/dev/stderr" } }
  END { print n + 0, d + 0 }' "$out/maps.gs" "$out/replicas")
[ "$compared" -ge 100 ] || fail "only $compared replica steps to compare"
[ "$differ" -eq 0 ] || fail "$differ of $compared replica steps differ from the ground station's map"
echo "$compared replica steps of slow agents in real time, each equal to the ground station's map ($(grep -o '[0-9]* actions missed' "$out/run.txt"))"
