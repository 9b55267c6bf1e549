#pragma once
// The agent's side of the per-tick protocol (docs/dds.md), without DDS: the
// UAVs one agent process hosts, each with its buffer until the ground station
// acknowledges it, its freshness index and its replica of the global belief;
// what a received episode start, frame, downlink or snapshot does to them; and
// what they send. swarm-agent (agents/agent_main.cpp) is a thin adapter
// between this class and the topics, and owns the policies; tests drive this
// class directly with scripted message sequences.
//
// Messages for a UAV are given as they are taken, in any order: a downlink
// or snapshot may overtake the frame of its step (different writers), any of
// them may be lost (a reader slower than the writer's history), and frames of
// the next episode may come before this one is finished on board.
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "agents/agent.hpp"
#include "core/scenario.hpp"
#include "evidence/belief_map.hpp"
#include "protocol/messages.hpp"

namespace swarm::agents {

// The agent process's episode report.
struct AgentReport {
  int episode = 0;
  long long buffered = 0, dropped = 0;  // over the hosted UAVs
  long long resent = 0;                 // records sent again, unacknowledged in time
  int uavs = 0;                         // how many UAVs it covers
  long long lost_downlinks = 0;         // downlinks or snapshots skipped: a later one came first
};

class AgentOutbox {
 public:
  virtual ~AgentOutbox() = default;
  virtual void uplink(const msg::Uplink& uplink) = 0;
  // A new episode for `uav`: its policy is to be reset with `seed`.
  virtual void episode_started(int uav, std::uint64_t seed) = 0;
  // UAV `uav` is to decide and send its action of step t from `observation`.
  virtual void act(int uav, int t, const ObservationView& observation) = 0;
  virtual void report(const AgentReport& report) = 0;
  // A replica brought up to date with step t: for SWARM_TRACE_MAPS.
  virtual void replica_updated(int /*episode*/, int /*t*/, int /*uav*/, const evidence::BeliefMap& /*replica*/) {}
  // A message refused: a cell outside the grid, a bad mass or a bad length.
  virtual void refused(const char* /*what*/, int /*t*/) {}
};

class AgentProtocol {
 public:
  // Hosts UAVs first .. first + count − 1 of `scenario`.
  AgentProtocol(const core::Scenario& scenario, int episodes, int first, int count, AgentOutbox& out);
  ~AgentProtocol();
  AgentProtocol(const AgentProtocol&) = delete;
  AgentProtocol& operator=(const AgentProtocol&) = delete;

  void on_start(const msg::EpisodeStart& start);
  // `index` is the hosted UAV's index (0 .. count − 1); the adapter routes a
  // bundle's entries by the UAV they name (index_of).
  void on_downlink(int index, const msg::Downlink& downlink);
  void on_frame(int index, const msg::SensorFrame& frame);
  // The step's map change and snapshot come once for every hosted UAV; each
  // UAV's downlink says whether it takes them (the simulator is the channel).
  void on_map_delta(const msg::MapDelta& delta);
  void on_snapshot(const msg::Snapshot& snapshot);
  // The index of hosted UAV `uav`, or −1: a bundle's entry about a UAV this
  // process does not host is another process's (processes whose ranges
  // overlap share a partition) and is skipped.
  int index_of(int uav) const;
  // Acts on what has come for UAV `index`: its frames in step order, its
  // downlinks and snapshots once their step's frame is in, its next action.
  void advance(int index);
  // Ends an episode finished on board (or overtaken by the simulator) with
  // its report, and starts the next once its start is known.
  void settle();

  // The next message pump: on_* for everything taken, advance(i) for every
  // hosted UAV, then settle(). Episode-scoped messages are taken only then.
  bool in_episode() const { return episode_ >= 0; }
  int episode() const { return episode_; }
  bool run_over() const { return reported_ && episode_ == episodes_ - 1; }
  int count() const { return count_; }
  int first() const { return first_; }
  const evidence::BeliefMap& replica(int index) const;
  // How many distinct replicas the hosted UAVs hold (those whose replicas
  // are whole at one step share one).
  int distinct_replicas() const;
  const Agent& agent(int index) const;
  std::uint64_t episode_seed() const { return episode_seed_; }
  long long rejected() const { return rejected_; }

 private:
  struct Replica;
  struct Hosted;
  std::shared_ptr<Replica> spare();
  std::shared_ptr<Replica> empty_replica();
  evidence::BeliefMap& writable(Hosted& u);
  bool share_whole(Hosted& u, int t);
  void start_episode(const msg::EpisodeStart& s);
  void apply_downlinks(Hosted& u);
  bool valid_frame(const msg::SensorFrame& f) const;
  void refuse(const char* what, int t);
  void take_frame(Hosted& u, const msg::SensorFrame& f);
  void resend_overdue(Hosted& u, int t);
  void send_uplink(Hosted& u, int t);
  void finish_step(Hosted& u, int t, const msg::Downlink& down, const msg::MapDelta* delta, bool snapshot_applied);
  bool apply_snapshot(Hosted& u, const msg::Snapshot& s);
  int oldest_applied() const;
  void forget_applied();
  void act(Hosted& u, int t);
  const float* belief_planes(Hosted& u);
  bool all_done() const;
  void publish_report();

  core::Scenario scenario_;
  evidence::Prediction prediction_;  // belief.prediction: the replicas move as the ground station's map
  int episodes_;
  int first_, count_;
  AgentOutbox& out_;
  std::vector<std::unique_ptr<Hosted>> uavs_;
  std::vector<msg::EpisodeStart> starts_;  // kept until the episode before each is finished
  std::vector<evidence::EvidenceRecord> fresh_;
  // By step, until every hosted UAV is past it: the map's changes and
  // snapshots, each received once for all the UAVs hosted here.
  std::map<int, msg::MapDelta> deltas_;
  std::map<int, msg::Snapshot> snapshots_;
  // Every replica allocated: one a UAV at most, reused once no UAV holds it.
  std::vector<std::shared_ptr<Replica>> pool_;
  int episode_ = -1;
  std::uint64_t episode_seed_ = 0;
  bool reported_ = false;
  long long rejected_ = 0;
  long long lost_downlinks_ = 0;
};

}  // namespace swarm::agents
