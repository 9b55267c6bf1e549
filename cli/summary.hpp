#pragma once
// Summaries of many episodes: the table `swarm episode` prints and the JSON
// line written for each episode.
#include <string>
#include <vector>

#include "policies/rollout.hpp"

namespace swarm::cli {

struct Statistic {
  double mean = 0, std = 0, min = 0, max = 0;
};
Statistic summarise(const std::vector<double>& values);

std::string summary_table(const std::vector<policies::EpisodeResult>& results);
std::string episode_json(const policies::EpisodeResult& result);
// A digest over all episodes' digests, in the order given.
std::string combined_digest(const std::vector<policies::EpisodeResult>& results);

}  // namespace swarm::cli
