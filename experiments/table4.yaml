# The paper's Table 4 (and Figure 3's policies): every method trained with one
# equal budget, evaluated on 200 seeds that training never saw.
name: table4
description: |
  Table 4 of the paper on this model: the paper's greedy (`least-visited`, Least-Visited
  Greedy, first and the baseline of every paired difference), our stronger `coverage-greedy`
  (not in the paper), MARL-DSC, PPO, QMIX and MAPPO without the AoI-DS features (`vanilla`),
  and AoI-DS-PPO, AoI-DS-MAPPO and AoI-DS-QMIX (`aoi_ds`), each
  trained from scratch with reinforcement learning alone for the same budget of **3,000,000
  env steps** (seed 0, the learning rate annealed to 0 over the budget; ~12–20 minutes each
  on the 2-core VM, ~1 hour for the manifest with `--jobs 2`), then played on seeds 0..199
  (training draws its worlds from derived seeds, never these).

  Each trained policy plays with its own training's belief model and features (what it
  observes, whether stale evidence is ψ-weighted, what it was rewarded for), so **return**
  is each method's own reward; **task return** (200 · targets found − length) is the part
  of the reward every method shares, and compares across rows. MARL-DSC is MAPPO on the
  paper's task whose UAVs observe a Bayesian target-probability map instead of the DS masses
  (`scenarios/marl_dsc.yaml`, `belief.observed: bayes`, with the "w/o AoI" switches; claims
  and reward are every method's: docs/model.md §8).

  What differs from the paper: the budget (the paper's is not stated; a larger one lifts
  QMIX most, which is still learning at 3M steps), one training seed per method (the
  `convergence` manifest trains four), and the model itself (docs/model.md).
trainings:
  - {id: mappo, algo: mappo, scenario: scenarios/default.yaml, features: vanilla, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: ppo, algo: ppo, scenario: scenarios/default.yaml, features: vanilla, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: qmix, algo: qmix, scenario: scenarios/default.yaml, features: vanilla, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: marl_dsc, algo: mappo, scenario: scenarios/marl_dsc.yaml, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: aoi_ds_ppo, algo: ppo, scenario: scenarios/default.yaml, features: aoi_ds, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: aoi_ds_mappo, algo: mappo, scenario: scenarios/default.yaml, features: aoi_ds, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: aoi_ds_qmix, algo: qmix, scenario: scenarios/default.yaml, features: aoi_ds, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
evaluations:
  - id: default
    scenario: scenarios/default.yaml
    episodes: 200
    seed: 0
    policies: [least-visited, coverage-greedy, marl_dsc, ppo, qmix, mappo, aoi_ds_ppo, aoi_ds_mappo, aoi_ds_qmix]
  - id: urban
    scenario: scenarios/urban.yaml
    episodes: 200
    seed: 0
    policies: [least-visited, coverage-greedy, marl_dsc, ppo, qmix, mappo, aoi_ds_ppo, aoi_ds_mappo, aoi_ds_qmix]
