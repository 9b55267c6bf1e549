#!/usr/bin/env bash
# Hot swap: a policy command makes a running agent load another policy at a
# tick boundary and acknowledge it; a failed load keeps the old policy and
# says why; the run goes on and completes with the swapped policy in force,
# and its summary lists the swaps. A spec that cannot parse and a UAV the run
# lacks fail at once, before anything is sent. With a checkpoint, UAV 1 is
# then swapped to it by a path relative to where swarm policy runs.
# Usage: hot_swap_test.sh <swarm> <scenario> <domain> <out-dir> [checkpoint.pt]
set -uo pipefail
swarm="$1" scenario="$2" domain="$3" out="$4" checkpoint="${5:-}"
# Slowed down (2 ms a decision) so that the commands land well before the end.
"$swarm" run "$scenario" --episodes 15 --decision-delay-ms 2 --domain "$domain" --quiet >"$out/hot_swap.out" 2>&1 &
run=$!
stop() { kill "$run" 2>/dev/null; wait "$run" 2>/dev/null; }
swapped=$("$swarm" policy --uav 1 --policy random --domain "$domain") || { echo "FAILED: swap: $swapped"; stop; exit 1; }
[[ "$swapped" == *"policy random in force from step"*"(swapped)"* ]] || { echo "FAILED: $swapped"; stop; exit 1; }
unknown=$("$swarm" policy --uav 1 --policy nonsense --domain "$domain" 2>&1)
[[ $? -eq 2 && "$unknown" == *"unknown policy 'nonsense'; allowed: least-visited (the paper's Least-Visited Greedy), coverage-greedy"* ]] ||
  { echo "FAILED: a spec that cannot parse was not refused at once: $unknown"; stop; exit 1; }
missing_uav=$("$swarm" policy --uav 7 --policy random --domain "$domain" 2>&1)
[[ $? -eq 2 && "$missing_uav" == *"--uav 7: the run on domain $domain has 3 UAVs (0..2)"* ]] ||
  { echo "FAILED: a UAV the run lacks was not refused at once: $missing_uav"; stop; exit 1; }
# A file that is no model: the agent refuses it and keeps its policy.
refused=$("$swarm" policy --uav 1 --policy "torch:$scenario" --domain "$domain")
refused_rc=$?
[[ $refused_rc -eq 1 && "$refused" == *"kept random: "*"(refused)"* ]] ||
  { echo "FAILED: a file that is no model was not refused: $refused ($refused_rc)"; stop; exit 1; }
if [[ -n "$checkpoint" ]]; then
  learned=$(cd "$(dirname "$checkpoint")" && "$swarm" policy --uav 1 --policy "torch:$(basename "$checkpoint")" --domain "$domain") ||
    { echo "FAILED: swap to the checkpoint: $learned"; stop; exit 1; }
  [[ "$learned" == *"policy torch:$checkpoint in force from step"*"(swapped)"* ]] || { echo "FAILED: $learned"; stop; exit 1; }
fi
wait "$run" || { echo "FAILED: swarm run failed"; cat "$out/hot_swap.out"; exit 1; }
grep -q "^policy swaps (swarm policy):" "$out/hot_swap.out" &&
  grep -q "^  UAV 1: policy random in force from step .* (swapped)" "$out/hot_swap.out" &&
  grep -q "^  UAV 1: kept random: .* (refused)" "$out/hot_swap.out" ||
  { echo "FAILED: the run's summary does not list the swaps"; cat "$out/hot_swap.out"; exit 1; }
# Greedy everywhere gives this digest; with UAV 1 random from some step on the trajectory differs.
greedy=$("$swarm" episode "$scenario" --episodes 15 --quiet | grep '^digest')
grep -q "^$greedy" "$out/hot_swap.out" && { echo "FAILED: the swap changed nothing"; exit 1; }
echo "$swapped"
echo "$unknown"
echo "$missing_uav"
echo "$refused"
[[ -z "$checkpoint" ]] || echo "$learned"
