#!/usr/bin/env bash
# Hot swap: a policy command makes a running agent load another policy at a
# tick boundary and acknowledge it; a failed load keeps the old policy and
# says why; the run goes on and completes with the swapped policy in force.
# With a checkpoint, UAV 1 is then swapped to it, and a file that is no
# checkpoint is refused with the torch policy kept.
# Usage: hot_swap_test.sh <swarm> <scenario> <domain> <out-dir> [checkpoint.pt]
set -uo pipefail
swarm="$1" scenario="$2" domain="$3" out="$4" checkpoint="${5:-}"
# Slowed down (2 ms a decision) so that the commands land well before the end.
"$swarm" run "$scenario" --episodes 15 --decision-delay-ms 2 --domain "$domain" --quiet >"$out/hot_swap.out" 2>&1 &
run=$!
stop() { kill "$run" 2>/dev/null; wait "$run" 2>/dev/null; }
swapped=$("$swarm" policy --uav 1 --policy random --domain "$domain") || { echo "FAILED: swap: $swapped"; stop; exit 1; }
[[ "$swapped" == *"policy random in force from step"*"(swapped)"* ]] || { echo "FAILED: $swapped"; stop; exit 1; }
refused=$("$swarm" policy --uav 1 --policy nonsense --domain "$domain")
refused_rc=$?
[[ $refused_rc -eq 1 && "$refused" == *"kept random: unknown policy 'nonsense'"*"(refused)"* ]] ||
  { echo "FAILED: a bad policy was not refused: $refused ($refused_rc)"; stop; exit 1; }
if [[ -n "$checkpoint" ]]; then
  learned=$("$swarm" policy --uav 1 --policy "torch:$checkpoint" --domain "$domain") ||
    { echo "FAILED: swap to the checkpoint: $learned"; stop; exit 1; }
  [[ "$learned" == *"policy torch:$checkpoint in force from step"*"(swapped)"* ]] || { echo "FAILED: $learned"; stop; exit 1; }
  not_a_model=$("$swarm" policy --uav 1 --policy "torch:$scenario" --domain "$domain")
  [[ $? -eq 1 && "$not_a_model" == *"kept torch:$checkpoint: '$scenario' is neither a swarm checkpoint nor a TorchScript module"*"(refused)"* ]] ||
    { echo "FAILED: a file that is no model was not refused: $not_a_model"; stop; exit 1; }
fi
wait "$run" || { echo "FAILED: swarm run failed"; cat "$out/hot_swap.out"; exit 1; }
# Greedy everywhere gives this digest; with UAV 1 random from some step on the trajectory differs.
greedy=$("$swarm" episode "$scenario" --episodes 15 --quiet | grep '^digest')
grep -q "^$greedy" "$out/hot_swap.out" && { echo "FAILED: the swap changed nothing"; exit 1; }
echo "$swapped"
echo "$refused"
[[ -z "$checkpoint" ]] || { echo "$learned"; echo "$not_a_model"; }
