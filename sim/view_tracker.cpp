#include "sim/view_tracker.hpp"

#include <algorithm>

#include "evidence/ageing.hpp"

namespace swarm::sim {

ViewTracker::ViewTracker(const core::Scenario& scenario)
    : scenario_(scenario),
      map_(scenario.grid_size * scenario.grid_size, evidence::observed_model(scenario)),
      prediction_(evidence::Prediction::of(scenario)),
      drawn_(scenario.uav_count, 0) {}

void ViewTracker::start_episode(int episode, std::uint64_t seed) {
  episode_ = episode;
  seed_ = seed;
  map_.reset();
  std::fill(drawn_.begin(), drawn_.end(), 0);
  synced_ = 0;
  note("episode " + std::to_string(episode) + " (seed " + std::to_string(seed) + ") starts");
}

std::string ViewTracker::where(const Simulator& sim, int cell) const {
  const core::Cell c = sim.world().grid.cell(cell);
  return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")";
}

// "step 40: claim at (3, 7), seen at step 38: target verified"; the step
// seen is left out when the evidence is of the claim's step.
void ViewTracker::claimed(const Simulator& sim, const ClaimEvent& claim) {
  const bool hit = claim.verified();
  const std::string seen = claim.observed > 0 && claim.observed < claim.t
                               ? ", seen at step " + std::to_string(claim.observed)
                               : "";
  note("step " + std::to_string(claim.t) + ": " + (hit ? "claim at " : "false claim at ") + where(sim, claim.cell) +
       seen + (hit ? ": target verified" : ": no target"));
}

void ViewTracker::note(const std::string& event) {
  step_events_.push_back(event);
  unsent_events_.push_back(event);
}

view::Frame& ViewTracker::frame(const Simulator& sim, const std::vector<std::uint8_t>& alive,
                                const std::vector<std::uint64_t>& acked, const std::vector<int>& in_flight,
                                bool realtime, long long deadline_misses) {
  const World& world = sim.world();
  const StepResult& step = sim.last_step();
  const EpisodeMetrics& metrics = sim.metrics();
  view::Frame& f = frame_;
  f.episode = episode_;
  f.seed = seed_;
  f.t = sim.time();
  f.horizon = scenario_.horizon;
  f.grid = scenario_.grid_size;
  f.realtime = realtime;
  f.bayes = map_.model().bayes;
  f.reward = step.reward;
  f.episode_return = metrics.episode_return;
  f.verified = metrics.verified;
  f.mission = scenario_.mission;
  f.false_claims = metrics.false_claims;
  f.done = step.done;
  f.success = step.success;
  f.synced = synced_;
  f.deadline_misses = deadline_misses;
  f.blocked_cells.clear();
  for (int c = 0; c < static_cast<int>(world.blocked.size()); ++c)
    if (world.blocked[c]) f.blocked_cells.push_back(c);
  const int uavs = scenario_.uav_count;
  f.uav_cells.resize(uavs);
  f.uav_state.resize(uavs);
  f.freshness.resize(uavs);
  f.buffered.resize(uavs);
  f.in_flight.resize(uavs);
  f.burst_bad.resize(uavs);
  for (int k = 0; k < uavs; ++k) {
    const core::Cell cell = sim.position(k);
    f.uav_cells[k] = world.grid.flat(cell);
    const auto state = !alive[k]              ? view::UavState::kLost
                       : sim.linked(k)        ? view::UavState::kLinked
                       : world.has_link(cell) ? view::UavState::kOutage
                                              : view::UavState::kBlocked;
    f.uav_state[k] = static_cast<std::uint8_t>(state);
    f.freshness[k] = sim.freshness(k);
    f.in_flight[k] = in_flight[k];
    f.burst_bad[k] = scenario_.link.bursty() && sim.channel().in_bad_state(k) ? 1 : 0;
    // A lost UAV's buffer is its agent's, out of reach: shown as none. What
    // is not fused is on board or, sent, in the channel.
    long long unfused = alive[k] ? std::max(0LL, drawn_[k] - static_cast<long long>(acked[k]) - in_flight[k]) : 0;
    if (scenario_.buffer_limit > 0) unfused = std::min<long long>(unfused, scenario_.buffer_limit);
    f.buffered[k] = static_cast<int>(unfused);
  }
  f.target_cells = world.target_cells;
  f.target_verified.resize(world.target_active.size());
  for (std::size_t i = 0; i < world.target_active.size(); ++i) f.target_verified[i] = world.target_active[i] ? 0 : 1;
  const int cells = map_.cells();
  f.m_t.resize(cells);
  f.m_u.resize(f.bayes ? 0 : cells);
  for (int c = 0; c < cells; ++c) {
    const evidence::Mass m = map_.at(c);
    f.m_t[c] = view::quantise(m.t);
    if (!f.bayes) f.m_u[c] = view::quantise(m.u);
  }
  return f;
}

}  // namespace swarm::sim
