#!/usr/bin/env bash
# Lockstep ticks per second of `swarm run` for K = 3, 16 and 64, with Cyclone's
# own loopback round trip (ddsperf ping/pong) measured in the same run as the
# floor. Usage: scripts/bench_dds.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="${1:-build}/bin"
export CYCLONEDDS_URI='<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>40</MaxAutoParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>'

echo "== ddsperf loopback round trip (floor), 5 s"
timeout 8 ddsperf -D 6 -i 201 pong >/dev/null 2>&1 &
pong=$!
timeout 7 ddsperf -D 5 -i 201 ping 2>&1 | grep -E "mean" | tail -1 || true
kill "$pong" 2>/dev/null || true
wait "$pong" 2>/dev/null || true

run() {
  local label="$1"; shift
  local line
  line=$("$BIN/swarm" run "$@" --domain 202 --quiet | grep '^lockstep:')
  echo "$label  $line"
}
echo "== swarm run, lockstep, coverage-greedy (the default policy)"
run "K=3  (default, 20 episodes)       " scenarios/default.yaml --episodes 20
run "K=16 (large, 1 episode)           " scenarios/large.yaml --episodes 1
run "K=64 (large, 64 UAVs, 8 per agent)" scenarios/large.yaml --episodes 1 --set uavs.count=64 --uavs-per-agent 8
