#!/usr/bin/env bash
# A Python-trained policy flies in the swarm (issue 27, item 5): the example
# trains a small policy on the batched env for a few updates, exports it as
# TorchScript; `swarm episode` and `swarm run` (the agents over DDS) fly it
# with identical JSON lines; then `swarm policy` hot-swaps it into a running
# swarm (tests/hot_swap_test.sh, with the exported file as the checkpoint).
# Usage: train_export_fly.sh <swarm> <source dir> <domain> <out dir>
set -uo pipefail
swarm="$1" source="$2" domain="$3" out="$4"
mkdir -p "$out"
tiny="$source/scenarios/tiny.yaml"
/usr/bin/python3 "$source/python/examples/train_policy.py" --scenario "$tiny" --steps 1024 --envs 8 \
  --rollout 32 --threads 1 --eval-episodes 2 --out "$out/python_policy.pt" >"$out/train.out" 2>&1 ||
  { echo "FAILED: training in Python"; cat "$out/train.out"; exit 1; }
grep -q "wrote $out/python_policy.pt" "$out/train.out" || { echo "FAILED: no policy written"; cat "$out/train.out"; exit 1; }
common=("$tiny" --policy "torch:$out/python_policy.pt" --episodes 2 --seed 4 --quiet)
"$swarm" episode "${common[@]}" --json "$out/episode.jsonl" >/dev/null 2>"$out/episode.err" ||
  { echo "FAILED: swarm episode with the Python policy"; cat "$out/episode.err"; exit 1; }
timeout 120 "$swarm" run "${common[@]}" --domain "$domain" --json "$out/run.jsonl" >/dev/null 2>"$out/run.err" ||
  { echo "FAILED: swarm run with the Python policy"; cat "$out/run.err"; exit 1; }
# swarm run's lines end with its own fields, from "mode" on (timing, faults).
sed -E 's/,"mode":.*\}$/}/' "$out/run.jsonl" >"$out/run.trimmed.jsonl"
cmp -s "$out/episode.jsonl" "$out/run.trimmed.jsonl" && [[ -s "$out/episode.jsonl" ]] ||
  { echo "FAILED: the Python policy in the agents differs from in process"; cat "$out/episode.jsonl" "$out/run.jsonl"; exit 1; }
"$source/tests/hot_swap_test.sh" "$swarm" "$source/scenarios/default.yaml" "$domain" "$out" "$out/python_policy.pt" ||
  { echo "FAILED: hot swap of the Python policy"; exit 1; }
echo "a Python-trained policy: identical in process and over DDS, hot-swapped into a running swarm"
tail -3 "$out/train.out"
