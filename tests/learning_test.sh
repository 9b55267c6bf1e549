#!/usr/bin/env bash
# A small fixed-seed learning test: MAPPO trained for ~50k steps on
# scenarios/tiny.yaml beats the random policy on 100 held-out episodes.
# Usage: learning_test.sh <swarm> <source-dir> <out-dir>
set -uo pipefail
swarm="$1" source="$2" out="$3/learning"
rm -rf "$out" && mkdir -p "$out"
scenario="$source/scenarios/tiny.yaml"
"$swarm" train --algo mappo --scenario "$scenario" --steps 49152 --seed 3 --out "$out/run" --quiet ||
  { echo "FAILED: training"; exit 1; }
# Evaluation seeds 1000.. are not among training's (derived from the run seed).
evaluate() { "$swarm" episode "$scenario" --policy "$1" --episodes 100 --seed 1000 --quiet; }
metric() { awk -v m="$1" '$1 == m { print $2 } $1" "$2 == m { print $3 }'; }
learned=$(evaluate "torch:$out/run") || { echo "FAILED: evaluating the checkpoint"; exit 1; }
random=$(evaluate random)
lr=$(metric return <<<"$learned") ls=$(metric "success rate" <<<"$learned")
rr=$(metric return <<<"$random") rs=$(metric "success rate" <<<"$random")
echo "MAPPO: return $lr success $ls; random: return $rr success $rs"
# Random: return ~480, success ~0.43. Clearly better: +80 return and +0.15 success.
awk -v lr="$lr" -v ls="$ls" -v rr="$rr" -v rs="$rs" 'BEGIN { exit !(lr >= rr + 80 && ls >= rs + 0.15) }' ||
  { echo "FAILED: MAPPO does not clearly beat random"; exit 1; }
echo "PASSED"
