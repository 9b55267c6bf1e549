# Issue 26, item 3: does delay from the channel, not only blockage, make
# freshness weighting pay? Burst loss, latency and the uplink budget, one axis at
# a time from the default scenario, static and moving targets, under no
# weighting and the paper's ψ at η = 0.05 and 0.2; both greedies and the
# AoI-DS-MAPPO of each world (the evaluations ending -mappo); 200 seeds a point,
# every rule on the same seeds. scripts/channel_report.py pairs each rule with
# no weighting and writes the verdicts.
name: channel
description: |
  Freshness weighting against the channel (issue 26). From `scenarios/default.yaml` (2 zones of
  radius 4), with static targets and with targets on a random walk at speed 0.3, one channel
  axis at a time (docs/model.md §4, "The channel"):

  - `burst`: Gilbert–Elliott loss, `link.burst.enter` ∈ {0, 0.02, 0.05, 0.1} with
    `leave` 0.2 and a lost step in the bad state (stationary loss 0, 9, 20, 33%, bursts of 5
    steps on average);
  - `latency`: every uplink arrives `link.latency.steps` ∈ {0, 2, 5, 10} steps late;
  - `budget`: `link.uplink_budget` ∈ {0 (none), 80, 50, 42} records a step (a zone is 41), so a
    buffer drains 39, 9 or 1 records a step after a blockage.

  Rules: `none` (ψ = 1, `aoi.rate: 0`), `eta0.05` (the paper's default) and `eta0.2`. Policies:
  `least-visited`, `coverage-greedy`, and AoI-DS-MAPPO (`aoi_ds_mappo.pt` on static targets,
  `aoi_ds_mappo_moving.pt`, trained on urban_moving, on moving ones), played as trained. Seeds
  0..199 for every point; no choice is made, so no validation split is needed.
analysis: scripts/channel_report.py
evaluation_figures: false  # the analysis draws the study's figures
evaluations:
  - {id: static_burst_none, scenario: scenarios/default.yaml, set: [link.burst.leave=0.2, aoi.rate=0], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: link.burst.enter, values: [0, 0.02, 0.05, 0.1]}}
  - {id: static_burst_none-mappo, scenario: scenarios/default.yaml, set: [link.burst.leave=0.2, aoi.rate=0], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo.pt], sweep: {key: link.burst.enter, values: [0, 0.02, 0.05, 0.1]}}
  - {id: static_burst_eta0.05, scenario: scenarios/default.yaml, set: [link.burst.leave=0.2, aoi.rate=0.05], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: link.burst.enter, values: [0, 0.02, 0.05, 0.1]}}
  - {id: static_burst_eta0.05-mappo, scenario: scenarios/default.yaml, set: [link.burst.leave=0.2, aoi.rate=0.05], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo.pt], sweep: {key: link.burst.enter, values: [0, 0.02, 0.05, 0.1]}}
  - {id: static_burst_eta0.2, scenario: scenarios/default.yaml, set: [link.burst.leave=0.2, aoi.rate=0.2], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: link.burst.enter, values: [0, 0.02, 0.05, 0.1]}}
  - {id: static_burst_eta0.2-mappo, scenario: scenarios/default.yaml, set: [link.burst.leave=0.2, aoi.rate=0.2], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo.pt], sweep: {key: link.burst.enter, values: [0, 0.02, 0.05, 0.1]}}
  - {id: static_latency_none, scenario: scenarios/default.yaml, set: [aoi.rate=0], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: link.latency.steps, values: [0, 2, 5, 10]}}
  - {id: static_latency_none-mappo, scenario: scenarios/default.yaml, set: [aoi.rate=0], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo.pt], sweep: {key: link.latency.steps, values: [0, 2, 5, 10]}}
  - {id: static_latency_eta0.05, scenario: scenarios/default.yaml, set: [aoi.rate=0.05], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: link.latency.steps, values: [0, 2, 5, 10]}}
  - {id: static_latency_eta0.05-mappo, scenario: scenarios/default.yaml, set: [aoi.rate=0.05], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo.pt], sweep: {key: link.latency.steps, values: [0, 2, 5, 10]}}
  - {id: static_latency_eta0.2, scenario: scenarios/default.yaml, set: [aoi.rate=0.2], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: link.latency.steps, values: [0, 2, 5, 10]}}
  - {id: static_latency_eta0.2-mappo, scenario: scenarios/default.yaml, set: [aoi.rate=0.2], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo.pt], sweep: {key: link.latency.steps, values: [0, 2, 5, 10]}}
  - {id: static_budget_none, scenario: scenarios/default.yaml, set: [aoi.rate=0], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: link.uplink_budget, values: [0, 80, 50, 42]}}
  - {id: static_budget_none-mappo, scenario: scenarios/default.yaml, set: [aoi.rate=0], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo.pt], sweep: {key: link.uplink_budget, values: [0, 80, 50, 42]}}
  - {id: static_budget_eta0.05, scenario: scenarios/default.yaml, set: [aoi.rate=0.05], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: link.uplink_budget, values: [0, 80, 50, 42]}}
  - {id: static_budget_eta0.05-mappo, scenario: scenarios/default.yaml, set: [aoi.rate=0.05], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo.pt], sweep: {key: link.uplink_budget, values: [0, 80, 50, 42]}}
  - {id: static_budget_eta0.2, scenario: scenarios/default.yaml, set: [aoi.rate=0.2], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: link.uplink_budget, values: [0, 80, 50, 42]}}
  - {id: static_budget_eta0.2-mappo, scenario: scenarios/default.yaml, set: [aoi.rate=0.2], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo.pt], sweep: {key: link.uplink_budget, values: [0, 80, 50, 42]}}
  - {id: moving_burst_none, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, targets.speed=0.3, link.burst.leave=0.2, aoi.rate=0], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: link.burst.enter, values: [0, 0.02, 0.05, 0.1]}}
  - {id: moving_burst_none-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, targets.speed=0.3, link.burst.leave=0.2, aoi.rate=0], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: link.burst.enter, values: [0, 0.02, 0.05, 0.1]}}
  - {id: moving_burst_eta0.05, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, targets.speed=0.3, link.burst.leave=0.2, aoi.rate=0.05], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: link.burst.enter, values: [0, 0.02, 0.05, 0.1]}}
  - {id: moving_burst_eta0.05-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, targets.speed=0.3, link.burst.leave=0.2, aoi.rate=0.05], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: link.burst.enter, values: [0, 0.02, 0.05, 0.1]}}
  - {id: moving_burst_eta0.2, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, targets.speed=0.3, link.burst.leave=0.2, aoi.rate=0.2], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: link.burst.enter, values: [0, 0.02, 0.05, 0.1]}}
  - {id: moving_burst_eta0.2-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, targets.speed=0.3, link.burst.leave=0.2, aoi.rate=0.2], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: link.burst.enter, values: [0, 0.02, 0.05, 0.1]}}
  - {id: moving_latency_none, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, targets.speed=0.3, aoi.rate=0], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: link.latency.steps, values: [0, 2, 5, 10]}}
  - {id: moving_latency_none-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, targets.speed=0.3, aoi.rate=0], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: link.latency.steps, values: [0, 2, 5, 10]}}
  - {id: moving_latency_eta0.05, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, targets.speed=0.3, aoi.rate=0.05], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: link.latency.steps, values: [0, 2, 5, 10]}}
  - {id: moving_latency_eta0.05-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, targets.speed=0.3, aoi.rate=0.05], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: link.latency.steps, values: [0, 2, 5, 10]}}
  - {id: moving_latency_eta0.2, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, targets.speed=0.3, aoi.rate=0.2], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: link.latency.steps, values: [0, 2, 5, 10]}}
  - {id: moving_latency_eta0.2-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, targets.speed=0.3, aoi.rate=0.2], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: link.latency.steps, values: [0, 2, 5, 10]}}
  - {id: moving_budget_none, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, targets.speed=0.3, aoi.rate=0], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: link.uplink_budget, values: [0, 80, 50, 42]}}
  - {id: moving_budget_none-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, targets.speed=0.3, aoi.rate=0], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: link.uplink_budget, values: [0, 80, 50, 42]}}
  - {id: moving_budget_eta0.05, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, targets.speed=0.3, aoi.rate=0.05], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: link.uplink_budget, values: [0, 80, 50, 42]}}
  - {id: moving_budget_eta0.05-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, targets.speed=0.3, aoi.rate=0.05], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: link.uplink_budget, values: [0, 80, 50, 42]}}
  - {id: moving_budget_eta0.2, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, targets.speed=0.3, aoi.rate=0.2], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: link.uplink_budget, values: [0, 80, 50, 42]}}
  - {id: moving_budget_eta0.2-mappo, scenario: scenarios/default.yaml, set: [targets.motion=random_walk, targets.speed=0.3, aoi.rate=0.2], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo_moving.pt], sweep: {key: link.uplink_budget, values: [0, 80, 50, 42]}}
