# The paper's Table 6: AoI-DS-MAPPO without its parts, on the default scenario
# and on urban (six zones of radius 6: ~6× the blocked UAV-steps).
name: ablation
description: |
  Table 6 of the paper on this model: MAPPO with the full AoI-DS features (`aoi_ds`),
  without the AoI parts (`no_aoi`: no ψ weighting, no freshness input, no freshness penalty),
  without belief guidance (`no_belief`: no belief planes, no evidence reward) and without
  both (`vanilla`); each trained from scratch for **3,000,000 env steps** (seed 0, the
  learning rate annealed over the budget, 6–41 minutes each on the 2-core VM depending on what
  else runs (the report lists each), ~1.5–2.5 hours for
  the manifest with `--jobs 2`) on the scenario it is evaluated on, then played on seeds
  0..199 with its own features. Task return (200 · targets found − length) compares across
  rows; return is each variant's own reward. Each scenario is evaluated twice on the same
  seeds: the variants paired against the full features (`default`, `urban`: Table 6's
  comparison), and with the paper's greedy first (`default_baselines`, `urban_baselines`:
  `least-visited`, then our `coverage-greedy`, then the variants, paired against
  least-visited).

  What differs from the paper: one training seed per variant, the budget, and the model
  (docs/model.md); urban is this project's harder setting for the AoI parts (the default
  scenario blocks ~12 UAV-steps an episode under coverage-greedy, urban ~66).
trainings:
  - {id: full, algo: mappo, scenario: scenarios/default.yaml, features: aoi_ds, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: no_aoi, algo: mappo, scenario: scenarios/default.yaml, features: no_aoi, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: no_belief, algo: mappo, scenario: scenarios/default.yaml, features: no_belief, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: vanilla, algo: mappo, scenario: scenarios/default.yaml, features: vanilla, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: urban_full, algo: mappo, scenario: scenarios/urban.yaml, features: aoi_ds, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: urban_no_aoi, algo: mappo, scenario: scenarios/urban.yaml, features: no_aoi, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: urban_no_belief, algo: mappo, scenario: scenarios/urban.yaml, features: no_belief, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: urban_vanilla, algo: mappo, scenario: scenarios/urban.yaml, features: vanilla, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
evaluations:
  - id: default
    scenario: scenarios/default.yaml
    episodes: 200
    seed: 0
    policies: [full, no_aoi, no_belief, vanilla]
  - id: default_baselines
    scenario: scenarios/default.yaml
    episodes: 200
    seed: 0
    policies: [least-visited, coverage-greedy, full, no_aoi, no_belief, vanilla]
  - id: urban
    scenario: scenarios/urban.yaml
    episodes: 200
    seed: 0
    policies: [urban_full, urban_no_aoi, urban_no_belief, urban_vanilla]
  - id: urban_baselines
    scenario: scenarios/urban.yaml
    episodes: 200
    seed: 0
    policies: [least-visited, coverage-greedy, urban_full, urban_no_aoi, urban_no_belief, urban_vanilla]
