// swarm run's gathering of end-of-episode reports (cli/episode_gatherer.hpp).
#include <catch2/catch.hpp>

#include "cli/episode_gatherer.hpp"

using swarm::cli::EpisodeGatherer;
using Clock = EpisodeGatherer::Clock;
using namespace std::chrono_literals;

namespace {

swarm_EpisodeReport report(int role, int episode) {
  swarm_EpisodeReport r{};
  r.role = role;
  r.episode = episode;
  return r;
}

swarm_EpisodeReport agent(int episode, long long buffered) {
  swarm_EpisodeReport r = report(swarm::dds::kAgentRole, episode);
  r.records_buffered = buffered;
  return r;
}

// The simulator's and the ground station's reports of `episode`.
void add_sim_and_ground(EpisodeGatherer& g, int episode, Clock::time_point at) {
  swarm_EpisodeReport sim = report(swarm::dds::kSimulatorRole, episode);
  char events[] = "UAV 1 lost at step 8\n";
  sim.events = events;
  sim.length = 100 + episode;
  g.add(sim, at);
  g.add(report(swarm::dds::kGroundStationRole, episode), at);
}

}  // namespace

TEST_CASE("an episode is summed once every process has reported, in episode order", "[run]") {
  EpisodeGatherer g(2, 2000ms);
  const auto t0 = Clock::now();
  add_sim_and_ground(g, 1, t0);  // episode 1 first: it must wait for 0
  g.add(agent(1, 3), t0);
  g.add(agent(1, 4), t0);
  CHECK_FALSE(g.next(t0));
  add_sim_and_ground(g, 0, t0);
  g.add(agent(0, 5), t0);
  CHECK_FALSE(g.next(t0));  // one agent report of two
  CHECK(g.waiting_for() == "episode 0: 1 of 2 agent reports");
  g.add(agent(0, 6), t0);
  const auto first = g.next(t0);
  REQUIRE(first);
  CHECK(first->episode == 0);
  CHECK(first->buffered == 11);
  CHECK(first->sim.length == 100);
  CHECK(first->sim.events == nullptr);  // the message's string is copied, not kept
  CHECK(first->events == "UAV 1 lost at step 8\n");
  const auto second = g.next(t0);
  REQUIRE(second);
  CHECK(second->episode == 1);
  CHECK(second->buffered == 7);
  CHECK_FALSE(g.next(t0));
  CHECK(g.summed() == 2);
  CHECK(g.waiting_for() == "episode 2: no report at all");
}

TEST_CASE("an episode waits for a lost agent's report only the grace after the ground station's", "[run]") {
  EpisodeGatherer g(3, 2000ms);
  const auto t0 = Clock::now();
  g.add(report(swarm::dds::kSimulatorRole, 0), t0);
  g.add(agent(0, 1), t0);
  g.add(agent(0, 1), t0);
  CHECK_FALSE(g.next(t0 + 10s));  // no ground station's report: no grace
  CHECK(g.waiting_for() == "episode 0: the ground station's report, 2 of 3 agent reports");
  g.add(report(swarm::dds::kGroundStationRole, 0), t0 + 10s);
  CHECK_FALSE(g.next(t0 + 11s));
  const auto done = g.next(t0 + 12s + 1ms);
  REQUIRE(done);
  CHECK(done->agent_reports == 2);
}

// The flake of dds.agent_fault: a rejoined agent's report of the episode it
// joined came after that episode was summed without it, and the run waited
// for ever behind the stale entry.
TEST_CASE("a report after its episode was summed is counted late and holds nothing back", "[run]") {
  EpisodeGatherer g(3, 2000ms);
  const auto t0 = Clock::now();
  add_sim_and_ground(g, 0, t0);
  g.add(agent(0, 1), t0);
  g.add(agent(0, 1), t0);
  REQUIRE(g.next(t0 + 3s));  // summed without the third agent
  CHECK_FALSE(g.add(agent(0, 9), t0 + 4s));
  CHECK(g.late_reports() == 1);
  add_sim_and_ground(g, 1, t0 + 5s);
  for (int i = 0; i < 3; ++i) CHECK(g.add(agent(1, 2), t0 + 5s));
  const auto next = g.next(t0 + 5s);
  REQUIRE(next);
  CHECK(next->episode == 1);
  CHECK(next->buffered == 6);
}
