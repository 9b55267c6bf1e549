#!/usr/bin/env bash
# What does DDS Security cost? Lockstep ticks/s of the same run (default
# scenario, 20 episodes, seeds 0..19) unsecured and with --secure (every
# process authenticated, its permissions checked, discovery, liveliness and
# data encrypted: docs/security.md); alternated, 3 rounds each. Also the
# start-up: the wall time of a 1-episode run either way.
# Usage: scripts/bench_security.sh [build-dir]   (BENCHMARKS.md, "DDS Security")
set -euo pipefail
cd "$(dirname "$0")/.."
swarm="${1:-build}/bin/swarm"
domain=92
scenario=scenarios/default.yaml
pki=$(mktemp -d)
trap 'rm -rf "$pki"' EXIT
"$swarm" pki init "$pki" --force >/dev/null
ticks() { grep -o '[0-9]* ticks/s' | grep -o '^[0-9]*'; }
run() { "$swarm" run "$scenario" --episodes 20 --domain "$domain" --quiet "$@" | ticks; }
wall() { local t0 t1; t0=$(date +%s.%N); "$swarm" run "$scenario" --domain "$domain" --quiet "$@" >/dev/null; t1=$(date +%s.%N);
         echo "$t0 $t1" | awk '{printf "%.2f", $2 - $1}'; }
for round in 1 2 3; do
  plain=$(run)
  secured=$(run --secure "$pki")
  echo "round $round: unsecured $plain ticks/s, secured $secured ticks/s"
done
for round in 1 2 3; do
  echo "start-up round $round: 1-episode run $(wall) s unsecured, $(wall --secure "$pki") s secured"
done
