# The paper's Figure 3: the Table-4 policies' return, success rate and targets
# found against the step budget t = 1 … T. The same trainings as table4.yaml,
# in the same folder, so whichever manifest runs first trains them and the
# other finds them done.
name: figure3
description: |
  Figure 3 of the paper on this model: for each Table-4 policy (trained as in
  `experiments/table4.yaml`, whose training folders this manifest shares), the return so
  far, the success rate and the targets found that an episode has reached by each step
  budget t = 1 … 300, mean and 95% band over seeds 0..199 (an episode that has ended keeps
  its final values). With table4 run first this costs only the evaluation (~5 minutes).
out: runs/experiments/table4
trainings:
  - {id: mappo, algo: mappo, scenario: scenarios/default.yaml, features: vanilla, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: ppo, algo: ppo, scenario: scenarios/default.yaml, features: vanilla, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: qmix, algo: qmix, scenario: scenarios/default.yaml, features: vanilla, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: marl_dsc, algo: mappo, scenario: scenarios/marl_dsc.yaml, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: aoi_ds_ppo, algo: ppo, scenario: scenarios/default.yaml, features: aoi_ds, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: aoi_ds_mappo, algo: mappo, scenario: scenarios/default.yaml, features: aoi_ds, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: aoi_ds_qmix, algo: qmix, scenario: scenarios/default.yaml, features: aoi_ds, steps: 3000000,
     options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
evaluations:
  - id: steps
    scenario: scenarios/default.yaml
    episodes: 200
    seed: 0
    policies: [least-visited, coverage-greedy, marl_dsc, ppo, qmix, mappo, aoi_ds_ppo, aoi_ds_mappo, aoi_ds_qmix]
    per_step: true
