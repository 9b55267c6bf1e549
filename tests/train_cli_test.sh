#!/usr/bin/env bash
# `swarm train` as a user meets it: checkpoints, metrics, resumption, Ctrl-C,
# refusals with clear messages, and checkpoints as --policy torch:PATH.
# Usage: train_cli_test.sh <swarm> <source-dir> <out-dir> <dds-domain>
set -uo pipefail
swarm="$1" source="$2" out="$3/train_cli" domain="$4"
rm -rf "$out" && mkdir -p "$out"
tiny="$source/scenarios/tiny.yaml"
fail() { echo "FAILED: $*"; exit 1; }
expect_error() {  # expect_error <text> <command...>
  local text="$1"; shift
  local output; output=$("$@" 2>&1) && fail "succeeded: $*"
  [[ "$output" == *"$text"* ]] || fail "'$*' said '$output', not '$text'"
}
rows() { tail -n +2 "$1/metrics.csv" | wc -l; }
last() { tail -n 1 "$1/metrics.csv" | cut -d, -f"$2"; }

small=(--scenario "$tiny" --envs 4 --rollout 16 --quiet)
"$swarm" train --algo mappo "${small[@]}" --steps 1024 --out "$out/a" --checkpoint-every 512 >/dev/null ||
  fail "a short MAPPO run"
[[ $(rows "$out/a") -eq 16 && $(last "$out/a" 2) -eq 1024 ]] || fail "16 updates of 64 steps expected"
[[ -f "$out/a/checkpoint.pt" && -f "$out/a/checkpoint-000000512.pt" && -f "$out/a/checkpoint-000001024.pt" ]] ||
  fail "checkpoints missing: $(ls "$out/a")"
expect_error "already holds a run" "$swarm" train --algo mappo "${small[@]}" --steps 2048 --out "$out/a"
# Before any episode has ended the episode metrics are blank, not 0: after one
# step no target can be verified (one hit leaves m_U = 1/9 > 0.1), so none has.
"$swarm" train --algo mappo --scenario "$tiny" --envs 4 --rollout 1 --batch 4 --quiet --steps 4 --out "$out/b" >/dev/null ||
  fail "a one-step MAPPO run"
[[ "$(sed -n 2p "$out/b/metrics.csv" | cut -d, -f6-9)" == ",,,0" ]] ||
  fail "the first update's episode metrics should be blank: $(sed -n 2p "$out/b/metrics.csv")"
[[ -n "$(last "$out/a" 6)" ]] || fail "later updates should carry the episode metrics"
grep -q " gae_lambda=0.95 entropy_coef=0.01 clip=0.2 " "$out/a/run.txt" || fail "run.txt lacks PPO's settings"
# Settings that a resumed run would ignore, and a learner's flags given to another, are refused.
expect_error "--rollout gives 32, the run has 16" \
  "$swarm" train --algo mappo --scenario "$tiny" --envs 4 --rollout 32 --quiet --steps 2048 --out "$out/a" --resume
expect_error "--lr gives 0.001, the run has 0.0005" \
  "$swarm" train --algo mappo "${small[@]}" --lr 1e-3 --steps 2048 --out "$out/a" --resume
expect_error "--replay is for QMIX; mappo has no use for it" \
  "$swarm" train --algo mappo "${small[@]}" --replay 1000 --steps 64 --out "$out/r1"
expect_error "--imitate is for PPO and MAPPO; QMIX has no use for it" \
  "$swarm" train --algo qmix "${small[@]}" --imitate 1000 --steps 64 --out "$out/r2"
# --steps that is not a whole number of updates says where the run stops, and stops there.
note=$("$swarm" train --algo mappo "${small[@]}" --steps 100 --out "$out/r3" 2>&1 >/dev/null)
[[ "$note" == *"--steps 100 is not a whole number of updates (16 steps × 4 environments each): the run stops at 128"* &&
   $(last "$out/r3" 2) -eq 128 ]] || fail "--steps 100: '$note', last row $(tail -n 1 "$out/r3/metrics.csv")"
# Resumption continues the same run: counters, CSV and run log go on.
"$swarm" train --algo mappo "${small[@]}" --steps 2048 --out "$out/a" --resume >/dev/null || fail "resume"
[[ $(rows "$out/a") -eq 32 && $(last "$out/a" 1) -eq 32 && $(last "$out/a" 2) -eq 2048 ]] ||
  fail "resumed run should end at update 32, step 2048: $(tail -n 1 "$out/a/metrics.csv")"
grep -q " resume " "$out/a/run.txt" || fail "run.txt does not record the resumption"
expect_error "features: checkpoint aoi_weighting,freshness_obs,freshness_penalty,belief_obs,evidence_reward, now belief_obs,evidence_reward" \
  "$swarm" train --algo mappo "${small[@]}" --features no_aoi --steps 4096 --out "$out/a" --resume
expect_error "algorithm: checkpoint mappo, now ppo" "$swarm" train --algo ppo "${small[@]}" --steps 4096 --out "$out/a" --resume
expect_error "no checkpoint at" "$swarm" train --algo mappo "${small[@]}" --steps 4096 --out "$out/none" --resume
expect_error "unknown algorithm 'dqn'; allowed: ppo, mappo, qmix" "$swarm" train --algo dqn "${small[@]}" --steps 64 --out "$out/x"
expect_error "unknown encoder 'vit'; allowed: compact, window, paper" \
  "$swarm" train --algo mappo "${small[@]}" --encoder vit --steps 64 --out "$out/y"
expect_error "--pooled '13': expected an integer in [1, 12]" \
  "$swarm" train --algo mappo "${small[@]}" --pooled 13 --steps 64 --out "$out/y"
expect_error "--window-radius and --pooled shape the compact encoder's input; --encoder paper has no use for them" \
  "$swarm" train --algo mappo "${small[@]}" --encoder paper --window-radius 2 --steps 64 --out "$out/y"
# The compact input's window and pooled map are the run's: recorded, kept in
# its checkpoints and read back when they act.
"$swarm" train --algo mappo "${small[@]}" --window-radius 2 --pooled 4 --steps 64 --out "$out/wp" >/dev/null ||
  fail "a run with --window-radius 2 --pooled 4"
grep -q " window_radius=2 pooled=4 " "$out/wp/run.txt" || fail "run.txt lacks the compact input's shape: $(cat "$out/wp/run.txt")"
"$swarm" info "$out/wp/checkpoint.pt" | grep -q "compact_pooled = 4" || fail "swarm info: $("$swarm" info "$out/wp/checkpoint.pt")"
"$swarm" episode "$tiny" --policy "torch:$out/wp" --episodes 2 --quiet >/dev/null || fail "episode with --pooled 4"
expect_error "--pooled gives 6, the run has 4" \
  "$swarm" train --algo mappo "${small[@]}" --pooled 6 --steps 128 --out "$out/wp" --resume
grep -q " pooled=" "$out/a/run.txt" && fail "run.txt names the default compact input: $(cat "$out/a/run.txt")"

# A checkpoint is a policy; the wrong scenario is refused naming what differs.
in_process=$("$swarm" episode "$tiny" --policy "torch:$out/a" --episodes 3 --quiet | grep '^digest') ||
  fail "episode with a checkpoint"
# The same policy in the agent processes over DDS: the same episodes.
over_dds=$("$swarm" run "$tiny" --policy "torch:$out/a" --episodes 3 --domain "$domain" --quiet | grep '^digest') ||
  fail "swarm run with a checkpoint"
[[ "$in_process" == "$over_dds" ]] || fail "swarm run gave '$over_dds', swarm episode '$in_process'"
expect_error "grid size: checkpoint 12, scenario 50" \
  "$swarm" episode "$source/scenarios/default.yaml" --policy "torch:$out/a/checkpoint.pt" --quiet

# Independent PPO with the paper's encoder, run as policies.
"$swarm" train --algo ppo "${small[@]}" --encoder paper --steps 256 --out "$out/p" >/dev/null || fail "a PPO run"
"$swarm" episode "$tiny" --policy "torch:$out/p" --episodes 2 --quiet >/dev/null || fail "episode with PPO"

# QMIX: the same loop, its replay saved with the checkpoint and restored on resume.
"$swarm" train --algo qmix "${small[@]}" --steps 512 --out "$out/q" >/dev/null || fail "a QMIX run"
kept=$(last "$out/q" 14)
grep -q " epsilon=1->0.05/200000 replay=100000 target_interval=200 n_step=5 dueling=1 double_q=1 " "$out/q/run.txt" ||
  fail "run.txt lacks QMIX's settings: $(cat "$out/q/run.txt")"
"$swarm" train --algo qmix "${small[@]}" --steps 1024 --out "$out/q" --resume >/dev/null || fail "resuming QMIX"
[[ $(rows "$out/q") -eq 16 && $(last "$out/q" 2) -eq 1024 ]] || fail "QMIX resume: $(tail -n 1 "$out/q/metrics.csv")"
# The first resumed update holds the saved steps (rebuilt from seeds and
# actions) and at most the 64 it collected; one that had lost them would hold ≤ 64.
resumed=$(sed -n 10p "$out/q/metrics.csv" | cut -d, -f14)
[[ $kept -gt 64 && $resumed -ge $kept && $resumed -le $((kept + 64)) ]] ||
  fail "QMIX's replay held $kept steps at the stop and $resumed after the first resumed update"
"$swarm" episode "$tiny" --policy "torch:$out/q" --episodes 2 --quiet >/dev/null || fail "episode with QMIX"

# --init: a new run starts from another's networks with settings of its own.
# At a learning rate of 1e-8 its one update moves no decision, so it acts as
# the run it started from.
"$swarm" train --algo mappo "${small[@]}" --steps 64 --lr 1e-8 --init "$out/a" --out "$out/i" >/dev/null || fail "--init"
grep -q " start .* lr=1e-08 .* init=$out/a\$" "$out/i/run.txt" || fail "run.txt does not record --init: $(cat "$out/i/run.txt")"
from_a=$("$swarm" episode "$tiny" --policy "torch-argmax:$out/a" --episodes 3 --quiet | grep '^digest')
from_i=$("$swarm" episode "$tiny" --policy "torch-argmax:$out/i" --episodes 3 --quiet | grep '^digest')
[[ -n "$from_a" && "$from_a" == "$from_i" ]] || fail "--init did not start from $out/a's networks: '$from_i', not '$from_a'"
"$swarm" train --algo qmix "${small[@]}" --steps 64 --lr 1e-8 --init "$out/q" --out "$out/qi" >/dev/null || fail "--init for QMIX"
from_q=$("$swarm" episode "$tiny" --policy "torch:$out/q" --episodes 3 --quiet | grep '^digest')
from_qi=$("$swarm" episode "$tiny" --policy "torch:$out/qi" --episodes 3 --quiet | grep '^digest')
[[ "$from_q" == "$from_qi" ]] || fail "QMIX --init did not start from $out/q's networks: '$from_qi', not '$from_q'"
expect_error "--init: $out/a/checkpoint.pt does not fit this run: grid size: checkpoint 12, scenario 50" \
  "$swarm" train --algo mappo --scenario "$source/scenarios/default.yaml" --quiet --steps 64 --init "$out/a" --out "$out/j"
expect_error "algorithm: checkpoint mappo, now ppo" "$swarm" train --algo ppo "${small[@]}" --steps 64 --init "$out/a" --out "$out/k"
expect_error "--init: $tiny is not a swarm checkpoint" "$swarm" train --algo mappo "${small[@]}" --steps 64 --init "$tiny" --out "$out/l"
expect_error "give one of them" "$swarm" train --algo mappo "${small[@]}" --steps 4096 --init "$out/i" --out "$out/a" --resume

# Deterministic for a seed whatever the update's workers: two runs, 1 and 2
# workers, write the same metrics (all but the wall time and speed columns).
for algo in mappo ppo; do
  for threads in 1 2; do
    "$swarm" train --algo $algo "${small[@]}" --steps 512 --threads $threads --out "$out/d_${algo}_$threads" >/dev/null ||
      fail "$algo with $threads workers"
  done
  diff <(cut -d, -f1-3,6- "$out/d_${algo}_1/metrics.csv") <(cut -d, -f1-3,6- "$out/d_${algo}_2/metrics.csv") >/dev/null ||
    fail "$algo: 1 and 2 update workers gave different metrics"
done

# --lr-anneal N: the learning rate reaches 0 at N steps, so updates after it move nothing.
"$swarm" train --algo mappo "${small[@]}" --steps 256 --lr-anneal 64 --checkpoint-every 64 --out "$out/an" >/dev/null ||
  fail "--lr-anneal"
grep -q "lr_anneal_steps=64" "$out/an/run.txt" || fail "run.txt does not record --lr-anneal"
at_64=$("$swarm" episode "$tiny" --policy "torch-argmax:$out/an/checkpoint-000000064.pt" --episodes 3 --quiet | grep '^digest')
at_256=$("$swarm" episode "$tiny" --policy "torch-argmax:$out/an/checkpoint-000000256.pt" --episodes 3 --quiet | grep '^digest')
[[ -n "$at_64" && "$at_64" == "$at_256" ]] || fail "updates after the annealing ended moved the policy"

# --entropy-anneal N: the entropy bonus falls to 0 at N steps, set each update from the steps
# before it. 64 steps an update, N = 128: the first update (at 0) has the full 0.5 and
# matches a constant-bonus run, the second (at 64) has 0.25 and does not.
"$swarm" train --algo mappo "${small[@]}" --steps 128 --entropy-coef 0.5 --out "$out/ec" >/dev/null ||
  fail "--entropy-coef 0.5"
"$swarm" train --algo mappo "${small[@]}" --steps 128 --entropy-coef 0.5 --entropy-anneal 128 --out "$out/ea" >/dev/null ||
  fail "--entropy-anneal"
grep -q "entropy_coef=0.5 entropy_anneal_steps=128 " "$out/ea/run.txt" || fail "run.txt does not record --entropy-anneal"
[[ "$(sed -n 2p "$out/ea/metrics.csv" | cut -d, -f10-)" == "$(sed -n 2p "$out/ec/metrics.csv" | cut -d, -f10-)" ]] ||
  fail "the first update should have the full entropy bonus"
[[ "$(sed -n 3p "$out/ea/metrics.csv" | cut -d, -f10-)" != "$(sed -n 3p "$out/ec/metrics.csv" | cut -d, -f10-)" ]] ||
  fail "the second update's entropy bonus should be halved"
expect_error "--entropy-anneal is for PPO and MAPPO; QMIX has no use for it" \
  "$swarm" train --algo qmix "${small[@]}" --entropy-anneal 64 --steps 64 --out "$out/eq"
expect_error "--entropy-anneal gives 256, the run has 128" \
  "$swarm" train --algo mappo "${small[@]}" --entropy-coef 0.5 --entropy-anneal 256 --steps 256 --out "$out/ea" --resume

# swarm export: a small policy file that acts as its checkpoint, refused where a full one is needed.
for run in a p q; do
  "$swarm" export "$out/$run" --out "$out/$run.policy.pt" >/dev/null || fail "export $run"
  [[ $(stat -c %s "$out/$run.policy.pt") -lt $(stat -c %s "$out/$run/checkpoint.pt") ]] || fail "export $run is no smaller"
  full=$("$swarm" episode "$tiny" --policy "torch:$out/$run" --episodes 2 --quiet | grep '^digest')
  small_file=$("$swarm" episode "$tiny" --policy "torch:$out/$run.policy.pt" --episodes 2 --quiet | grep '^digest')
  [[ -n "$full" && "$full" == "$small_file" ]] || fail "exported $run acts otherwise: '$small_file', not '$full'"
done
expect_error "holds a policy only" "$swarm" train --algo mappo "${small[@]}" --steps 64 --init "$out/a.policy.pt" --out "$out/m"
expect_error "is not a swarm checkpoint" "$swarm" export "$tiny" --out "$out/n.pt"
expect_error "no checkpoint" "$swarm" export "$out/none" --out "$out/n.pt"

# Ctrl-C saves a checkpoint of the last update and exits 130.
"$swarm" train --algo mappo "${small[@]}" --steps 10000000 --out "$out/c" >"$out/c.out" 2>&1 &
pid=$!
for _ in $(seq 600); do [[ -f "$out/c/metrics.csv" && $(rows "$out/c") -ge 3 ]] && break; sleep 0.1; done
kill -INT "$pid"
wait "$pid"
rc=$?
[[ $rc -eq 130 ]] || { kill "$pid" 2>/dev/null; fail "Ctrl-C: exit $rc, expected 130"; }
grep -q "interrupted at" "$out/c.out" || fail "Ctrl-C: $(cat "$out/c.out")"
steps=$(last "$out/c" 2)
"$swarm" train --algo mappo "${small[@]}" --steps $((steps + 64)) --out "$out/c" --resume >/dev/null ||
  fail "resume after Ctrl-C"
[[ $(last "$out/c" 2) -eq $((steps + 64)) ]] || fail "resume after Ctrl-C did not go on from step $steps"
echo "PASSED"
