#!/usr/bin/env bash
# Fast DDS reads the running swarm (issue 28, item 5): a swarm run over
# Cyclone DDS on loopback, and a Fast DDS reader built from idl/swarm.idl by
# fastddsgen that must take whole view frames (swarm::ViewFrame on
# swarm_view) from it. The run is stopped by its own pid.
# Usage: fastdds_reader_test.sh <swarm> <reader> <scenario> <domain> <out dir>
set -uo pipefail
swarm="$1" reader="$2" scenario="$3" domain="$4" out="$5"
mkdir -p "$out"
# Slowed down (3 ms a decision) so that the run outlasts discovery.
"$swarm" run "$scenario" --episodes 6 --decision-delay-ms 3 --domain "$domain" --quiet >"$out/fastdds_run.out" 2>&1 &
run=$!
stop() { kill "$run" 2>/dev/null; wait "$run" 2>/dev/null; }
"$reader" "$domain" 5 30 >"$out/fastdds_reader.out" 2>&1
rc=$?
stop
cat "$out/fastdds_reader.out"
[[ $rc -eq 0 ]] || { echo "FAILED: the Fast DDS reader took no whole frames from the swarm (rc $rc)"; cat "$out/fastdds_run.out"; exit 1; }
grep -q "^type swarm::ViewFrame on topic swarm_view" "$out/fastdds_reader.out" &&
  grep -Eq "^frame: episode [0-9]+ t [0-9]+ grid 50 uavs 3 mass_t 2500 of 2500 cells" "$out/fastdds_reader.out" ||
  { echo "FAILED: the frames are not the default scenario's"; exit 1; }
echo "Fast DDS 2.9 took the swarm's view frames"
