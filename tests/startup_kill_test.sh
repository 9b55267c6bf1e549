#!/usr/bin/env bash
# An agent killed while the run is starting no longer makes it time out:
# `swarm run` starts it again, and the run completes. The agent for UAV 1 is
# killed (SIGKILL, by its pid) as soon as it exists; with a torch policy its
# start-up (loading libtorch and the model) takes long enough to be sure the
# kill lands in it.
# Usage: startup_kill_test.sh <swarm> <scenario> <domain> <out-dir> <policy>
set -uo pipefail
swarm="$1" scenario="$2" domain="$3" out="$4" policy="$5"
mkdir -p "$out"
log="$out/startup_kill.out"
"$swarm" run "$scenario" --policy "$policy" --episodes 1 --domain "$domain" --quiet >"$log" 2>&1 &
run=$!
fail() { echo "FAILED: $1"; cat "$log"; kill $run 2>/dev/null; wait $run 2>/dev/null; exit 1; }
pid=
for _ in $(seq 1000); do
  pid=$(pgrep -f "swarm-agent --uav 1 .*--domain $domain( |$)" | head -1)
  [[ -n "$pid" ]] && break
  sleep 0.005
done
[[ -n "$pid" ]] || fail "no agent for UAV 1 on domain $domain"
kill -KILL "$pid"
start=$SECONDS
wait $run || fail "swarm run failed after an agent was killed while starting"
grep -q "swarm-agent --uav 1 (pid $pid) was killed by signal 9 (Killed) while the run was starting; started it again" "$log" ||
  fail "the run does not say it started the agent again"
echo "agent killed while starting; started again; the run completed in $((SECONDS - start)) s"
