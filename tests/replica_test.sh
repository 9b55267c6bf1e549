#!/bin/bash
# Every replica equals the ground station's map (issue 11, item 7): in real
# time, one agent process hosting the three UAVs of the urban scenario and
# slow (5-11 ms a decision, seeded jitter), so that a UAV's frame, snapshot
# and downlink pile up while the agent decides for the others. Each agent
# writes its replica's digest whenever it applies a step's downlink, and the
# ground station its map's digest after each step (SWARM_TRACE_MAPS); every
# replica digest must equal the map's of the same step. Before the fix this
# failed in 4 runs of 4 (4 to 167 replica steps wrong): a snapshot that came
# before its step's frame was taken was dropped and the step's delta went onto
# the stale replica, and a downlink overtaken by the next frame was erased
# unapplied. Now downlinks and snapshots are kept by step and applied in order.
#
# With more arguments for swarm run after the domain (e.g. --set
# belief.observed=bayes, MARL-DSC), the same holds for the map the UAVs are
# then sent.
#
#   replica_test.sh <swarm> <source-dir> <out-dir> <domain> [swarm run arguments ...]
set -euo pipefail
swarm=$1 source=$2 out=$3 domain=$4
shift 4
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAILED: $*" >&2; exit 1; }
SWARM_TRACE_MAPS="$out/maps" "$swarm" run "$source/scenarios/urban.yaml" --mode realtime --episodes 2 \
  --domain "$domain" --quiet --uavs-per-agent 3 --decision-delay-ms 5 --decision-jitter-ms 6 "$@" >"$out/run.txt" 2>"$out/run.err" ||
  fail "swarm run failed: $(cat "$out/run.err")"
[ -s "$out/maps.gs" ] || fail "the ground station traced nothing"
cat "$out"/maps.agent-* >"$out/replicas"
read -r compared differ < <(awk 'NR == FNR { map[$1 " " $2] = $4; next }
  ($1 " " $2) in map { n++; if (map[$1 " " $2] != $4) { d++; if (d <= 5) print "step " $1 "/" $2 " UAV " $3 ": replica " $4 ", map " map[$1 " " $2] > "/dev/stderr" } }
  END { print n + 0, d + 0 }' "$out/maps.gs" "$out/replicas")
[ "$compared" -ge 100 ] || fail "only $compared replica steps to compare"
[ "$differ" -eq 0 ] || fail "$differ of $compared replica steps differ from the ground station's map"
echo "$compared replica steps of slow agents in real time, each equal to the ground station's map ($(grep -o '[0-9]* actions missed' "$out/run.txt"))"
