# A valley seen from its floor: the blocked cells are the radio shadow of the
# heightmap scenarios/fields/valley.csv (two ridges 70 m high running north to
# south, a spur across the floor from the west, the land beyond the ridges;
# scripts/make_fields.py) on the line of sight from an antenna 10 m above the
# floor near the valley's southern end to a UAV flying 40 m above the ground:
# 40% of the cells, the far sides of both ridges and the valley behind the
# spur. No random discs; targets and starts are still drawn every episode.
# Everything else as in default.yaml (docs/model.md defaults).
zones:
  count: 0
  terrain: fields/valley.csv
  antenna: 10
  altitude: 40
link:
  station:
    x: 24.5
    y: 44
