# MARL-DSC's world (docs/model.md §8): the default scenario with the ground
# station's Dempster-Shafer map replaced by a per-cell target probability
# (prior H / L², Bayes updates, claims at p >= verify.probability), buffered
# readings fused without freshness weighting, and no freshness inputs or
# penalty: the paper's "w/o AoI" switches. Everything else as in default.yaml.
belief:
  model: bayes
features: no_aoi
