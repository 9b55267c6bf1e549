# Issue 25, item 4: where freshness weighting pays. Target speed × blockage ×
# merge rule, for both greedies (and, in the evaluations ending -mappo, the
# moving-world AoI-DS-MAPPO), 200 seeds a point; scripts/freshness_report.py
# pairs every point against no weighting and chooses η on the validation seeds.
name: freshness
description: |
  Where freshness weighting pays (issue 25). Targets on a random walk at speed v ∈ {0 (static),
  0.1, 0.3, 0.6} (P(a move) a step), on the default blockage (2 zones of radius 4,
  `scenarios/default.yaml` with `targets.motion: random_walk`) and the urban one (6 zones of
  radius 6, `scenarios/urban_moving.yaml`), under eight merge rules (docs/model.md §3–4):

  - `none`: no freshness weighting, ψ = 1 (`aoi.rate: 0`), the map decayed by 0.995 a step;
  - `eta<η>`: the paper's ψ = exp(−η·age) at η ∈ {0.01, 0.05 (the default), 0.2, 0.5}, the
    map decayed by 0.995;
  - `law`: the law of motion on both (`belief.ageing: motion`, `aoi.rule: motion`): T
    evidence keeps (1 − v) of its weight a step, N evidence (1 − ρv), a buffered record aged
    alike at its age (static targets: nothing ages);
  - `law_buffered`: the law on buffered records only (the map decayed by 0.995);
  - `law_fused`: the law on the fused map only, buffered records unweighted.

  Policies: the paper's greedy (`least-visited`, which reads no belief: a rule changes only
  the map its claims come from), our `coverage-greedy` (which steers by the map's
  undetermined mass). η is chosen on validation seeds 10000..10199 (the η rules and `none`),
  every rule reported on seeds 0..199.
analysis: scripts/freshness_report.py
evaluation_figures: false  # the analysis draws the study's figures
evaluations:
  - {id: validation_default_none, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rate=0], seed: 10000,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: validation_default_eta0.01, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rate=0.01], seed: 10000,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: validation_default_eta0.05, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rate=0.05], seed: 10000,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: validation_default_eta0.2, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rate=0.2], seed: 10000,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: validation_default_eta0.5, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rate=0.5], seed: 10000,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: validation_urban_none, scenario: scenarios/urban_moving.yaml, set: [aoi.rate=0], seed: 10000,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: validation_urban_eta0.01, scenario: scenarios/urban_moving.yaml, set: [aoi.rate=0.01], seed: 10000,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: validation_urban_eta0.05, scenario: scenarios/urban_moving.yaml, set: [aoi.rate=0.05], seed: 10000,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: validation_urban_eta0.2, scenario: scenarios/urban_moving.yaml, set: [aoi.rate=0.2], seed: 10000,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: validation_urban_eta0.5, scenario: scenarios/urban_moving.yaml, set: [aoi.rate=0.5], seed: 10000,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_default_none, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rate=0], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_default_eta0.01, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rate=0.01], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_default_eta0.05, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rate=0.05], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_default_eta0.2, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rate=0.2], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_default_eta0.5, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rate=0.5], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_default_law, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, belief.ageing=motion, aoi.rule=motion], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_default_law_buffered, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rule=motion], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_default_law_fused, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, belief.ageing=motion, aoi.rate=0], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_urban_none, scenario: scenarios/urban_moving.yaml, set: [aoi.rate=0], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_urban_eta0.01, scenario: scenarios/urban_moving.yaml, set: [aoi.rate=0.01], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_urban_eta0.05, scenario: scenarios/urban_moving.yaml, set: [aoi.rate=0.05], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_urban_eta0.2, scenario: scenarios/urban_moving.yaml, set: [aoi.rate=0.2], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_urban_eta0.5, scenario: scenarios/urban_moving.yaml, set: [aoi.rate=0.5], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_urban_law, scenario: scenarios/urban_moving.yaml, set: [belief.ageing=motion, aoi.rule=motion], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_urban_law_buffered, scenario: scenarios/urban_moving.yaml, set: [aoi.rule=motion], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_urban_law_fused, scenario: scenarios/urban_moving.yaml, set: [belief.ageing=motion, aoi.rate=0], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  # The moving-world AoI-DS-MAPPO (experiments/moving.yaml, policies/trained/README.md),
  # trained on urban_moving under the paper's rules and played as trained under every rule.
  - {id: validation_default_none-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rate=0], seed: 10000,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: validation_default_eta0.01-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rate=0.01], seed: 10000,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: validation_default_eta0.05-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rate=0.05], seed: 10000,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: validation_default_eta0.2-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rate=0.2], seed: 10000,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: validation_default_eta0.5-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rate=0.5], seed: 10000,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: validation_urban_none-mappo, scenario: scenarios/urban_moving.yaml, set: [aoi.rate=0], seed: 10000,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: validation_urban_eta0.01-mappo, scenario: scenarios/urban_moving.yaml, set: [aoi.rate=0.01], seed: 10000,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: validation_urban_eta0.05-mappo, scenario: scenarios/urban_moving.yaml, set: [aoi.rate=0.05], seed: 10000,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: validation_urban_eta0.2-mappo, scenario: scenarios/urban_moving.yaml, set: [aoi.rate=0.2], seed: 10000,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: validation_urban_eta0.5-mappo, scenario: scenarios/urban_moving.yaml, set: [aoi.rate=0.5], seed: 10000,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_default_none-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rate=0], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_default_eta0.01-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rate=0.01], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_default_eta0.05-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rate=0.05], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_default_eta0.2-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rate=0.2], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_default_eta0.5-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rate=0.5], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_default_law-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, belief.ageing=motion, aoi.rule=motion], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_default_law_buffered-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, aoi.rule=motion], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_default_law_fused-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, belief.ageing=motion, aoi.rate=0], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_urban_none-mappo, scenario: scenarios/urban_moving.yaml, set: [aoi.rate=0], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_urban_eta0.01-mappo, scenario: scenarios/urban_moving.yaml, set: [aoi.rate=0.01], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_urban_eta0.05-mappo, scenario: scenarios/urban_moving.yaml, set: [aoi.rate=0.05], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_urban_eta0.2-mappo, scenario: scenarios/urban_moving.yaml, set: [aoi.rate=0.2], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_urban_eta0.5-mappo, scenario: scenarios/urban_moving.yaml, set: [aoi.rate=0.5], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_urban_law-mappo, scenario: scenarios/urban_moving.yaml, set: [belief.ageing=motion, aoi.rule=motion], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_urban_law_buffered-mappo, scenario: scenarios/urban_moving.yaml, set: [aoi.rule=motion], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
  - {id: test_urban_law_fused-mappo, scenario: scenarios/urban_moving.yaml, set: [belief.ageing=motion, aoi.rate=0], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: targets.speed, values: [0, 0.1, 0.3, 0.6]}}
