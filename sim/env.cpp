#include "sim/env.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

namespace swarm::sim {

Env::Env(core::Scenario scenario, EnvOptions options)
    : scenario_(std::move(scenario)),
      options_(options),
      sensor_(scenario_.sensor),
      sync_{scenario_.aoi_rate, scenario_.features.aoi_weighting},
      claim_{scenario_.verify_belief, scenario_.verify_undetermined},
      layout_(agents::ObservationLayout::make(scenario_.grid_size, scenario_.features)) {
  core::validate(scenario_);
  const int uavs = scenario_.uav_count;
  const int cells = scenario_.grid_size * scenario_.grid_size;
  const std::size_t coverage = sensor_.coverage().size();
  global_ = gs::BeliefMap(cells);
  onboard_.resize(uavs);
  // A UAV can buffer at most one coverage zone per step of the horizon.
  const std::size_t peak = std::min<std::size_t>(coverage * scenario_.horizon, std::size_t{1} << 20);
  for (auto& state : onboard_) {
    state.buffer.configure(static_cast<std::size_t>(scenario_.buffer_limit), peak);
    if (scenario_.downlink == core::Downlink::kGated) state.local = gs::BeliefMap(cells);
  }
  positions_.resize(uavs);
  linked_.assign(uavs, 1);
  sensor_rngs_.resize(uavs);
  fresh_.resize(uavs);
  for (auto& readings : fresh_) readings.storage.resize(coverage);
  judged_in_.assign(cells, 0);
  if (options_.build_observations) {
    observations_.resize(uavs);
    for (auto& observation : observations_) observation.configure(layout_);
    if (layout_.belief >= 0) global_planes_.assign(3 * layout_.plane(), 0.0f);
  }
}

void Env::reset(std::uint64_t seed) {
  generate_world(scenario_, seed, world_);
  start_episode(seed);
}

void Env::reset(std::uint64_t seed, const World& world) {
  if (world.grid.size() != scenario_.grid_size || static_cast<int>(world.starts.size()) != scenario_.uav_count)
    throw std::invalid_argument("the given world does not match the scenario's grid size and UAV count");
  world_ = world;
  start_episode(seed);
}

void Env::start_episode(std::uint64_t seed) {
  t_ = 0;
  done_ = false;
  freshness_sum_ = 0;
  result_ = StepResult{};
  metrics_ = EpisodeMetrics{};
  trajectory_ = core::Digest{};
  trajectory_.add(seed);
  global_.reset();
  for (int k = 0; k < uav_count(); ++k) {
    positions_[k] = world_.starts[k];
    linked_[k] = world_.has_link(positions_[k]);
    sensor_rngs_[k].reseed(core::derive_seed(seed, core::Stream::kSensor, static_cast<std::uint64_t>(k)));
    auto& state = onboard_[k];
    state.freshness = 0;
    state.buffer.clear();
    state.belief_is_global = true;
    trajectory_.add(world_.grid.flat(positions_[k]));
  }
  if (options_.build_observations) {
    for (auto& observation : observations_) observation.set_blockage(world_.blocked);
    build_observations();
  }
}

const StepResult& Env::step(const std::vector<int>& actions) {
  if (done_) throw std::logic_error("Env::step: the episode is over (or was never reset); call reset() first");
  check_actions(actions);
  result_ = StepResult{};
  ++t_;
  move_and_link(actions);  // §5.1–2
  sense();                 // §5.3
  fuse();                  // §5.4
  verify();                // §5.5
  decay();                 // §5.6
  finish_step();           // §5.7–8
  if (options_.build_observations) build_observations();  // §5.9
  return result_;
}

void Env::check_actions(const std::vector<int>& actions) const {
  if (static_cast<int>(actions.size()) != uav_count())
    throw std::invalid_argument("Env::step: got " + std::to_string(actions.size()) + " actions for " +
                                std::to_string(uav_count()) + " UAVs");
  for (int k = 0; k < uav_count(); ++k)
    if (actions[k] < 0 || actions[k] >= core::kActionCount)
      throw std::invalid_argument("Env::step: action " + std::to_string(actions[k]) + " of UAV " +
                                  std::to_string(k) + " is not one of 0 stay, 1 north, 2 south, 3 west, 4 east");
}

void Env::move_and_link(const std::vector<int>& actions) {
  const bool gated = scenario_.downlink == core::Downlink::kGated;
  for (int k = 0; k < uav_count(); ++k) {
    positions_[k] = world_.grid.moved(positions_[k], actions[k]);
    const bool link = world_.has_link(positions_[k]);
    linked_[k] = link;
    auto& state = onboard_[k];
    state.update_link(link);
    // Entering a blocked zone: the UAV keeps the map as it last received it,
    // which is the global map as the previous step left it.
    if (gated && !link && state.belief_is_global) {
      state.local.copy_from(global_);
      state.belief_is_global = false;
    }
    result_.staleness += state.staleness(scenario_.aoi_max);
    metrics_.blocked_steps += link ? 0 : 1;
    metrics_.peak_freshness = std::max(metrics_.peak_freshness, state.freshness);
    freshness_sum_ += state.freshness;
  }
}

void Env::sense() {
  // Row by row over the coverage zone clipped to the grid: ascending flat
  // index, as MODEL.md §5.3 orders the draws, with no per-cell bounds test.
  const int size = world_.grid.size();
  const int radius = scenario_.sensor.radius;
  for (int k = 0; k < uav_count(); ++k) {
    gs::EvidenceRecord* record = fresh_[k].storage.data();
    core::Rng& rng = sensor_rngs_[k];
    const core::Cell centre = positions_[k];
    const int y_first = std::max(0, centre.y - radius), y_last = std::min(size - 1, centre.y + radius);
    for (int y = y_first; y <= y_last; ++y) {
      const int dy = std::abs(y - centre.y), reach = radius - dy;
      const int x_first = std::max(0, centre.x - reach), x_last = std::min(size - 1, centre.x + reach);
      for (int x = x_first; x <= x_last; ++x) {
        const int cell = y * size + x;
        const int distance = dy + std::abs(x - centre.x);
        const bool reading = sensor_.read(rng, distance, world_.active_target_at(cell) >= 0);
        // Field by field: building the record whole on the stack and copying
        // it stalls on store forwarding (measured: half the time of sense()).
        record->cell = cell;
        record->t_obs = t_;
        record->evidence = sensor_.evidence(distance, reading);
        ++record;
      }
    }
    fresh_[k].count = static_cast<std::size_t>(record - fresh_[k].storage.data());
  }
}

inline void Env::fuse_into_global(int cell, const gs::Mass& evidence) {
  if (!global_.fuse(cell, evidence, &gain_ledger_)) ++metrics_.conflicts;
}

void Env::fuse() {
  const bool gated = scenario_.downlink == core::Downlink::kGated;
  gain_ledger_.clear();
  for (int k = 0; k < uav_count(); ++k) {
    auto& state = onboard_[k];
    if (linked_[k]) {
      // Back in range: the buffered records first, ψ-weighted, in recorded order.
      state.buffer.for_each([&](const gs::EvidenceRecord& record) {
        fuse_into_global(record.cell, sync_.weighted(record, t_));
      });
      metrics_.records_synced += static_cast<long long>(state.buffer.size());
      state.buffer.clear();
      for (const auto& record : fresh_[k]) fuse_into_global(record.cell, record.evidence);
    } else {
      for (const auto& record : fresh_[k]) {
        metrics_.records_dropped += state.buffer.push(record) ? 1 : 0;
        if (gated) state.local.fuse(record.cell, record.evidence);
      }
      metrics_.records_buffered += static_cast<long long>(fresh_[k].size());
    }
  }
  result_.evidence_gain = gain_ledger_.gain();
}

void Env::verify() {
  // Each covered cell of a linked UAV is judged once, however many UAVs cover
  // it. Judgements are independent of one another, so visiting the union in
  // any order gives the result of ascending flat order.
  ++judging_round_;
  for (int k = 0; k < uav_count(); ++k) {
    if (!linked_[k]) continue;
    for (const auto& record : fresh_[k]) {
      const int cell = record.cell;
      if (judged_in_[cell] == judging_round_) continue;
      judged_in_[cell] = judging_round_;
      if (!claim_.qualifies(global_.at(cell))) continue;
      const int target = world_.active_target_at(cell);
      if (target >= 0) {
        world_.target_active[target] = 0;
        ++result_.verified;
        trajectory_.add(target);
      } else {
        ++result_.false_claims;
      }
      global_.set(cell, gs::kCleared);
    }
  }
}

void Env::decay() {
  const double w = scenario_.belief_decay;
  global_.decay(w);
  for (int k = 0; k < uav_count(); ++k) {
    auto& state = onboard_[k];
    if (linked_[k]) state.belief_is_global = true;
    else if (!state.belief_is_global) state.local.decay(w);
  }
}

void Env::finish_step() {
  const auto& w = scenario_.reward;
  const auto& features = scenario_.features;
  double reward = w.verify * result_.verified - w.step;
  if (features.evidence_reward) reward += w.evidence * result_.evidence_gain;
  if (features.freshness_penalty) reward -= w.freshness * result_.staleness;
  result_.reward = reward;

  metrics_.episode_return += reward;
  metrics_.verified += result_.verified;
  metrics_.false_claims += result_.false_claims;
  metrics_.length = t_;
  metrics_.mean_freshness = static_cast<double>(freshness_sum_) / (static_cast<double>(t_) * uav_count());
  result_.success = metrics_.verified >= scenario_.mission;
  result_.done = result_.success || t_ >= scenario_.horizon;
  metrics_.success = result_.success;
  done_ = result_.done;

  trajectory_.add(t_);
  for (const auto p : positions_) trajectory_.add(world_.grid.flat(p));
  trajectory_.add(reward);
}

const gs::BeliefMap& Env::held_belief(int uav) const {
  return onboard_[uav].belief_is_global ? global_ : onboard_[uav].local;
}

void Env::build_observations() {
  const bool with_belief = layout_.belief >= 0;
  bool global_planes_ready = false;
  for (int k = 0; k < uav_count(); ++k) {
    auto& observation = observations_[k];
    observation.set_position(world_.grid.flat(positions_[k]));
    observation.set_freshness(static_cast<float>(onboard_[k].staleness(scenario_.aoi_max)));
    if (!with_belief) continue;
    const std::size_t plane = layout_.plane();
    float* planes = observation.belief_planes();
    if (!onboard_[k].belief_is_global) {
      onboard_[k].local.write_planes(planes, planes + plane, planes + 2 * plane);
      continue;
    }
    if (!global_planes_ready) {
      float* g = global_planes_.data();
      global_.write_planes(g, g + plane, g + 2 * plane);
      global_planes_ready = true;
    }
    std::memcpy(planes, global_planes_.data(), global_planes_.size() * sizeof(float));
  }
}

std::uint64_t Env::digest() const {
  core::Digest digest = trajectory_;
  digest.add(global_.digest());
  return digest.value();
}

}  // namespace swarm::sim
