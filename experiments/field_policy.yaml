# Issue 38, item 6: AoI-DS-MAPPO trained under the deployed rules in the moving
# world, chosen on validation seeds, played once on seeds 0..199.
name: field_policy
description: |
  AoI-DS-MAPPO trained under **the deployed rules** (`scenarios/field.yaml`: the urban moving
  world, targets on a random walk at 0.3, the light channel of issue 26 — Gilbert–Elliott
  bursts, uplinks 2..4 steps late — claims judged where the targets were when the evidence was
  read, on any cell that qualifies after fusion) with the freshness rule the deployed-rules
  study chose on its validation seeds for success: **no weighting** (`aoi.rate: 0`, ψ = 1;
  every η lost success there under delay, results/deployed/), by reinforcement learning alone
  with the recipe of the shipped moving-world model (`aoi_ds_mappo_moving.pt`: rollouts of 256,
  minibatches of 512, rate 3·10⁻⁴ falling to 0 at 9M steps, an entropy bonus of 0.03 falling
  to 0 at 7M; seed 0).

  The candidates (its 3M, 6M and 9M checkpoints) are **chosen on validation seeds
  10000..10199** by success rate, beside both greedies and today's moving-world model under the
  same rules; the choice is played once on seeds 0..199 (`test`) against both greedies and
  today's moving-world model. ~50–60 minutes of training beside another job, ~5 minutes of
  evaluations.
trainings:
  - id: field
    algo: mappo
    scenario: scenarios/field.yaml
    set: [aoi.rate=0]
    features: aoi_ds
    steps: 9000000
    options: {lr: 0.0003, lr-anneal: 9000000, rollout: 256, batch: 512, entropy-coef: 0.03,
              entropy-anneal: 7000000, checkpoint-every: 1000000}
evaluations:
  - id: validation
    scenario: scenarios/field.yaml
    set: [aoi.rate=0]
    episodes: 200
    seed: 10000
    policies: [least-visited, coverage-greedy, torch:policies/trained/aoi_ds_mappo_moving.pt, field/3000000,
               field/6000000, field]
  # The choice (validation above, 2026-12-25: the 6M checkpoint, success 0.630 against the
  # final 9M's 0.625, 3M's 0.350, today's moving-world model's 0.535 and coverage-greedy's
  # 0.520), played once on seeds 0..199; shipped as policies/trained/aoi_ds_mappo_field.pt.
  - id: test
    scenario: scenarios/field.yaml
    set: [aoi.rate=0]
    episodes: 200
    seed: 0
    policies: [least-visited, coverage-greedy, torch:policies/trained/aoi_ds_mappo_moving.pt, field/6000000]
