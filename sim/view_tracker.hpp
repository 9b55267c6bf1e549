#pragma once
// What the simulator knows for `swarm view` (docs/view.md), kept beside the
// protocol without touching it: a replica of the ground station's map built
// from the claims' deltas (the same stored values and decay every agent
// applies, so it is the ground station's map bit for bit), each UAV's records
// drawn, and the events of the run. What the simulator holds anyway (its
// acknowledgements, who is alive) it passes in.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/scenario.hpp"
#include "evidence/belief_map.hpp"
#include "sim/simulator.hpp"
#include "view/frame.hpp"

namespace swarm::sim {

class ViewTracker {
 public:
  explicit ViewTracker(const core::Scenario& scenario);

  void start_episode(int episode, std::uint64_t seed);
  // UAV k drew `readings` records this step (numbered on board from 1).
  void drew(int uav, std::size_t readings) { drawn_[uav] += static_cast<long long>(readings); }
  void synced(long long records) { synced_ = records; }
  // A new agent took UAV k back: it numbers its records after the last ack
  // (`acked`), and what the lost one drew went with it.
  void rejoined(int uav, std::uint64_t acked) { drawn_[uav] = static_cast<long long>(acked); }
  // One cell of the claims' delta, in the map's stored form; then the decay.
  void changed(int cell, double stored_t, double stored_n) { map_.set_stored(cell, stored_t, stored_n); }
  void age(evidence::AgeStep step) {
    map_.age(step);
    map_.predict(prediction_);  // belief.prediction: as the ground station's map
  }
  // Judging a claim at `cell`; call before Simulator::judge.
  void claimed(const Simulator& sim, const ClaimEvent& claim);
  void note(const std::string& event);

  // The frame of the step `sim` just finished, without its events: `acked`
  // is per UAV the highest sequence number the ground station fused,
  // `in_flight` the records of its uplinks the channel holds.
  view::Frame& frame(const Simulator& sim, const std::vector<std::uint8_t>& alive,
                     const std::vector<std::uint64_t>& acked, const std::vector<int>& in_flight, bool realtime,
                     long long deadline_misses);
  // This step's events (a recording holds every step).
  const std::vector<std::string>& step_events() const { return step_events_; }
  // Every event since the last call (a sampled stream).
  std::vector<std::string> take_unsent_events() { return std::exchange(unsent_events_, {}); }
  // Drops this step's events; call once per step after the frames are built.
  void end_step() { step_events_.clear(); }

  const evidence::BeliefMap& map() const { return map_; }

 private:
  std::string where(const Simulator& sim, int cell) const;

  core::Scenario scenario_;
  evidence::BeliefMap map_;
  evidence::Prediction prediction_;
  std::vector<long long> drawn_;
  long long synced_ = 0;
  int episode_ = 0;
  std::uint64_t seed_ = 0;
  std::vector<std::string> step_events_, unsent_events_;
  view::Frame frame_;
};

}  // namespace swarm::sim
