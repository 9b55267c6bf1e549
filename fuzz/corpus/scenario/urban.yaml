# Urban canyon: many large signal-blocked zones (6 zones of Manhattan radius 6);
# everything else as in default.yaml (docs/model.md defaults).
zones:
  count: 6
  radius: 6
