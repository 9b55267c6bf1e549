# The paper's Figure 7, Figure 8 and Table 5: each AoI-DS learner trained with
# four seeds; mean curves with 95% bands, IQR and AUC.
name: convergence
description: |
  Figure 7, Figure 8 and Table 5 of the paper on this model: AoI-DS-PPO, AoI-DS-MAPPO and
  AoI-DS-QMIX, each trained from scratch with seeds 0, 1, 2 and 3 for **3,000,000 env steps**
  (the learning rate annealed over the budget; 11–20 minutes a run on the 2-core VM beside
  another, 180 minutes of training jobs in all: ~1.6 hours for the manifest with `--jobs 2`). `curves.png` is Figures 7 and 8 in one: each
  learner's mean curve over its seeds with a 95% band across seeds (Student's t, 3 degrees
  of freedom, so the bands are wide). Table 5: the IQR of the reward (the mean return of the
  recent 20 training episodes, as metrics.csv logs it) over the final 10% of training steps,
  pooled across seeds, and the AUC of the mean reward curve divided by the training steps.
  Each final policy is also played on seeds 0..199.

  What differs from the paper: the budget and the model; the reward curve is that of the
  training episodes (sampled actions for PPO/MAPPO, ε-greedy for QMIX), as the paper's
  training curves are.
trainings:
  - {id: aoi_ds_ppo, algo: ppo, scenario: scenarios/default.yaml, features: aoi_ds, seeds: [0, 1, 2, 3],
     steps: 3000000, options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: aoi_ds_mappo, algo: mappo, scenario: scenarios/default.yaml, features: aoi_ds, seeds: [0, 1, 2, 3],
     steps: 3000000, options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
  - {id: aoi_ds_qmix, algo: qmix, scenario: scenarios/default.yaml, features: aoi_ds, seeds: [0, 1, 2, 3],
     steps: 3000000, options: {lr-anneal: 3000000, checkpoint-every: 1000000}}
evaluations:
  - id: default
    scenario: scenarios/default.yaml
    episodes: 200
    seed: 0
    policies: [least-visited, coverage-greedy, aoi_ds_ppo, aoi_ds_mappo, aoi_ds_qmix]
