#pragma once
// Summaries of many episodes: the table `swarm episode` prints and the JSON
// line written for each episode.
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "core/digest.hpp"
#include "core/json.hpp"
#include "policies/rollout.hpp"

namespace swarm::cli {

struct Statistic {
  double mean = 0, std = 0, min = 0, max = 0;
};

// Mean, sample standard deviation, min and max of values taken one at a
// time, so that a run of any length keeps four numbers, not its values. The
// mean is the sum over the count (exact for the integer metrics); the spread
// is Welford's running sum of squared deviations.
class RunningStatistic {
 public:
  void add(double value);
  Statistic value() const;
  long long count() const { return count_; }

 private:
  long long count_ = 0;
  double sum_ = 0, running_mean_ = 0, squared_deviations_ = 0, min_ = 0, max_ = 0;
};

// The table and digest of many episodes, taken as each ends: what `swarm
// episode` and `swarm run` print after the last one. Holds a few numbers a
// metric, whatever the number of episodes.
class EpisodeSummary {
 public:
  EpisodeSummary();
  void add(const policies::EpisodeResult& result);
  long long episodes() const { return episodes_; }
  // The metric table: mean, std, min and max of each metric.
  std::string table() const;
  // A digest over all episodes' digests, in the order added (one episode's
  // own digest when there is one).
  std::string digest() const;
  // The closing "digest ..." line.
  std::string digest_line() const;

 private:
  std::vector<RunningStatistic> metrics_;  // one per row of the table
  core::Digest combined_;
  std::uint64_t first_digest_ = 0;
  long long episodes_ = 0;
};

// What an episode's JSON object holds beside its metrics: for swarm episode
// and swarm run, the target tracks of a moving world (the ground truth, the
// same over DDS); for swarm compare instead the step of each verification
// ("verified_at", for targets found by any step t, paired by seed), without
// the tracks, which would make a comparison's JSON megabytes.
enum class EpisodeJson { kEpisode, kComparison };
std::string episode_json(const policies::EpisodeResult& result, EpisodeJson kind = EpisodeJson::kEpisode);
using core::json_string;  // core/json.hpp
// A CSV field: `text` as it is, or quoted (with "" for a quote) when it holds
// a comma, a quote or a newline.
std::string csv_field(const std::string& text);
// The items with `separator` between them.
std::string joined(const std::vector<std::string>& items, const std::string& separator);
// "1 episode", "3 episodes": `plural` defaults to singular + "s".
std::string counted(long long n, const std::string& singular, const std::string& plural = "");

// What every JSON line repeats, so that each stands alone: the scenario
// file, its --set overrides and the policy spec.
struct RunContext {
  std::string scenario;
  std::vector<std::string> overrides;
  std::string policy;
};

// Where --json goes: nowhere (""), stdout ("-") or a file, one line per
// episode: the context, the episode's metrics and `extra` (more "key":value
// pairs, e.g. swarm run's real-time and fault figures). Throws when the file
// cannot be written.
class JsonLines {
 public:
  JsonLines(const std::string& target, const RunContext& context);
  void write(const policies::EpisodeResult& result, const std::string& extra = "");
  void flush();
  // Whether the lines go to stdout, so that the summary goes to stderr.
  bool to_stdout() const { return out_ == &std::cout; }

 private:
  std::string context_;
  std::ofstream file_;
  std::ostream* out_ = nullptr;
};

}  // namespace swarm::cli
