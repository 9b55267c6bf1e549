# Issue 25, item 3: AoI-DS-MAPPO in a world that moves, chosen on validation
# seeds, then played once on seeds 0..199.
name: moving
description: |
  AoI-DS-MAPPO trained on **urban_moving** (scenarios/urban_moving.yaml: the urban
  scenario's 6 zones of radius 6, and targets on a random walk that moves with probability
  0.3 a step, so a target makes the 9 moves of a coverage zone's width in ~30 steps), by
  reinforcement learning alone, with the recipe of the shipped `aoi_ds_mappo.pt`
  (policies/trained/README.md: rollouts of 256, minibatches of 512, rate 3·10⁻⁴ falling to 0
  at 9M steps, an entropy bonus of 0.03 falling to 0 at 7M; seed 0), under each of the two
  ways the belief can age (docs/model.md §3–4):

  - `moving_paper`: the paper's rules, the map decayed by 0.995 a step and buffered
    evidence discounted by ψ = exp(−0.05·age);
  - `moving_law`: the law of motion (`belief.ageing: motion`, `aoi.rule: motion`): each
    cell's T evidence keeps 0.7 of its weight a step and its N evidence 0.9982, buffered
    records aged alike at their age.

  What the policy sees: the same inputs as AoI-DS-MAPPO on the static world (its position,
  the belief planes m_T, m_N, m_U of the map it holds, its freshness index, the time left).
  Under the law the planes are themselves aged by the evidence's age (a cell whose hit is k
  steps old shows m_T falling as 0.7^k in weight), so the age of each cell's evidence is in
  what the policy sees without a plane of its own; under the paper's rules it is not.

  The candidates (each rule's 3M, 6M and 9M checkpoints) are **chosen on validation seeds
  10000..10199** by success rate (then task return), each played under the rule it was
  trained with, beside both greedies under the same rule; the choice is then played once on
  seeds 0..199 (`test`).
trainings:
  - id: moving_paper
    algo: mappo
    scenario: scenarios/urban_moving.yaml
    features: aoi_ds
    steps: 9000000
    options: {lr: 0.0003, lr-anneal: 9000000, rollout: 256, batch: 512, entropy-coef: 0.03,
              entropy-anneal: 7000000, checkpoint-every: 1000000}
  - id: moving_law
    algo: mappo
    scenario: scenarios/urban_moving.yaml
    set: [belief.ageing=motion, aoi.rule=motion]
    features: aoi_ds
    steps: 9000000
    options: {lr: 0.0003, lr-anneal: 9000000, rollout: 256, batch: 512, entropy-coef: 0.03,
              entropy-anneal: 7000000, checkpoint-every: 1000000}
evaluations:
  - id: validation_paper
    scenario: scenarios/urban_moving.yaml
    episodes: 200
    seed: 10000
    policies: [least-visited, coverage-greedy, moving_paper/3000000, moving_paper/6000000, moving_paper]
  - id: validation_law
    scenario: scenarios/urban_moving.yaml
    set: [belief.ageing=motion, aoi.rule=motion]
    episodes: 200
    seed: 10000
    policies: [least-visited, coverage-greedy, moving_law/3000000, moving_law/6000000, moving_law]
  # The choice (validation above: moving_paper's final checkpoint, 9M env steps), played
  # once on seeds 0..199; shipped as policies/trained/aoi_ds_mappo_moving.pt.
  - id: test
    scenario: scenarios/urban_moving.yaml
    episodes: 200
    seed: 0
    policies: [least-visited, coverage-greedy, moving_paper]
