# A swarm of 256 UAVs on a 256 × 256 map, for the scale benchmarks of issue 28
# (BENCHMARKS.md, "Traffic and scale"): real time at 10 Hz on one machine.
# Targets and zones scale with the area as large.yaml's do (256² / 50² ≈ 26.2):
# 400 targets, 320 to verify, 52 zones of radius 6. The horizon is long enough
# that an episode is several minutes of real time at dds.tick_hz = 10.
grid:
  size: 256
uavs:
  count: 256
targets:
  count: 400
  mission: 320
horizon: 3000
zones:
  count: 52
  radius: 6
dds:
  tick_hz: 10
