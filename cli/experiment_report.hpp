#pragma once
// `swarm experiment report`: an experiment's outputs as results/<name>/ —
// README.md with the tables, CSVs, and PNG figures drawn from the CSVs by
// scripts/plot_experiment.py (Debian's python3-matplotlib).
#include <string>
#include <utility>
#include <vector>

#include "cli/experiment.hpp"

namespace swarm::cli::experiment {

// One training run's reward curve: (env steps, mean return of the recent
// episodes) per update that had finished episodes.
using Curve = std::vector<std::pair<double, double>>;

// Table 5 of the paper for one learner over its seeds: the IQR of the reward
// over the final 10% of training steps, pooled across seeds, and the AUC of
// the mean reward curve (seeds averaged point by point, up to the shortest)
// normalised by the training steps.
struct Convergence {
  double iqr = 0, auc = 0;
  std::size_t seeds = 0;
};
Convergence convergence(const std::vector<Curve>& curves);

// The learner and training seed of a policy labelled id@seed (learner "id")
// or id@seed/STEPS (learner "id/STEPS"); false for any other label.
bool learner_of(const std::string& label, std::string& learner, std::string& seed);

// One setting of the trade-off between success and false claims.
struct TradeOff {
  double success = 0, false_claims = 0;
};
// Which settings are on the Pareto front: no other has at least the success
// and at most the false claims, and strictly better in one of the two.
std::vector<bool> pareto_front(const std::vector<TradeOff>& settings);

// Writes the report into `dir` and returns the exit code: 1 when a job's
// output is missing (naming it) or the figures could not be drawn.
int write_report(const Manifest& manifest, const std::string& dir);

}  // namespace swarm::cli::experiment
