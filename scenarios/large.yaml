# A large swarm on a large map: L = 128, K = 16. Targets and zones scale with the
# area (128² / 50² ≈ 6.55): 100 targets, 80 to verify, 13 zones of radius 6.
# The horizon grows with the distance a UAV must cover: 1000 steps.
grid:
  size: 128
uavs:
  count: 16
targets:
  count: 100
  mission: 80
horizon: 1000
zones:
  count: 13
  radius: 6
