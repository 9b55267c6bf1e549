#!/usr/bin/env bash
# The simulator killed under processes started by hand (no swarm run to stop
# them): the ground station and the agent must notice that it left, say so and
# exit 1, rather than wait for ever.
# Usage: sim_fault_test.sh <bin-dir> <scenario> <domain> <out-dir>
set -uo pipefail
bin="$1" scenario="$2" domain="$3" out="$4"
# What swarm run uses (dds::loopback_config): loopback only, a 2 s lease.
export CYCLONEDDS_URI='<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><LeaseDuration>2s</LeaseDuration><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>8</MaxAutoParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>'
"$bin/swarm-sim" "$scenario" --episodes 500 --domain "$domain" >/dev/null 2>"$out/sim_fault.sim.err" &
sim=$!
"$bin/swarm-gs" --domain "$domain" >/dev/null 2>"$out/sim_fault.gs.err" &
gs=$!
"$bin/swarm-agent" --uav 0-2 --domain "$domain" >/dev/null 2>"$out/sim_fault.agent.err" &
agent=$!
stop_all() { kill -9 "$sim" "$gs" "$agent" 2>/dev/null; wait 2>/dev/null; }
# Under way once the simulator has stepped: its report of episode 0 is out.
sleep 3
if ! kill -0 "$gs" 2>/dev/null || ! kill -0 "$agent" 2>/dev/null; then
  stop_all; echo "FAILED: a process ended before the simulator was killed"; cat "$out"/sim_fault.*.err; exit 1
fi
kill -9 "$sim"
wait "$sim" 2>/dev/null
# Cyclone notices a killed participant when its lease (2 s) runs out.
for _ in $(seq 1 300); do
  kill -0 "$gs" 2>/dev/null || kill -0 "$agent" 2>/dev/null || break
  sleep 0.1
done
if kill -0 "$gs" 2>/dev/null || kill -0 "$agent" 2>/dev/null; then
  stop_all; echo "FAILED: still waiting 30 s after the simulator was killed"; exit 1
fi
wait "$gs"; gs_rc=$?
wait "$agent"; agent_rc=$?
cat "$out/sim_fault.gs.err" "$out/sim_fault.agent.err"
[[ $gs_rc -eq 1 && $agent_rc -eq 1 ]] || { echo "FAILED: exit codes gs $gs_rc, agent $agent_rc (expected 1 and 1)"; exit 1; }
grep -q "swarm-gs: the simulator left before the run was over" "$out/sim_fault.gs.err" ||
  { echo "FAILED: the ground station does not say why it stopped"; exit 1; }
grep -q "swarm-agent: the simulator left before the run was over" "$out/sim_fault.agent.err" ||
  { echo "FAILED: the agent does not say why it stopped"; exit 1; }
echo "simulator killed: the ground station and the agent exited 1 and said why"
