# A seconds-long freshness study (experiments/freshness.yaml's shape) on
# scenarios/tiny.yaml with walking targets: two speeds, six merge rules, both
# splits, the two greedies. CI runs it end to end with its analysis
# (tests/cli_freshness.cmake). It checks the machinery, not the science.
name: freshness_tiny
description: |
  The freshness study's machinery on `scenarios/tiny.yaml` with targets on a random walk
  (speed 0 and 0.3): no weighting, η 0.05 and 0.5, and the law of motion on both, on buffered
  records only and on the fused map only; 10 episodes a point on validation seeds 10000..
  and test seeds 0...
analysis: scripts/freshness_report.py
evaluation_figures: false  # the analysis draws the study's figures
evaluations:
  - {id: validation_tiny_none, scenario: scenarios/tiny.yaml, set: [targets.motion=random_walk, aoi.rate=0], episodes: 10, seed: 10000,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.3]}}
  - {id: validation_tiny_eta0.05, scenario: scenarios/tiny.yaml, set: [targets.motion=random_walk, aoi.rate=0.05], episodes: 10, seed: 10000,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.3]}}
  - {id: validation_tiny_eta0.5, scenario: scenarios/tiny.yaml, set: [targets.motion=random_walk, aoi.rate=0.5], episodes: 10, seed: 10000,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.3]}}
  - {id: validation_tiny_law, scenario: scenarios/tiny.yaml, set: [targets.motion=random_walk, belief.ageing=motion, aoi.rule=motion], episodes: 10, seed: 10000,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.3]}}
  - {id: validation_tiny_law_buffered, scenario: scenarios/tiny.yaml, set: [targets.motion=random_walk, aoi.rule=motion], episodes: 10, seed: 10000,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.3]}}
  - {id: validation_tiny_law_fused, scenario: scenarios/tiny.yaml, set: [targets.motion=random_walk, belief.ageing=motion, aoi.rate=0], episodes: 10, seed: 10000,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.3]}}
  - {id: test_tiny_none, scenario: scenarios/tiny.yaml, set: [targets.motion=random_walk, aoi.rate=0], episodes: 10, seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.3]}}
  - {id: test_tiny_eta0.05, scenario: scenarios/tiny.yaml, set: [targets.motion=random_walk, aoi.rate=0.05], episodes: 10, seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.3]}}
  - {id: test_tiny_eta0.5, scenario: scenarios/tiny.yaml, set: [targets.motion=random_walk, aoi.rate=0.5], episodes: 10, seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.3]}}
  - {id: test_tiny_law, scenario: scenarios/tiny.yaml, set: [targets.motion=random_walk, belief.ageing=motion, aoi.rule=motion], episodes: 10, seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.3]}}
  - {id: test_tiny_law_buffered, scenario: scenarios/tiny.yaml, set: [targets.motion=random_walk, aoi.rule=motion], episodes: 10, seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.3]}}
  - {id: test_tiny_law_fused, scenario: scenarios/tiny.yaml, set: [targets.motion=random_walk, belief.ageing=motion, aoi.rate=0], episodes: 10, seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: targets.speed, values: [0, 0.3]}}
