# A city seen from a mast at its central crossroads: the blocked cells are the
# radio shadow of the buildings of scenarios/fields/city.pgm (6 x 6 blocks,
# 12-60 m tall, streets two cells wide; scripts/make_fields.py) on the line of
# sight from the antenna 45 m above the street to a UAV flying 55 m above the
# ground: 31% of the cells. No random discs; targets and starts are still drawn
# every episode. Everything else as in default.yaml (docs/model.md defaults).
zones:
  count: 0
  terrain: fields/city.pgm
  antenna: 45
  altitude: 55
link:
  station:
    x: 24.5
    y: 24.5
