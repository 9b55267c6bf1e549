#pragma once
// The ground station's side of the per-tick protocol (docs/dds.md), without
// DDS: what it holds between ticks, what a received tick close or stray uplink
// does to it, and what it sends back. swarm-gs (ground_station/gs_main.cpp) is
// a thin adapter between this class and the topics; tests drive it directly
// with scripted message sequences.
//
// It fuses each delivered record exactly once, in the canonical order of
// docs/model.md §5 (UAV by UAV, in the order recorded), and rejects and counts
// what must not reach the map. With a journal it writes every tick close
// before processing it, and one constructed on the same journal replays it and
// goes on where the dead one stopped (ground_station/journal.hpp).
#include <cstdint>
#include <vector>

#include "core/scenario.hpp"
#include "ground_station/ground_station.hpp"
#include "ground_station/journal.hpp"
#include "protocol/messages.hpp"

namespace swarm::gs {

// The ground station's episode report.
struct StationReport {
  int episode = 0;
  std::uint64_t digest = 0;  // of the map
  long long synced = 0, conflicts = 0;
  long long rejected = 0, duplicates = 0, fused = 0;
  long long given_up = 0;         // seqs stepped over: given up on board (Uplink::given_up)
  long long out_of_sequence = 0;  // records refused for a missing seq before them (they come again)
  long long acked = 0;  // Σ over UAVs of the acknowledged seq: fused + given_up
  std::vector<double> reliability;  // reliability.discount: each UAV's weight at the end (else empty)
};

// Where the protocol's messages go: the process's writers, or a test's log.
class StationOutbox {
 public:
  virtual ~StationOutbox() = default;
  virtual void claims(const msg::Claims& claims) = 0;
  // What brings the UAVs back in range at a step up to the map, once for all
  // of them (msg::Snapshot: the cells changed since their replicas' step).
  virtual void snapshot(const msg::Snapshot& snapshot) = 0;
  virtual void report(const StationReport& report) = 0;
  // A tick processed (not replayed): for SWARM_TRACE_MAPS.
  virtual void processed(int /*episode*/, int /*t*/, const evidence::BeliefMap& /*map*/) {}
  // A message refused, and why (the process prints it).
  virtual void refused(const char* /*what*/, int /*t*/) {}
};

class StationProtocol {
 public:
  // `journal` may be null; when given, what it recovered is replayed now.
  StationProtocol(const core::Scenario& scenario, int episodes, Journal* journal, StationOutbox& out);

  // Once the simulator can hear us: answers again the tick a dead ground
  // station may not have answered, and its report if it had one.
  void resume();

  void on_tick_close(const msg::TickClose& close);
  // Uplinks reach the ground station only bundled in the simulator's tick
  // close; one on the uplink topic itself is foreign: checked, counted, never fused.
  void on_foreign_uplink(const msg::Uplink& uplink);

  bool finished() const { return finished_episodes_ >= episodes_; }
  int episode() const { return episode_; }
  int tick() const { return tick_; }
  bool reported() const { return reported_; }
  const GroundStation& ground() const { return ground_; }
  std::uint64_t fused_upto(int uav) const { return fused_upto_[static_cast<std::size_t>(uav)]; }
  long long rejected() const { return rejected_; }
  long long duplicates() const { return duplicates_; }
  long long fused() const { return fused_; }

 private:
  void recover();
  void start_episode(int episode);
  void reset_episode(int episode);
  void end_episode();
  bool valid_close(const msg::TickClose& c);
  bool valid_record(const evidence::EvidenceRecord& r, int t, int step) const;
  bool valid_given_up(const std::vector<std::uint64_t>& pairs, int step) const;
  std::uint64_t most_seq(int step) const;
  void screen(const msg::Uplink& u, bool fuse);
  void process_tick(const msg::TickClose& c, bool publish);
  void answer_again();
  void mark_changed(int cell);
  void take_snapshot(int since);
  void publish_report();

  core::Scenario scenario_;
  int episodes_;
  Journal* journal_;
  StationOutbox& out_;
  GroundStation ground_;
  int episode_ = -1;
  bool reported_ = false;
  int tick_ = 0;
  int finished_episodes_ = 0;
  std::vector<std::uint64_t> fused_upto_;
  std::vector<std::uint8_t> linked_before_, linked_now_;  // per UAV, in the last tick's close and this one's
  std::vector<int> changed_;
  msg::Claims claims_;              // the last tick's answer, kept to answer again
  std::vector<int> snapshot_uavs_;  // UAVs back in range at the last tick: they get a snapshot
  msg::Snapshot snapshot_;          // theirs, kept to answer again
  std::vector<int> changed_tick_;   // per cell: the tick of its last change this episode (0: none)
  int folded_tick_ = 0;             // the last tick the map folded a plane's scale into its cells
  std::vector<core::Cell> positions_;
  long long rejected_ = 0, duplicates_ = 0, fused_ = 0, given_up_ = 0, out_of_sequence_ = 0;
};

}  // namespace swarm::gs
