# The paper's setting with docs/model.md's defaults, every key spelled out.
grid:
  size: 50
uavs:
  count: 3
targets:
  count: 15
  mission: 12
  motion: static
  speed: 0.3
  drift:
    speed: 0.1
    direction: random
  max_false_claims: none
horizon: 300
zones:
  count: 2
  radius: 4
  map: none            # or a file of blocked cells (docs/model.md §1)
  terrain: none        # or a heightmap whose radio shadow is blocked
  terrain_scale: 1
  antenna: 10
  altitude: 30
  field: none          # the files' cells inline: what swarm-sim publishes
seed: 0
sensor:
  radius: 4
  p_hit: 0.9
  p_false: 0.1
  falloff: 0.5
belief:
  model: ds
  observed: ground
  decay: 0.995
claims:
  judge: now
  where: covered
verify:
  belief: 0.8
  undetermined: 0.1
  probability: 0.95
aoi:
  rate: 0.05
  max: 20
comms:
  downlink: gated
  buffer_limit: 0       # records kept on board; 0: no limit
  buffer_drop: oldest   # a full buffer gives up its oldest record (newest: refuses the new one)
# The channel (docs/model.md §4): the paper's, a link wherever the cell is not
# blocked, lossless, without delay or budget.
link:
  station: {x: centre, y: centre}
  range: {model: none, radius: 35, exponent: 2}
  burst: {enter: 0, leave: 1, loss_good: 0, loss_bad: 1}
  latency: {steps: 0, jitter: 0}
  uplink_budget: 0      # records an uplink carries a step; 0: no limit
reward:
  verify: 200
  evidence: 0.25
  freshness: 1.0
  step: 1.0
  false_claim: 0
features: aoi_ds
dds:
  domain: 0
  tick_hz: 50
