#!/usr/bin/env bash
# Fast DDS reads the running swarm (issue 28, item 5): a swarm run over
# Cyclone DDS on loopback, and a Fast DDS reader built from idl/swarm.idl by
# fastddsgen that must take whole view frames from it: swarm::ViewFrame on
# swarm_view, then, with the run started with ROS 2 names (--ros2-names),
# swarm_msgs::msg::dds_::ViewFrame_ on rt/swarm/view, what a ROS 2 subscriber
# over rmw_cyclonedds asks for. Each run is stopped by its own pid.
# Usage: fastdds_reader_test.sh <swarm> <reader> <scenario> <domain> <out dir>
set -uo pipefail
swarm="$1" reader="$2" scenario="$3" domain="$4" out="$5"
mkdir -p "$out"

# naming ("swarm" or "ros2"), the type and topic the reader must report.
read_run() {
  local naming="$1" expected="$2" run rc
  local names=() reader_args=()
  [[ "$naming" == ros2 ]] && names=(--ros2-names) reader_args=(--ros2)
  # Slowed down (3 ms a decision) so that the run outlasts discovery.
  "$swarm" run "$scenario" --episodes 6 --decision-delay-ms 3 --domain "$domain" --quiet "${names[@]}" \
    >"$out/fastdds_run_$naming.out" 2>&1 &
  run=$!
  "$reader" "$domain" 5 30 "${reader_args[@]}" >"$out/fastdds_reader_$naming.out" 2>&1
  rc=$?
  kill "$run" 2>/dev/null
  wait "$run" 2>/dev/null
  cat "$out/fastdds_reader_$naming.out"
  [[ $rc -eq 0 ]] || { echo "FAILED ($naming): the Fast DDS reader took no whole frames (rc $rc)"; cat "$out/fastdds_run_$naming.out"; exit 1; }
  grep -q "^type $expected, domain" "$out/fastdds_reader_$naming.out" &&
    grep -Eq "^frame: episode [0-9]+ t [0-9]+ grid 50 uavs 3 mass_t 2500 of 2500 cells" "$out/fastdds_reader_$naming.out" ||
    { echo "FAILED ($naming): the frames are not the default scenario's"; exit 1; }
}
read_run swarm "swarm::ViewFrame on topic swarm_view"
read_run ros2 "swarm_msgs::msg::dds_::ViewFrame_ on topic rt/swarm/view"
echo "Fast DDS 2.9 took the swarm's view frames, under our names and under ROS 2's"
