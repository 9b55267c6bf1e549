#pragma once
// One UAV's on-board logic (docs/model.md §4, §6): its freshness index, the buffer
// of evidence recorded without a link, its own belief copy in gated mode, and
// its observation. The in-process Env and the swarm-agent process both drive
// this class.
#include <algorithm>
#include <cstring>
#include <optional>
#include <vector>

#include "agents/given_up.hpp"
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
  // Readings kept on board with a link: what the uplink budget left of this
  // step's. Kept in the buffer for the next uplink and counted as buffered,
  // without fusing them into the own copy (the UAV holds the global map).
  void hold(const evidence::EvidenceRecord* readings, std::size_t count);
  // Records sent and not acknowledged in time (a late uplink, in real time),
  // oldest first, older than every record buffered: back in front of the
  // buffer to be sent again, counted as buffered.
  void resend(const evidence::EvidenceRecord* records, std::size_t count);

  // §5.4 with a link: this step's uplink, each record handed to send(record)
  // in order: the buffered records oldest first, then this step's readings,
  // at most link.uplink_budget in all (0: no limit). The sent records leave
  // the buffer; what the budget leaves of this step's readings is held.
  // Returns how many were sent.
  template <class Send>
  std::size_t uplink(const evidence::EvidenceRecord* readings, std::size_t count, Send&& send) {
    std::size_t room = budget_ == 0 ? state_.buffer.size() + count : budget_;
    const std::size_t buffered = std::min(room, state_.buffer.size());
    for (std::size_t i = 0; i < buffered; ++i) send(state_.buffer[i]);
    state_.buffer.drop_oldest(buffered);
    room -= buffered;
    const std::size_t fresh = std::min(room, count);
    for (std::size_t i = 0; i < fresh; ++i) send(readings[i]);
    if (fresh < count) hold(readings + fresh, count - fresh);
    return buffered + fresh;
  }

  // The records waiting for the uplink, oldest first.
  const EvidenceBuffer& pending() const { return state_.buffer; }
  void delivered(std::size_t oldest) { state_.buffer.drop_oldest(oldest); }
  // The numbered records given up on board and not yet acknowledged past
  // (GivenUp), and an acknowledgement up to `acked`.
  const GivenUp& given_up() const { return given_up_; }
  void acknowledged_through(std::uint64_t acked) { given_up_.forget_through(acked); }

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
    if (state_.belief_is_global && share_global_planes_) return observation_.share_belief(global_planes());
    // Written into the observation's own planes (which ends any sharing).
    float* planes = observation_.belief_planes();
    if (!state_.belief_is_global) return state_.local.write_planes(planes);
    const auto& layout = *observation_.view().layout;
    std::memcpy(planes, global_planes(), layout.belief_channels * layout.plane() * sizeof(float));
  }

  // From now on an observation of the global map reads the planes
  // global_planes() returns where they lie instead of copying them
  // (ObservationView::belief): for an agent process, whose planes stay put
  // until the policy has acted. The in-process environment keeps the copy:
  // its views are read later, and whole (Python's arrays).
  void share_global_planes() { share_global_planes_ = true; }

  const OnboardState& state() const { return state_; }
  bool linked() const { return linked_; }
  const evidence::BeliefMap& held(const evidence::BeliefMap& global) const {
    return state_.belief_is_global ? global : state_.local;
  }
  const Observation& observation() const { return observation_; }
  long long records_buffered() const { return buffered_; }
  long long records_dropped() const { return dropped_; }
  long long records_resent() const { return resent_; }

 private:
  void give_up(const std::optional<evidence::EvidenceRecord>& record);

  bool gated_;
  bool share_global_planes_ = false;
  std::size_t budget_;  // link.uplink_budget; 0: no limit
  double aoi_max_;
  int horizon_;
  bool has_belief_planes_;
  evidence::AgeStep local_ageing_;  // the observed map's (belief.ageing)
  evidence::Prediction local_prediction_;  // belief.prediction, for the copy of a gated UAV
  OnboardState state_;
  Observation observation_;
  bool linked_ = true;
  long long buffered_ = 0;
  long long dropped_ = 0;
  long long resent_ = 0;
  GivenUp given_up_;
};

}  // namespace swarm::agents
