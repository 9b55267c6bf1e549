# The urban scenario with targets that move (docs/model.md §1, targets.motion):
# each target makes a random-walk move with probability 0.3 a step, so it makes
# the 9 moves of a coverage zone's width (sensor radius 4) in ~30 steps. Its
# net displacement is diffusive: about √(0.3·t) cells after t steps, ~3 cells
# in 30 steps, ~9.5 over the 300-step horizon. Everything else is urban.yaml.
zones:
  count: 6
  radius: 6
targets:
  motion: random_walk
  speed: 0.3
