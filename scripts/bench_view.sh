#!/usr/bin/env bash
# Does a viewer slow the run? Lockstep ticks/s of the same run (default
# scenario, 20 episodes, seeds 0..19) without a viewer, with `swarm view`
# attached and a page's event stream open, and with --record; alternated, 3
# rounds each. Then the page's update rate during a real-time run.
# Usage: scripts/bench_view.sh [build-dir]   (BENCHMARKS.md, "swarm view")
set -euo pipefail
cd "$(dirname "$0")/.."
swarm="${1:-build}/bin/swarm"
domain=91 port=18391
scenario=scenarios/default.yaml
ticks() { grep -o '[0-9]* ticks/s' | grep -o '^[0-9]*'; }
run() { "$swarm" run "$scenario" --episodes 20 --domain "$domain" --quiet "$@" | ticks; }

viewer= stream=
trap 'kill $viewer $stream 2>/dev/null || true' EXIT
watch() {  # a viewer on the domain and a page's event stream into $1
  "$swarm" view --domain "$domain" --port "$port" >/dev/null &
  viewer=$!
  sleep 0.5
  curl -sN "http://127.0.0.1:$port/events" >>"$1" &
  stream=$!
  sleep 0.5
}
unwatch() { kill $viewer $stream 2>/dev/null || true; wait $viewer $stream 2>/dev/null || true; viewer= stream=; }
: >/tmp/swarm_bench_view.sse
for round in 1 2 3; do
  alone=$(run)
  watch /tmp/swarm_bench_view.sse
  watched=$(run)
  unwatch
  recorded=$(run --record /tmp/swarm_bench_view.jsonl)
  echo "round $round: alone $alone ticks/s, watched $watched ticks/s, recording $recorded ticks/s"
done
echo "the page received $(grep -c '^data:' /tmp/swarm_bench_view.sse || true) frames over the 3 watched runs"

: >/tmp/swarm_bench_view.rt.sse
watch /tmp/swarm_bench_view.rt.sse
"$swarm" run "$scenario" --mode realtime --episodes 2 --domain "$domain" --quiet >/dev/null &
realtime=$!
sleep 2
before=$(grep -c '^data:' /tmp/swarm_bench_view.rt.sse || true)
sleep 5
after=$(grep -c '^data:' /tmp/swarm_bench_view.rt.sse || true)
echo "real time (dds.tick_hz 50): the page got $(( (after - before) / 5 )) frames/s"
kill $realtime || true
wait $realtime || true
unwatch
