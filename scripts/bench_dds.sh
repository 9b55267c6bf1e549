#!/usr/bin/env bash
# The DDS emulation's speed and traffic at scale (BENCHMARKS.md, "DDS emulation" and
# "Traffic and scale"), coverage-greedy policies:
#   - Cyclone's own loopback round trip (ddsperf ping/pong), the floor;
#   - lockstep ticks/s for K = 3 (default.yaml), 16 (large.yaml), 64 (large.yaml with 64 UAVs)
#     and 256 (swarm256.yaml, 256 x 256), UAVs hosted --uavs-per-agent together, with the
#     samples every process wrote a tick (swarm run's count) and the bytes and datagrams that
#     crossed the loopback interface a tick (/proc/net/dev, the whole run: discovery included);
#   - with --realtime SECONDS: swarm256.yaml in real time at 10 Hz for about that long, its
#     deadline misses, late uplinks and exactly-once counts, and each process's CPU share.
# Usage: scripts/bench_dds.sh [--realtime SECONDS] [--no-lockstep] [build-dir]
# Run it on a quiet machine: every figure is wall-clock bound.
set -euo pipefail
cd "$(dirname "$0")/.."
REALTIME=0 LOCKSTEP=1
while [[ "${1:-}" == --* ]]; do
  case "$1" in
    --realtime) REALTIME="$2"; shift 2 ;;
    --no-lockstep) LOCKSTEP=0; shift ;;
    *) echo "bench_dds.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
BIN="${1:-build}/bin"

if (( LOCKSTEP )); then
export CYCLONEDDS_URI='<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>40</MaxAutoParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>'
echo "== ddsperf loopback round trip (floor), 5 s"
timeout 8 ddsperf -D 6 -i 201 pong >/dev/null 2>&1 &
pong=$!
timeout 7 ddsperf -D 5 -i 201 ping 2>&1 | grep -E "mean" | tail -1 || true
kill "$pong" 2>/dev/null || true
wait "$pong" 2>/dev/null || true
unset CYCLONEDDS_URI  # swarm run's own configuration from here

lo_counters() { awk '$1 == "lo:" { print $2, $3 }' /proc/net/dev; }

# label, then swarm run's arguments: one line of ticks/s, samples, bytes and datagrams a tick.
run() {
  local label="$1"; shift
  local b0 p0 b1 p1 out
  read -r b0 p0 < <(lo_counters)
  out=$("$BIN/swarm" run "$@" --domain 202 --quiet)
  read -r b1 p1 < <(lo_counters)
  awk -v label="$label" -v bytes=$((b1 - b0)) -v datagrams=$((p1 - p0)) '
    /^lockstep:/ { ticks = $2; rate = $(NF - 1) }
    /^traffic:/ { samples = $2 }
    END { printf "%s  %6d ticks/s  %6.1f samples  %9.0f B  %7.1f datagrams a tick\n",
          label, rate, samples, bytes / ticks, datagrams / ticks }' <<<"$out"
}

echo "== swarm run, lockstep, coverage-greedy"
run "K=3   default,  20 episodes, 1 UAV a process  " scenarios/default.yaml --episodes 20
run "K=3   default,  20 episodes, 3 UAVs a process " scenarios/default.yaml --episodes 20 --uavs-per-agent 3
run "K=16  large,    3 episodes, 8 UAVs a process  " scenarios/large.yaml --episodes 3 --uavs-per-agent 8
run "K=64  large,    20 episodes, 32 UAVs a process" scenarios/large.yaml --episodes 20 --set uavs.count=64 --uavs-per-agent 32
run "K=256 swarm256, 2 episodes, 128 UAVs a process" scenarios/swarm256.yaml --episodes 2 --uavs-per-agent 128
fi

if (( REALTIME > 0 )); then
  # swarm256.yaml's episodes end after ~53 steps (5.3 s at 10 Hz): enough of them to fill the time.
  episodes=$(( REALTIME / 5 + 1 ))
  echo "== swarm run, real time at 10 Hz, K=256 on swarm256.yaml, $episodes episodes (~$REALTIME s)"
  log=$(mktemp)
  start=$(date +%s)
  "$BIN/swarm" run scenarios/swarm256.yaml --mode realtime --uavs-per-agent 128 --episodes "$episodes" \
    --domain 203 --quiet >"$log" 2>&1 &
  runner=$!
  # Each process's CPU time (user + system, /proc/PID/stat), read every 2 s:
  # the last reading before a process ends is its total, near enough.
  declare -A cpu
  ticks_per_s=$(getconf CLK_TCK)
  while kill -0 "$runner" 2>/dev/null; do
    for pid in $(pgrep -f 'bin/swarm(-sim|-gs|-agent)? ' || true); do
      name=$(ps -o args= -p "$pid" 2>/dev/null | awk '{ n = $1; sub(".*/", "", n); if (n == "swarm-agent") n = n " " $2 " " $3; print n }')
      t=$(awk -v hz="$ticks_per_s" '{ print ($14 + $15) / hz }' "/proc/$pid/stat" 2>/dev/null || true)
      [[ -n "$name" && -n "$t" ]] && cpu["$name"]=$t
    done
    sleep 2
  done
  wait "$runner"
  elapsed=$(( $(date +%s) - start ))
  grep -E '^(realtime:|traffic:|tick latency|real time at|channel:|ground station:|faults:)' "$log"
  for name in "${!cpu[@]}"; do
    awk -v name="$name" -v t="${cpu[$name]}" -v e="$elapsed" \
      'BEGIN { printf "  CPU %-22s %7.1f s  %5.1f%% of one core over %d s\n", name, t, 100 * t / e, e }'
  done | sort
  rm -f "$log"
fi
