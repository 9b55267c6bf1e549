#pragma once
// Summaries of many episodes: the table `swarm episode` prints and the JSON
// line written for each episode.
#include <fstream>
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
// The closing "digest ..." line both `swarm episode` and `swarm run` print.
std::string digest_line(const std::vector<policies::EpisodeResult>& results);

// Where --json goes: nowhere (""), stdout ("-") or a file. Throws when the
// file cannot be written.
class JsonLines {
 public:
  explicit JsonLines(const std::string& target);
  void write(const policies::EpisodeResult& result);
  void flush();

 private:
  std::ofstream file_;
  std::ostream* out_ = nullptr;
};

}  // namespace swarm::cli
