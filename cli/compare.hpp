#pragma once
// `swarm compare`: policies evaluated on the same seeds, with 95% intervals of
// each metric and the paired differences against the first policy. The
// functions here are pure (tested on hand-made episodes); compare_command.cpp
// runs the episodes.
#include <string>
#include <vector>

#include "core/stats.hpp"
#include "policies/rollout.hpp"

namespace swarm::cli {

// One policy's episodes, seed by seed in the comparison's seed order.
struct PolicyEpisodes {
  std::string spec;         // as given, e.g. "torch:policies/trained/aoi_ds_mappo.pt"
  std::string description;  // policies::describe_policy(spec)
  std::vector<policies::EpisodeResult> episodes;
  // This policy's own scenario overrides (--policy-set), after the common
  // ones: e.g. the features a policy was trained with.
  std::vector<std::string> overrides = {};
  core::RewardConfig reward = {};  // its scenario's weights, for the task return
};

// What the comparison was run on, written into every output.
struct ComparisonSetting {
  std::string scenario;                // the scenario file
  std::vector<std::string> overrides;  // --set KEY=VALUE, in order
  std::uint64_t first_seed = 0;
  std::size_t episodes = 0;
};

// A policy's name in a comparison by its position: A, B, …, Z, AA, …
std::string policy_letter(std::size_t index);
// The position named by policy_letter's text, or SIZE_MAX for text that is
// not one (empty, or anything but A–Z).
std::size_t policy_index(const std::string& letters);

struct CompareMetric {
  const char* key;    // JSON/CSV name
  const char* label;  // table row
  int decimals;
  bool rate;          // a success rate: Wilson's interval
  double (*of)(const sim::EpisodeMetrics&, const PolicyEpisodes&);
};
// return, success, verified (targets found), length, false_claims and
// task_return: w_v·verified − c_s·length, the reward terms every feature set
// and belief model shares (the evidence and freshness terms differ with them),
// so that returns compare across policies evaluated under their own features;
// blocked_steps: UAV-steps spent on blocked cells, how much the zones bite.
const std::vector<CompareMetric>& compare_metrics();

struct MetricResult {
  core::Interval value;
  core::Interval difference;  // this policy − the first, paired by seed (none for the first)
  bool has_difference = false;
};

// result[p][m]: policy p, metric m of compare_metrics(). Throws
// std::invalid_argument when the policies' seeds differ or are missing.
std::vector<std::vector<MetricResult>> compare(const std::vector<PolicyEpisodes>& policies);

std::string comparison_table(const ComparisonSetting& setting, const std::vector<PolicyEpisodes>& policies,
                             const std::vector<std::vector<MetricResult>>& results);
// One JSON object: the setting, each policy (spec, description, metrics with
// intervals, differences, and every episode's record).
std::string comparison_json(const ComparisonSetting& setting, const std::vector<PolicyEpisodes>& policies,
                            const std::vector<std::vector<MetricResult>>& results);
// A header and a row per policy and metric.
std::string comparison_csv(const ComparisonSetting& setting, const std::vector<PolicyEpisodes>& policies,
                           const std::vector<std::vector<MetricResult>>& results);

// Where an episode stood after step t: return so far, targets verified so far,
// and whether the mission was complete (an episode that ended early keeps its
// final values for every later t).
struct StepPoint {
  double episode_return = 0, verified = 0;
  bool success = false;
};
// curves[p][e][t]: policy p, episode e, t = 0 … horizon. Figure 3 of the
// paper: per policy and step budget t = 1 … horizon, the mean and 95%
// interval of the return, the success rate and the targets found, one CSV row
// each. Throws std::invalid_argument on a ragged input.
std::string step_curves_csv(const std::vector<PolicyEpisodes>& policies,
                            const std::vector<std::vector<std::vector<StepPoint>>>& curves, int horizon);


}  // namespace swarm::cli
