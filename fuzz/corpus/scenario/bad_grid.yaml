grid:
  size: 0
