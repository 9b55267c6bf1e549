#!/usr/bin/env bash
# The ground station killed mid-run: swarm run must stop every process it
# started, exit non-zero and name the ground station.
# Usage: gs_fault_test.sh <swarm> <scenario> <domain> <out-dir>
set -uo pipefail
swarm="$1" scenario="$2" domain="$3" out="$4"
"$swarm" run "$scenario" --episodes 50 --domain "$domain" --quiet >"$out/gs_fault.out" 2>"$out/gs_fault.err" &
run=$!
# Wait for the run to be under way, then kill its ground station by pid.
gs=""
for _ in $(seq 1 100); do
  gs=$(pgrep -f -x ".*swarm-gs --domain $domain" | head -1 || true)
  [[ -n "$gs" ]] && break
  sleep 0.1
done
if [[ -z "$gs" ]]; then kill "$run"; echo "FAILED: no swarm-gs for domain $domain"; exit 1; fi
sleep 1
kill -9 "$gs"
for _ in $(seq 1 100); do kill -0 "$run" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$run" 2>/dev/null; then kill "$run"; echo "FAILED: swarm run went on without its ground station"; exit 1; fi
wait "$run"
rc=$?
cat "$out/gs_fault.err"
[[ $rc -ne 0 ]] || { echo "FAILED: swarm run exited 0"; exit 1; }
grep -q "swarm-gs (pid $gs) was killed by signal 9 (Killed); stopped the others" "$out/gs_fault.err" ||
  { echo "FAILED: the error does not name the ground station"; exit 1; }
# Nothing it started is left running.
if pgrep -f -- "--domain $domain" >/dev/null; then echo "FAILED: processes left running"; exit 1; fi
echo "ground station killed: swarm run stopped everything and exited $rc"
