# The rules a field team would deploy (issue 38; docs/model.md §3, §5.5): the
# urban moving world with the light channel of issue 26, where the ground
# station claims every cell that qualifies after the step's fusion, covered or
# not (claims.where: fused), and a claim is judged against where the targets
# were when the evidence behind it was read (claims.judge: observed): "target
# at c, seen at τ" — the link delays the report, not the detection.
# Everything else is urban_moving.yaml: six zones of radius 6, targets on a
# random walk at 0.3 a step; the paper's reward and freshness rule.
zones:
  count: 6
  radius: 6
targets:
  motion: random_walk
  speed: 0.3
claims:
  judge: observed
  where: fused
link:
  # The light channel (BENCHMARKS.md, "The channel"): Gilbert–Elliott bursts
  # (6% of UAV-steps without a link) and uplinks 2..4 steps late.
  burst:
    enter: 0.02
    leave: 0.25
  latency:
    steps: 2
    jitter: 2
