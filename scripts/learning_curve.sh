#!/usr/bin/env bash
# The learning curve of a `swarm train` run, as evaluated (not training-window)
# figures: every numbered checkpoint in RUN_DIR played for N episodes (seeds
# SEED..SEED+N-1, default 0..49) on the scenario. Prints a Markdown table. To
# choose a checkpoint, use seeds the final evaluation does not (e.g. 10000).
# Usage: scripts/learning_curve.sh RUN_DIR SCENARIO [EPISODES] [SEED]
set -euo pipefail
run="$1" scenario="$2" episodes="${3:-50}" seed="${4:-0}"
swarm="$(dirname "$0")/../build/bin/swarm"
echo "| env steps | training minutes | return | success | targets | length |"
echo "|---:|---:|---:|---:|---:|---:|"
for checkpoint in "$run"/checkpoint-*.pt; do
  steps=$((10#$(basename "$checkpoint" .pt | cut -d- -f2)))
  minutes=$(awk -F, -v s="$steps" '$2 == s { printf "%.1f", $4 / 60 }' "$run/metrics.csv")
  "$swarm" episode "$scenario" --policy "torch:$checkpoint" --episodes "$episodes" --seed "$seed" --quiet |
    awk -v s="$steps" -v m="$minutes" '
      $1 == "return" { r = $2 } $1" "$2 == "success rate" { p = $3 }
      $1" "$2 == "targets verified" { v = $3 } $1 == "length" { l = $2 }
      END { printf "| %d | %s | %.1f | %.2f | %.2f | %.1f |\n", s, m, r, p, v, l }'
done
