#!/usr/bin/env bash
# An agent started by hand, from a shell that has no Cyclone configuration,
# joins a `swarm run`: UAV 1's agent is killed (SIGKILL, by its pid), the run
# declares it lost, and `swarm-agent --uav 1 --domain D` started here takes the
# UAV back; the run completes. Every process this test starts is stopped by pid.
# Usage: hand_agent_test.sh <bin-dir> <scenario> <domain> <out-dir>
set -uo pipefail
bin="$1" scenario="$2" domain="$3" out="$4"
mkdir -p "$out"
log="$out/hand_agent.out"
unset CYCLONEDDS_URI
# Slowed (2 ms a decision) so that the run outlasts the kill and the rejoin.
"$bin/swarm" run "$scenario" --episodes 20 --decision-delay-ms 2 --agent-timeout-ms 500 --domain "$domain" \
  --quiet >"$log" 2>&1 &
run=$!
hand=
stop() { kill $run $hand 2>/dev/null; wait $run $hand 2>/dev/null; }
fail() { echo "FAILED: $1"; cat "$log"; stop; exit 1; }
agent_pid() {  # the swarm-agent hosting UAV $1 on our domain
  for cmdline in /proc/[0-9]*/cmdline; do
    args=$(tr '\0' ' ' <"$cmdline" 2>/dev/null) || continue
    [[ "$args" == *"swarm-agent --uav $1 "*"--domain $domain "* ]] && { basename "$(dirname "$cmdline")"; return; }
  done
}
for _ in $(seq 100); do pid=$(agent_pid 1); [[ -n "$pid" ]] && break; sleep 0.1; done
[[ -n "$pid" ]] || fail "no agent for UAV 1 on domain $domain"
sleep 1
kill -KILL "$pid"
for _ in $(seq 100); do grep -q "UAV 1 lost" "$log" && break; sleep 0.1; done
grep -q "UAV 1 lost" "$log" || fail "the run did not notice the killed agent"
"$bin/swarm-agent" --uav 1 --domain "$domain" >"$out/hand_agent.agent.out" 2>&1 &
hand=$!
for _ in $(seq 150); do grep -q "UAV 1 rejoined" "$log" && break; sleep 0.1; done
grep -q "UAV 1 rejoined" "$log" || fail "the agent started by hand did not rejoin: $(cat "$out/hand_agent.agent.out")"
wait $run || fail "swarm run failed after the rejoin"
kill $hand 2>/dev/null; wait $hand 2>/dev/null
echo "UAV 1's agent killed, a hand-started agent rejoined: $(grep -o 'UAV 1 rejoined at step [0-9]*' "$log" | head -1)"
