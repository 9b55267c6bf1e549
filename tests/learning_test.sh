#!/usr/bin/env bash
# A small fixed-seed learning test: a learner trained (for the --steps given) on
# scenarios/tiny.yaml beats the random policy on 100 held-out episodes by at
# least MIN_RETURN return and MIN_SUCCESS success rate.
# Usage: learning_test.sh <swarm> <source-dir> <out-dir> <algorithm> <min-return> <min-success> [train options]
set -uo pipefail
swarm="$1" source="$2" out="$3/learning_$4" algorithm="$4" min_return="$5" min_success="$6"
shift 6
rm -rf "$out" && mkdir -p "$out"
scenario="$source/scenarios/tiny.yaml"
"$swarm" train --algo "$algorithm" --scenario "$scenario" --seed 3 --out "$out/run" --quiet "$@" ||
  { echo "FAILED: training"; exit 1; }
# Evaluation seeds 1000.. are not among training's (derived from the run seed).
evaluate() { "$swarm" episode "$scenario" --policy "$1" --episodes 100 --seed 1000 --quiet; }
metric() { awk -v m="$1" '$1 == m { print $2 } $1" "$2 == m { print $3 }'; }
learned=$(evaluate "torch:$out/run") || { echo "FAILED: evaluating the checkpoint"; exit 1; }
random=$(evaluate random)
lr=$(metric return <<<"$learned") ls=$(metric "success rate" <<<"$learned")
rr=$(metric return <<<"$random") rs=$(metric "success rate" <<<"$random")
echo "$algorithm: return $lr success $ls; random: return $rr success $rs"
awk -v lr="$lr" -v ls="$ls" -v rr="$rr" -v rs="$rs" -v mr="$min_return" -v ms="$min_success" \
  'BEGIN { exit !(lr >= rr + mr && ls >= rs + ms) }' ||
  { echo "FAILED: $algorithm does not beat random by +$min_return return and +$min_success success"; exit 1; }
echo "PASSED"
