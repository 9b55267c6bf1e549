# Issue 39, item 3: every learned row of Table 4 and every variant of the
# ablation (Table 6) trained with five seeds, so that each comparison of
# learned policies rests on training runs, not on one lucky draw.
name: seeds
description: |
  Table 4's learned rows (vanilla MAPPO, PPO and QMIX; AoI-DS-PPO, -MAPPO and -QMIX; MARL-DSC)
  and the ablation's variants (w/o AoI, w/o belief guidance, vanilla; on the default and the
  urban scenario) each trained from scratch with **seeds 0, 1, 2, 3 and 4** at the table's
  recipe: **3,000,000 env steps**, the learning rate annealed to 0 over the budget, a
  checkpoint every 1M. Every final policy is played on seeds 0..199 of the scenario it is
  evaluated on, beside the paper's greedy (`least-visited`, first) and our `coverage-greedy`.

  Seed 0 of each training is the recipe of `table4.yaml`'s and `ablation.yaml`'s single
  runs, and seeds 0–3 of AoI-DS-PPO, -MAPPO and -QMIX are `convergence.yaml`'s (training is
  deterministic for a seed and build, so they give back those runs bit for bit); the
  ablation's `full` and `vanilla` on the default scenario are Table 4's `aoi_ds_mappo` and
  `mappo` (the same recipe), so they are trained once. 65 trainings of 5–30 minutes each:
  ~6–8 hours at `--jobs 2` on the 2-core VM; the evaluations, ~15 minutes, wait for them.

  The report aggregates over training seeds: per learner, the mean and interquartile mean
  (IQM) of each metric over its five runs with stratified bootstrap intervals, the
  probability of improvement of each named pair, and a performance profile
  (docs/experiments.md, "Several training seeds").
trainings:
  - {id: aoi_ds_mappo, algo: mappo, scenario: scenarios/default.yaml, features: aoi_ds, seeds: [0, 1, 2, 3, 4],
     steps: 3000000, options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: marl_dsc, algo: mappo, scenario: scenarios/marl_dsc.yaml, seeds: [0, 1, 2, 3, 4], steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: no_aoi, algo: mappo, scenario: scenarios/default.yaml, features: no_aoi, seeds: [0, 1, 2, 3, 4],
     steps: 3000000, options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: aoi_ds_ppo, algo: ppo, scenario: scenarios/default.yaml, features: aoi_ds, seeds: [0, 1, 2, 3, 4],
     steps: 3000000, options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: aoi_ds_qmix, algo: qmix, scenario: scenarios/default.yaml, features: aoi_ds, seeds: [0, 1, 2, 3, 4],
     steps: 3000000, options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: urban_full, algo: mappo, scenario: scenarios/urban.yaml, features: aoi_ds, seeds: [0, 1, 2, 3, 4],
     steps: 3000000, options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: urban_no_aoi, algo: mappo, scenario: scenarios/urban.yaml, features: no_aoi, seeds: [0, 1, 2, 3, 4],
     steps: 3000000, options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: no_belief, algo: mappo, scenario: scenarios/default.yaml, features: no_belief, seeds: [0, 1, 2, 3, 4],
     steps: 3000000, options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: mappo, algo: mappo, scenario: scenarios/default.yaml, features: vanilla, seeds: [0, 1, 2, 3, 4],
     steps: 3000000, options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: ppo, algo: ppo, scenario: scenarios/default.yaml, features: vanilla, seeds: [0, 1, 2, 3, 4],
     steps: 3000000, options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: qmix, algo: qmix, scenario: scenarios/default.yaml, features: vanilla, seeds: [0, 1, 2, 3, 4],
     steps: 3000000, options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: urban_no_belief, algo: mappo, scenario: scenarios/urban.yaml, features: no_belief, seeds: [0, 1, 2, 3, 4],
     steps: 3000000, options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: urban_vanilla, algo: mappo, scenario: scenarios/urban.yaml, features: vanilla, seeds: [0, 1, 2, 3, 4],
     steps: 3000000, options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
evaluations:
  - id: table4_default
    scenario: scenarios/default.yaml
    episodes: 200
    seed: 0
    policies: [least-visited, coverage-greedy, marl_dsc, ppo, qmix, mappo, aoi_ds_ppo, aoi_ds_mappo, aoi_ds_qmix]
  - id: table4_urban
    scenario: scenarios/urban.yaml
    episodes: 200
    seed: 0
    policies: [least-visited, coverage-greedy, marl_dsc, ppo, qmix, mappo, aoi_ds_ppo, aoi_ds_mappo, aoi_ds_qmix]
  - id: ablation_default
    scenario: scenarios/default.yaml
    episodes: 200
    seed: 0
    policies: [aoi_ds_mappo, no_aoi, no_belief, mappo]
  - id: ablation_urban
    scenario: scenarios/urban.yaml
    episodes: 200
    seed: 0
    policies: [urban_full, urban_no_aoi, urban_no_belief, urban_vanilla]
