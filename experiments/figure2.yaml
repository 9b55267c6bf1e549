# The paper's Figure 2: the scene and the ground station's belief at three
# moments of one episode.
name: figure2
description: |
  Figure 2 of the paper on this model: one episode of the default scenario (seed 0) under
  the shipped AoI-DS-MAPPO policy (`policies/trained/aoi_ds_mappo.pt`, its training in
  policies/trained/README.md), under the paper's greedy (`least-visited`) and under our
  `coverage-greedy`, pictured at t = 10, 100 and 200. Rows: the
  scene (blocked zones, active and verified targets, UAVs with and without a link and their
  sensor coverage), the target mass m_T and the undetermined mass m_U of the ground station's
  map, with the zones outlined and the UAVs and targets marked on the belief rows too. The
  table below plays the same three policies on seeds 0..19 for context.

  What differs from the paper: on this model most episodes end before t = 200 (AoI-DS-MAPPO
  takes ~144 steps on average); a column whose step the episode never reached shows its last
  step instead, and says so. The seed was not chosen for its pictures: it is the first.
  Seconds to run, no training.
evaluations:
  - id: default
    scenario: scenarios/default.yaml
    episodes: 20
    seed: 0
    policies: [torch:policies/trained/aoi_ds_mappo.pt, least-visited, coverage-greedy]
    figure: [10, 100, 200]
