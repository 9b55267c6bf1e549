#!/usr/bin/env bash
# `swarm run` SIGKILLed mid-run cannot stop its children: each of them must
# notice by itself and end (SWARM_LAUNCHER_PID, idl/process.cpp) rather than
# step its episodes to the end for no one. The launcher is killed by its pid
# once its children have run for two seconds; every child it had (found by parent pid)
# must be gone within 10 s.
# Usage: launcher_kill_test.sh <swarm> <scenario> <domain> <out-dir>
set -uo pipefail
swarm="$1" scenario="$2" domain="$3" out="$4"
mkdir -p "$out"
log="$out/launcher_kill.out"
"$swarm" run "$scenario" --episodes 100000 --domain "$domain" >"$log" 2>&1 &
run=$!
children=
stop_children() { [[ -z "$children" ]] || kill -KILL $children 2>/dev/null; }
fail() { echo "FAILED: $1"; cat "$log"; kill -KILL $run 2>/dev/null; stop_children; wait 2>/dev/null; exit 1; }
# Under way: all five children started, and two seconds to join and step.
for _ in $(seq 300); do
  [[ $(pgrep -P $run | wc -l) -eq 5 ]] && break
  sleep 0.1
done
sleep 2
children=$(pgrep -P $run | tr '\n' ' ')
[[ $(wc -w <<<"$children") -eq 5 ]] || fail "expected 5 children (simulator, ground station, 3 agents), found: $children"
kill -KILL $run
wait $run 2>/dev/null
for _ in $(seq 100); do
  alive=
  for pid in $children; do kill -0 "$pid" 2>/dev/null && alive="$alive $pid"; done
  [[ -z "$alive" ]] && break
  sleep 0.1
done
[[ -z "$alive" ]] || fail "still running 10 s after the launcher was killed:$(for p in $alive; do printf ' %s' "$(tr '\0' ' ' </proc/$p/cmdline)"; done)"
echo "launcher killed: its 5 children ($children) ended by themselves"
