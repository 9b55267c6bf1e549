# A seconds-long experiment on scenarios/tiny.yaml (a 12 × 12 grid) that runs
# every part of the pipeline: two MAPPO seeds, a comparison on the same seeds,
# and a sweep (with a numbered checkpoint, mappo@0/4096). CI runs it end to end (tests/cli_experiment.cmake).
name: tiny
description: |
  The smallest experiment: MAPPO (AoI-DS features) trained for 8,192 env steps with two
  seeds on `scenarios/tiny.yaml`, compared with greedy and random on 20 seeds that training
  never saw, and swept over the sensor radius. It checks the machinery, not the science.
pareto: true  # the trade-off figure of success against false claims
trainings:
  - id: mappo
    algo: mappo
    scenario: scenarios/tiny.yaml
    features: aoi_ds
    seeds: [0, 1]
    steps: 8192
    options: {lr-anneal: 8192, checkpoint-every: 4096}
evaluations:
  - id: main
    scenario: scenarios/tiny.yaml
    episodes: 20
    seed: 5000
    policies: [greedy, random, mappo]
    per_step: true
    figure: [5, 40]
  - id: radius
    scenario: scenarios/tiny.yaml
    episodes: 20
    seed: 5000
    policies: [greedy, mappo@0, mappo@0/4096]
    sweep: {key: sensor.radius, values: [1, 2]}
