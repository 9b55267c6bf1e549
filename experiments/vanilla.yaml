# Issue 24, item 4: the vanilla learners' fair chance. Each vanilla learner's
# encoder, budget and discount (the recipe setting most likely to hold it back), chosen
# on validation seeds; the choice then played once on seeds 0..199. Shares
# table4's folder, so its three vanilla trainings (the equal-recipe rows) are
# table4's own.
name: vanilla
description: |
  Issue 24, item 4: vanilla PPO, MAPPO and QMIX (`features: vanilla`: the blockage map and
  the UAV's own cell; no belief, no freshness, no evidence reward) given a fair chance.
  Candidates for each learner, every one trained with seed 0 on the default scenario and
  **chosen on validation seeds 10000..10199** by success rate (then task return):

  - **budget**: table4's recipe (3,000,000 env steps, the rate annealed to 0 over them) and
    its numbered checkpoints at 1M and 2M (`id/1000000`, `id/2000000`): the run stopped
    early;
  - **discount**: γ = 0.99 instead of the default (0.9; QMIX 0.95), because the vanilla
    reward is sparse (200 a verified target, −1 a step) and a sweep pays only many steps
    later;
  - **encoder**: the CNN encoders train at 113 (`paper`) to 266 (`window`) env steps/s on
    this VM against ~6,000 for `compact` (BENCHMARKS.md), so 3M steps would take 3.1 and
    7.4 hours, more than a session; `window` is screened against `compact` at an **equal
    small budget** instead, on MAPPO, the fastest learner: both at 500k env steps, and their
    250k checkpoints. PPO and QMIX take the screen's answer (the same inputs and encoders;
    QMIX's replay of plane observations also costs 180 KB a step). The `paper` encoder (the
    CNN over the whole map, 2.4 times slower again) is screened at 250k only
    (`vanilla_mappo_paper_250k`, its rate annealed over 500k like the others, so it matches
    their 250k checkpoints): ~37 minutes alone at 113 env steps/s (77 on 2026-12-21 beside
    other work). It verified 3.8 targets and no episode on the validation seeds, where
    `compact` and `window` at 250k reached 0.210 and 0.250: `compact` stays the choice.

  Evaluation `chosen` plays each learner's choice on seeds 0..199, with least-visited
  first (every difference paired against it) and `lawnmower` (a memoryless sweep of the
  position alone: what the vanilla inputs allow). Cost on the 2-core VM: three 3M compact
  trainings (~10–20 minutes each alone), the `window` run (~40 minutes alone at ~200 env
  steps/s; 117 minutes on 2026-12-21 beside five other processes), the `paper` run (~37
  minutes alone), a 500k compact run (~2.5 minutes), and ~20 minutes of evaluations (the CNN policies decide slowly); table4's
  three vanilla trainings come first if they are not done.
out: runs/experiments/table4
trainings:
  # The encoder screen, at equal small budgets (first: the CNN runs are the longest jobs).
  - {id: vanilla_mappo_compact_500k, algo: mappo, scenario: scenarios/default.yaml, features: vanilla, steps: 500000,
     options: {lr-anneal: 500000, checkpoint-every: 250000}}
  - {id: vanilla_mappo_window_500k, algo: mappo, scenario: scenarios/default.yaml, features: vanilla, steps: 500000,
     options: {lr-anneal: 500000, checkpoint-every: 250000, encoder: window}}
  # The paper's encoder at the screen's 250k checkpoint: its rate schedule is the 500k runs'
  # (annealed over 500k), so its final policy is their 250k checkpoints' equal in budget and rate.
  - {id: vanilla_mappo_paper_250k, algo: mappo, scenario: scenarios/default.yaml, features: vanilla, steps: 250000,
     options: {lr-anneal: 500000, checkpoint-every: 250000, encoder: paper}}
  # table4's vanilla rows, the same recipe as every AoI-DS row.
  - {id: mappo, algo: mappo, scenario: scenarios/default.yaml, features: vanilla, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: ppo, algo: ppo, scenario: scenarios/default.yaml, features: vanilla, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: qmix, algo: qmix, scenario: scenarios/default.yaml, features: vanilla, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  # A longer horizon.
  - {id: vanilla_mappo_gamma99, algo: mappo, scenario: scenarios/default.yaml, features: vanilla, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000, gamma: 0.99}}
  - {id: vanilla_ppo_gamma99, algo: ppo, scenario: scenarios/default.yaml, features: vanilla, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000, gamma: 0.99}}
  - {id: vanilla_qmix_gamma99, algo: qmix, scenario: scenarios/default.yaml, features: vanilla, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000, gamma: 0.99}}
evaluations:
  - id: validation_mappo
    scenario: scenarios/default.yaml
    episodes: 200
    seed: 10000
    policies: [least-visited, mappo/1000000, mappo/2000000, mappo,
               vanilla_mappo_gamma99/1000000, vanilla_mappo_gamma99/2000000, vanilla_mappo_gamma99]
  - id: validation_ppo
    scenario: scenarios/default.yaml
    episodes: 200
    seed: 10000
    policies: [least-visited, ppo/1000000, ppo/2000000, ppo,
               vanilla_ppo_gamma99/1000000, vanilla_ppo_gamma99/2000000, vanilla_ppo_gamma99]
  - id: validation_qmix
    scenario: scenarios/default.yaml
    episodes: 200
    seed: 10000
    policies: [least-visited, qmix/1000000, qmix/2000000, qmix,
               vanilla_qmix_gamma99/1000000, vanilla_qmix_gamma99/2000000, vanilla_qmix_gamma99]
  - id: validation_encoders
    scenario: scenarios/default.yaml
    episodes: 200
    seed: 10000
    policies: [least-visited, vanilla_mappo_compact_500k/250000, vanilla_mappo_window_500k/250000,
               vanilla_mappo_paper_250k, vanilla_mappo_compact_500k, vanilla_mappo_window_500k]
  # Chosen on the validation seeds above (success, then task return), played once on 0..199:
  # MAPPO table4's run at its 1M checkpoint (0.290; window at 500k 0.195, paper at 250k 0.000, γ 0.99 0.285),
  # PPO with γ = 0.99 at 3M (0.615; table4's 0.205), QMIX table4's run at 3M (0.095).
  - id: chosen
    scenario: scenarios/default.yaml
    episodes: 200
    seed: 0
    policies: [least-visited, lawnmower, mappo/1000000, vanilla_ppo_gamma99, qmix]
  - id: chosen_urban
    scenario: scenarios/urban.yaml
    episodes: 200
    seed: 0
    policies: [least-visited, lawnmower, mappo/1000000, vanilla_ppo_gamma99, qmix]
