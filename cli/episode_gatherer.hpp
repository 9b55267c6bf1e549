#pragma once
// `swarm run`'s bookkeeping of the end-of-episode reports: every process
// (simulator, ground station, each agent) reports each episode, and the
// launcher sums an episode once its reports are in, in episode order.
//
// A lost agent never reports, so an episode whose simulator and ground
// station have reported waits only `agent_grace` for missing agents. A report
// that comes after its episode was summed (a slow or rejoined agent's) is
// counted as late and otherwise ignored: it must not hold back the episodes
// after it.
#include <chrono>
#include <map>
#include <optional>
#include <string>

#include "idl/topics.hpp"
#include "policies/rollout.hpp"

namespace swarm::cli {

// The reports of one episode, gathered from every process.
struct GatheredEpisode {
  int episode = 0;
  bool have_sim = false, have_ground = false;
  int agent_reports = 0;
  swarm_EpisodeReport sim{}, ground{};  // their `events` pointers are cleared
  std::chrono::steady_clock::time_point ground_at;
  long long buffered = 0, dropped = 0, resent = 0;
  long long samples = 0;  // written by every process that reported: the run's traffic
  std::string events;  // the simulator's: agents lost and rejoined, a line each
  std::vector<double> reliability;         // the ground station's (reliability.discount)
  std::vector<int> target_starts;          // the simulator's, moving targets only
  std::vector<sim::TargetMove> target_moves;
  std::vector<sim::ClaimEvent> claims;     // the simulator's
};

class EpisodeGatherer {
 public:
  using Clock = std::chrono::steady_clock;
  EpisodeGatherer(int agent_processes, std::chrono::milliseconds agent_grace);

  // Takes one report (the message's strings are copied). Returns false when
  // its episode was already summed: the report is ignored, and counted late
  // if an agent's (a restarted ground station reports its episode again).
  bool add(const swarm_EpisodeReport& report, Clock::time_point now);

  // The next episode in order whose reports are in, or none yet.
  std::optional<GatheredEpisode> next(Clock::time_point now);

  int summed() const { return summed_; }
  long long late_reports() const { return late_; }

  // What the next episode still waits for, e.g. "episode 3: the ground
  // station's report, 1 of 3 agent reports", for an error message.
  std::string waiting_for() const;

 private:
  int agent_processes_;
  std::chrono::milliseconds agent_grace_;
  int summed_ = 0;  // episodes 0 .. summed_ − 1 are done
  long long late_ = 0;
  std::map<int, GatheredEpisode> pending_;
};

// The episode's result as `swarm episode` reports it: the simulator's metrics,
// the ground station's counts, the agents' buffers, and one digest of both.
policies::EpisodeResult episode_result(const GatheredEpisode& g);

}  // namespace swarm::cli
