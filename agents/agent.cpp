#include "agents/agent.hpp"

#include <algorithm>

#include "core/grid.hpp"
#include "evidence/ageing.hpp"

namespace swarm::agents {

Agent::Agent(const core::Scenario& scenario, bool with_observation)
    : gated_(scenario.downlink == core::Downlink::kGated),
      budget_(static_cast<std::size_t>(scenario.link.uplink_budget)),
      aoi_max_(scenario.aoi_max),
      horizon_(scenario.horizon),
      has_belief_planes_(with_observation && scenario.features.belief_obs),
      local_ageing_(evidence::map_ageing(scenario, evidence::observed_model(scenario))),
      local_prediction_(gated_ ? evidence::Prediction::of(scenario) : evidence::Prediction{}) {
  const int cells = scenario.grid_size * scenario.grid_size;
  // A UAV can buffer at most one coverage zone per step of the horizon.
  const std::size_t coverage = core::manhattan_ball(scenario.sensor.radius).size();
  const std::size_t peak = std::min<std::size_t>(coverage * scenario.horizon, std::size_t{1} << 20);
  state_.buffer.configure(static_cast<std::size_t>(scenario.buffer_limit), peak,
                          scenario.buffer_drop == core::BufferDrop::kNewest);
  if (gated_) state_.local = evidence::BeliefMap(cells, evidence::observed_model(scenario));
  if (with_observation) observation_.configure(ObservationLayout::make(scenario));
}

void Agent::reset(int start_cell, const std::vector<std::uint8_t>& blocked) {
  state_.freshness = 0;
  state_.buffer.clear();
  given_up_.clear();
  state_.belief_is_global = true;
  linked_ = !blocked[start_cell];
  buffered_ = dropped_ = resent_ = 0;
  if (!observation_.data().empty()) observation_.set_blockage(blocked);
}

void Agent::update_link(bool linked, const evidence::BeliefMap& last_received) {
  linked_ = linked;
  state_.update_link(linked);
  if (gated_ && !linked && state_.belief_is_global) {
    state_.local.copy_from(last_received);
    state_.belief_is_global = false;
  }
}

void Agent::keep(const evidence::EvidenceRecord* readings, std::size_t count) {
  hold(readings, count);
  if (gated_)
    for (std::size_t i = 0; i < count; ++i) state_.local.fuse(readings[i].cell, readings[i].evidence);
}

void Agent::hold(const evidence::EvidenceRecord* readings, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) give_up(state_.buffer.push(readings[i]));
  buffered_ += static_cast<long long>(count);
}

void Agent::give_up(const std::optional<evidence::EvidenceRecord>& record) {
  if (!record) return;
  ++dropped_;
  if (record->seq != 0) given_up_.add(record->seq);  // numbered: the ground station must not wait for it
}

void Agent::resend(const evidence::EvidenceRecord* records, std::size_t count) {
  for (std::size_t i = count; i-- > 0;) give_up(state_.buffer.push_front(records[i]));
  buffered_ += static_cast<long long>(count);
  resent_ += static_cast<long long>(count);
}

void Agent::end_step() {
  if (linked_) state_.belief_is_global = true;
  else if (!state_.belief_is_global) {
    state_.local.age(local_ageing_);
    state_.local.predict(local_prediction_);  // as the ground station carries its map forward
  }
}

}  // namespace swarm::agents
