# A small search for fast learning tests: 12×12 cells, 2 UAVs, 4 targets of
# which 3 must be verified within 80 steps, one blocked zone; everything else
# as in default.yaml (docs/model.md defaults).
grid:
  size: 12
uavs:
  count: 2
targets:
  count: 4
  mission: 3
horizon: 80
zones:
  count: 1
  radius: 2
sensor:
  radius: 2
