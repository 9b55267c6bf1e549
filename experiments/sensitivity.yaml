# The paper's Figures 4–6: the AoI-DS learners against fleet size, blocked
# zones and sensor radius.
name: sensitivity
description: |
  Figures 4–6 of the paper on this model, for the shipped AoI-DS policies
  (`policies/trained/aoi_ds_{ppo,mappo,qmix}.pt`, trained on the default scenario; their
  commands and budgets are in policies/trained/README.md; trained under w_v = 250, the reward
  before issue 24), the paper's greedy (`least-visited`, first: every difference is paired
  against it) and our `coverage-greedy`, each point on seeds 0..199:

  - **fleet size K ∈ {2, 3, 4}** (Figure 4): MAPPO's shared actor plays any K and is
    **evaluated as trained** on K = 3. PPO (an actor per UAV) and QMIX (utilities that take
    the UAV's id) cannot, so for K = 2 and K = 4 they are **retrained** here for 3,000,000 env
    steps on that fleet (training seeds 0, 1 and 2 since issue 39: the report's "Over training
    seeds" gives their mean, IQM and intervals over the three runs; the rate annealed over the
    budget); at K = 3 they are the shipped models.
  - Every `torch:policies/trained/...` row is **one trained file: one training seed**. Where
    it sits among its recipe's seeds is in policies/trained/README.md.
  - **blocked zones ∈ {1, 2, 3}** (Figure 5) and **sensor radius ∈ {2, 3, 4, 5, 6}**
    (Figure 6): every policy **evaluated as trained** on the default (2 zones, radius 4).

  ~35 minutes with `--jobs 2` on the 2-core VM from a clean clone (56 minutes of training
  jobs, 10–19 minutes each beside another, then ~4 minutes of evaluations). What differs from the
  paper: policies trained once on the default rather than per setting (except as stated),
  and the model (docs/model.md).
trainings:
  - {id: ppo_k2, algo: ppo, scenario: scenarios/default.yaml, features: aoi_ds, set: [uavs.count=2], seeds: [0, 1, 2],
     steps: 3000000, options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: qmix_k2, algo: qmix, scenario: scenarios/default.yaml, features: aoi_ds, set: [uavs.count=2], seeds: [0, 1, 2],
     steps: 3000000, options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: ppo_k4, algo: ppo, scenario: scenarios/default.yaml, features: aoi_ds, set: [uavs.count=4], seeds: [0, 1, 2],
     steps: 3000000, options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: qmix_k4, algo: qmix, scenario: scenarios/default.yaml, features: aoi_ds, set: [uavs.count=4], seeds: [0, 1, 2],
     steps: 3000000, options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
evaluations:
  - id: fleet_mappo
    scenario: scenarios/default.yaml
    policies: [least-visited, coverage-greedy, torch:policies/trained/aoi_ds_mappo.pt]
    sweep: {key: uavs.count, values: [2, 3, 4]}
  - id: fleet_k2
    scenario: scenarios/default.yaml
    set: [uavs.count=2]
    policies: [least-visited, coverage-greedy, ppo_k2, qmix_k2]
  - id: fleet_k3
    scenario: scenarios/default.yaml
    policies: [least-visited, coverage-greedy, torch:policies/trained/aoi_ds_ppo.pt, torch:policies/trained/aoi_ds_qmix.pt]
  - id: fleet_k4
    scenario: scenarios/default.yaml
    set: [uavs.count=4]
    policies: [least-visited, coverage-greedy, ppo_k4, qmix_k4]
  - id: zones
    scenario: scenarios/default.yaml
    policies: [least-visited, coverage-greedy, torch:policies/trained/aoi_ds_ppo.pt, torch:policies/trained/aoi_ds_mappo.pt,
               torch:policies/trained/aoi_ds_qmix.pt]
    sweep: {key: zones.count, values: [1, 2, 3]}
  - id: radius
    scenario: scenarios/default.yaml
    policies: [least-visited, coverage-greedy, torch:policies/trained/aoi_ds_ppo.pt, torch:policies/trained/aoi_ds_mappo.pt,
               torch:policies/trained/aoi_ds_qmix.pt]
    sweep: {key: sensor.radius, values: [2, 3, 4, 5, 6]}
