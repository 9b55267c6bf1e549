# A seconds-long channel and faults study (experiments/channel.yaml's and
# experiments/faults.yaml's shapes) on scenarios/tiny.yaml: latency 0 and 3 under
# no weighting and η 0.05; no fault and a stuck UAV 1 under DS, DS with
# discounting and Bayes; the two greedies, 10 episodes a point. CI runs it end
# to end with its analysis (tests/cli_channel.cmake). It checks the machinery,
# not the science.
name: channel_tiny
description: |
  The channel and faults studies' machinery on `scenarios/tiny.yaml`: latency 0 and 3 steps
  under ψ = 1 and η = 0.05; no fault and a stuck sensor on UAV 1, fused by DS, DS with
  reliability discounting and the Bayes-verified map; 10 episodes a point on seeds 0...
analysis: scripts/channel_report.py
evaluation_figures: false  # the analysis draws the study's figures
evaluations:
  - {id: static_latency_none, scenario: scenarios/tiny.yaml, set: [aoi.rate=0], episodes: 10, seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: link.latency.steps, values: [0, 3]}}
  - {id: static_latency_eta0.05, scenario: scenarios/tiny.yaml, set: [aoi.rate=0.05], episodes: 10, seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: link.latency.steps, values: [0, 3]}}
  - {id: faults_none_0_ds, scenario: scenarios/tiny.yaml, set: [sensor.faults=none, reliability.min_records=5], episodes: 10, seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: reliability.discount, values: [false, true]}}
  - {id: faults_stuck_1_ds, scenario: scenarios/tiny.yaml, set: ["sensor.faults=1:stuck", reliability.min_records=5], episodes: 10, seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: reliability.discount, values: [false, true]}}
  - {id: faults_none_0_bayes, scenario: scenarios/tiny.yaml, set: [sensor.faults=none, belief.model=bayes, features=no_aoi], episodes: 10, seed: 0,
     policies: [least-visited]}
  - {id: faults_stuck_1_bayes, scenario: scenarios/tiny.yaml, set: ["sensor.faults=1:stuck", belief.model=bayes, features=no_aoi], episodes: 10, seed: 0,
     policies: [least-visited]}
