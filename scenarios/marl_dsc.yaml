# MARL-DSC (docs/model.md §8), on the task of every other method: the ground
# station keeps its Dempster-Shafer map, judges claims on it and rewards as in
# default.yaml. What changes is MARL-DSC's side: its UAVs are sent and observe
# a Bayesian target probability per cell (prior H / L², Bayes' rule with p_h
# and p_f, decay toward the prior), fed the same readings, buffered ones
# without freshness weighting; and they have no freshness inputs or penalty:
# the paper's "w/o AoI" switches.
belief:
  observed: bayes
features: no_aoi
