#pragma once
// One UAV's on-board logic (docs/model.md §4, §6): its freshness index, the buffer
// of evidence recorded without a link, its own belief copy in gated mode, and
// its observation. The in-process Env and the swarm-agent process both drive
// this class.
#include <cstring>
#include <vector>

#include "agents/observation.hpp"
#include "agents/onboard.hpp"
#include "core/scenario.hpp"

namespace swarm::agents {

class Agent {
 public:
  Agent(const core::Scenario& scenario, bool with_observation);

  // A new episode: no link history, empty buffer, the UAV at `start_cell`.
  void reset(int start_cell, const std::vector<std::uint8_t>& blocked);

  // §5.2 on board. `last_received` is the global map as the UAV last received
  // it: on entering a blocked zone (gated downlink) the UAV keeps a copy.
  void update_link(bool linked, const evidence::BeliefMap& last_received);

  // §5.4 without a link: keep this step's readings in the buffer and, with a
  // gated downlink, fuse them into the own copy.
  void keep(const evidence::EvidenceRecord* readings, std::size_t count);
  // Readings already sent but not acknowledged in their step (a late uplink):
  // kept in the buffer for the next uplink and counted as buffered, without
  // fusing them into the own copy (they were sent with a link).
  void hold(const evidence::EvidenceRecord* readings, std::size_t count);

  // The records waiting for the uplink, oldest first; cleared once delivered.
  const EvidenceBuffer& pending() const { return state_.buffer; }
  void delivered() { state_.buffer.clear(); }
  void delivered(std::size_t oldest) { state_.buffer.drop_oldest(oldest); }

  // §5.6: while blocked the own copy ages like the map it copies.
  void end_step();

  // §5.9 after step `t` (0 at reset). `global_planes()` returns the global map
  // as its belief planes (m_T, m_N, m_U, or p); it is called only when this
  // UAV holds it.
  template <class GlobalPlanes>
  void observe(int cell, int t, GlobalPlanes&& global_planes) {
    observation_.set_position(cell);
    observation_.set_time_left(static_cast<float>(horizon_ - t) / static_cast<float>(horizon_));
    observation_.set_freshness(static_cast<float>(state_.staleness(aoi_max_)));
    if (!has_belief_planes_) return;
    const auto& layout = *observation_.view().layout;
    float* planes = observation_.belief_planes();
    if (state_.belief_is_global) std::memcpy(planes, global_planes(), layout.belief_channels * layout.plane() * sizeof(float));
    else state_.local.write_planes(planes);
  }

  const OnboardState& state() const { return state_; }
  bool linked() const { return linked_; }
  const evidence::BeliefMap& held(const evidence::BeliefMap& global) const {
    return state_.belief_is_global ? global : state_.local;
  }
  const Observation& observation() const { return observation_; }
  long long records_buffered() const { return buffered_; }
  long long records_dropped() const { return dropped_; }

 private:
  bool gated_;
  double aoi_max_;
  int horizon_;
  bool has_belief_planes_;
  evidence::AgeStep local_ageing_;  // the observed map's (belief.ageing)
  OnboardState state_;
  Observation observation_;
  bool linked_ = true;
  long long buffered_ = 0;
  long long dropped_ = 0;
};

}  // namespace swarm::agents
