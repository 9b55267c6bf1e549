#include "sim/simulator.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace swarm::sim {

double team_reward(const core::Scenario& scenario, int verified, double evidence_gain, double staleness,
                   int false_claims) {
  const auto& w = scenario.reward;
  double reward = w.verify * verified - w.step;
  if (scenario.features.evidence_reward) reward += w.evidence * evidence_gain;
  if (scenario.features.freshness_penalty) reward -= w.freshness * staleness;
  if (w.false_claim > 0) reward -= w.false_claim * false_claims;  // absent at 0: the paper's reward, bit for bit
  return reward;
}

Simulator::Simulator(const core::Scenario& scenario)
    : scenario_(scenario), sensor_(scenario.sensor), channel_(scenario), mover_(scenario) {
  core::validate(scenario_);
  const int uavs = scenario_.uav_count;
  positions_.resize(uavs);
  linked_positions_.reserve(uavs);
  linked_.assign(uavs, 1);
  arrival_.assign(uavs, 0);
  freshness_.assign(uavs, 0);
  sensor_rngs_.resize(uavs);
  readings_.resize(uavs);
  // A cell is claimed at most once a step; this covers the claims of most
  // episodes without an allocation while they run (docs/model.md §10).
  claims_.reserve(static_cast<std::size_t>(std::min(scenario_.grid_size * scenario_.grid_size, 1 << 14)));
  for (auto& r : readings_) r.storage.resize(sensor_.coverage().size());
  fault_from_.assign(uavs, scenario_.horizon + 1);
  fault_thresholds_.resize(uavs);
  for (const auto& fault : scenario_.faults) {
    fault_from_[fault.uav] = fault.from;
    fault_thresholds_[fault.uav] = sensor_.faulty(fault);
  }
}

void Simulator::reset(std::uint64_t seed) {
  generate_world(scenario_, seed, world_);
  start_episode(seed);
}

void Simulator::reset(std::uint64_t seed, const World& world) {
  if (world.grid.size() != scenario_.grid_size || static_cast<int>(world.starts.size()) != scenario_.uav_count)
    throw std::invalid_argument("the given world does not match the scenario's grid size and UAV count");
  world_ = world;
  start_episode(seed);
}

void Simulator::start_episode(std::uint64_t seed) {
  t_ = 0;
  done_ = false;
  freshness_sum_ = 0;
  result_ = StepResult{};
  metrics_ = EpisodeMetrics{};
  trajectory_ = core::Digest{};
  trajectory_.add(seed);
  mover_.reset(seed);
  channel_.reset(seed);
  target_moves_.clear();
  claims_.clear();
  cells_then_step_ = cells_then_t_ = -1;
  if (scenario_.target_motion.moves()) target_starts_ = world_.target_cells;
  for (int k = 0; k < uav_count(); ++k) {
    positions_[k] = world_.starts[k];
    linked_[k] = world_.has_link(positions_[k]);
    freshness_[k] = 0;
    sensor_rngs_[k].reseed(core::derive_seed(seed, core::Stream::kSensor, static_cast<std::uint64_t>(k)));
    trajectory_.add(world_.grid.flat(positions_[k]));
  }
}

void Simulator::check_actions(const std::vector<int>& actions) const {
  if (done_) throw std::logic_error("step: the episode is over (or was never reset); call reset() first");
  if (static_cast<int>(actions.size()) != uav_count())
    throw std::invalid_argument("step: got " + std::to_string(actions.size()) + " actions for " +
                                std::to_string(uav_count()) + " UAVs");
  for (int k = 0; k < uav_count(); ++k)
    if (actions[k] < 0 || actions[k] >= core::kActionCount)
      throw std::invalid_argument("step: action " + std::to_string(actions[k]) + " of UAV " + std::to_string(k) +
                                  " is not one of 0 stay, 1 north, 2 south, 3 west, 4 east");
}

void Simulator::begin_step(const std::vector<int>& actions) {
  check_actions(actions);
  result_ = StepResult{};
  ++t_;
  if (scenario_.target_motion.moves()) move_targets();
  linked_positions_.clear();
  for (int k = 0; k < uav_count(); ++k) {
    positions_[k] = world_.grid.moved(positions_[k], actions[k]);
    const bool accessible = world_.has_link(positions_[k]);
    const bool link = scenario_.link.gates() ? channel_.link(k, positions_[k], accessible) : accessible;
    linked_[k] = link;
    arrival_[k] = link && scenario_.link.delays() ? channel_.arrival(k, t_) : t_;
    if (link) linked_positions_.push_back(positions_[k]);
    freshness_[k] = link ? 0 : freshness_[k] + 1;
    result_.staleness += std::min(freshness_[k] / scenario_.aoi_max, 1.0);
    metrics_.blocked_steps += accessible ? 0 : 1;
    metrics_.outage_steps += accessible && !link ? 1 : 0;
    metrics_.peak_freshness = std::max(metrics_.peak_freshness, freshness_[k]);
    freshness_sum_ += freshness_[k];
  }
}

// Moving targets only, so that a static world's digests stay as they were.
void Simulator::move_targets() {
  const std::size_t before = target_moves_.size();
  mover_.step(t_, world_, positions_, target_moves_);
  for (std::size_t i = before; i < target_moves_.size(); ++i) {
    trajectory_.add(target_moves_[i].target);
    trajectory_.add(target_moves_[i].cell);
  }
}

const Readings& Simulator::sense(int k) {
  Readings& readings = readings_[k];
  evidence::EvidenceRecord* record = readings.storage.data();
  core::Rng& rng = sensor_rngs_[k];
  const Sensor::Thresholds* fault = faulty(k) ? &fault_thresholds_[k] : nullptr;
  // Ascending flat index, as docs/model.md §5.3 orders the draws.
  core::for_each_in_ball(world_.grid, positions_[k], scenario_.sensor.radius, [&](int cell, int distance) {
    const bool target = world_.active_target_at(cell) >= 0;
    const bool reading = fault ? Sensor::read(rng, distance, target, *fault) : sensor_.read(rng, distance, target);
    // Field by field: building the record whole on the stack and copying
    // it stalls on store forwarding (measured: half the time of sensing).
    record->cell = cell;
    record->t_obs = t_;
    record->evidence = sensor_.evidence(distance, reading);
    ++record;
  });
  readings.count = static_cast<std::size_t>(record - readings.storage.data());
  return readings;
}

int Simulator::active_target_at(int cell, int step) {
  if (step >= t_ || !scenario_.target_motion.moves()) return world_.active_target_at(cell);
  // Every target's cell at `step`: today's, with the moves made since undone
  // (newest first). Built once per step and observation step: a step's claims
  // mostly speak for the same few steps.
  if (cells_then_step_ != step || cells_then_t_ != t_) {
    cells_then_ = world_.target_cells;
    for (auto move = target_moves_.rbegin(); move != target_moves_.rend() && move->t > step; ++move)
      cells_then_[static_cast<std::size_t>(move->target)] = move->from;
    cells_then_step_ = step;
    cells_then_t_ = t_;
  }
  // Active targets never shared a cell, so at most one matches.
  for (std::size_t h = 0; h < cells_then_.size(); ++h)
    if (cells_then_[h] == cell && world_.target_active[h]) return static_cast<int>(h);
  return -1;
}

const ClaimEvent& Simulator::judge(int cell, int observed) {
  const bool then = scenario_.claims.judge == core::ClaimJudge::kObserved && observed > 0;
  const int target = then ? active_target_at(cell, observed) : world_.active_target_at(cell);
  if (target >= 0) {
    world_.target_active[target] = 0;
    ++result_.verified;
    trajectory_.add(target);
  } else {
    ++result_.false_claims;
    if (metrics_.first_false_claim == 0) metrics_.first_false_claim = t_;
  }
  claims_.push_back({t_, cell, observed, target});
  return claims_.back();
}

const StepResult& Simulator::finish_step(double evidence_gain) {
  result_.evidence_gain = evidence_gain;
  result_.reward = team_reward(scenario_, result_.verified, evidence_gain, result_.staleness, result_.false_claims);
  metrics_.episode_return += result_.reward;
  metrics_.verified += result_.verified;
  metrics_.false_claims += result_.false_claims;
  metrics_.length = t_;
  metrics_.mean_freshness = static_cast<double>(freshness_sum_) / (static_cast<double>(t_) * uav_count());
  result_.success = metrics_.verified >= scenario_.mission;
  // Success is tested first, as for the horizon: reaching D on the step that
  // passes the limit of false claims is a success.
  const int max_false = scenario_.claims.max_false;
  metrics_.false_claims_exceeded = !result_.success && max_false >= 0 && metrics_.false_claims > max_false;
  result_.done = result_.success || t_ >= scenario_.horizon || metrics_.false_claims_exceeded;
  metrics_.success = result_.success;
  done_ = result_.done;
  trajectory_.add(t_);
  for (const auto p : positions_) trajectory_.add(world_.grid.flat(p));
  trajectory_.add(result_.reward);
  return result_;
}

}  // namespace swarm::sim
