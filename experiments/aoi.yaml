# Where freshness matters: the freshness rate η swept on the default and urban
# scenarios for the two greedies and AoI-DS-MAPPO.
name: aoi
description: |
  Where the age-of-information weighting matters. ψ = exp(−η·age) down-weights evidence
  that waited on board; η = 0 weighs it fully, 0.005 about as the map's own decay (0.995 a
  step) would have, 0.05 is the default. Swept over η ∈ {0, 0.005, 0.05, 0.2, 0.5} on the
  default scenario (2 zones of radius 4) and on urban (6 zones of radius 6), for the paper's
  greedy (`least-visited`, which reads no belief: ψ changes nothing it sees, only the map
  its claims come from), our `coverage-greedy` and the shipped AoI-DS-MAPPO
  (`policies/trained/aoi_ds_mappo.pt`, trained on the default at η = 0.05 under w_v = 250
  and **evaluated as trained** at every η and on urban), 300 episodes a point on
  seeds 0..299. "blocked UAV-steps" gives how much each scenario blocks: divide by K × length
  for the blocked fraction of UAV-steps. Evaluations only: 1 min 48 s with `--jobs 1` on the 2-core VM (beside a training).

  Table 4's AoI-DS-against-vanilla rows and Table 6 on urban are in the `table4` (its
  `urban` evaluation) and `ablation` (its `urban_*` trainings) manifests.
evaluations:
  - id: default
    scenario: scenarios/default.yaml
    episodes: 300
    seed: 0
    policies: [least-visited, coverage-greedy, torch:policies/trained/aoi_ds_mappo.pt]
    sweep: {key: aoi.rate, values: [0, 0.005, 0.05, 0.2, 0.5]}
  - id: urban
    scenario: scenarios/urban.yaml
    episodes: 300
    seed: 0
    policies: [least-visited, coverage-greedy, torch:policies/trained/aoi_ds_mappo.pt]
    sweep: {key: aoi.rate, values: [0, 0.005, 0.05, 0.2, 0.5]}
