#include "sim/env.hpp"

namespace swarm::sim {

Env::Env(core::Scenario scenario, EnvOptions options)
    : scenario_(std::move(scenario)),
      options_(options),
      layout_(agents::ObservationLayout::make(scenario_)),
      sim_(scenario_),
      ground_(scenario_) {
  agents_.reserve(scenario_.uav_count);
  for (int k = 0; k < scenario_.uav_count; ++k) agents_.emplace_back(scenario_, options_.build_observations);
  if (options_.build_observations && layout_.belief >= 0) global_planes_.assign(3 * layout_.plane(), 0.0f);
}

void Env::reset(std::uint64_t seed) {
  sim_.reset(seed);
  start_episode();
}

void Env::reset(std::uint64_t seed, const World& world) {
  sim_.reset(seed, world);
  start_episode();
}

void Env::start_episode() {
  ground_.reset();
  for (int k = 0; k < uav_count(); ++k)
    agents_[k].reset(world().grid.flat(sim_.position(k)), world().blocked);
  if (options_.build_observations) observe();
}

const StepResult& Env::step(const std::vector<int>& actions) {
  const int t = sim_.time() + 1;
  sim_.begin_step(actions);  // §5.1–2
  for (int k = 0; k < uav_count(); ++k) agents_[k].update_link(sim_.linked(k), ground_.observed());
  ground_.begin_step();
  for (int k = 0; k < uav_count(); ++k) {
    const Readings& readings = sim_.sense(k);  // §5.3
    auto& agent = agents_[k];
    if (sim_.linked(k)) {  // §5.4: buffered records first, then this step's
      agent.pending().for_each([&](const evidence::EvidenceRecord& record) { ground_.deliver(record, t); });
      agent.delivered();
      for (const auto& record : readings) ground_.deliver(record, t);
    } else {
      agent.keep(readings.begin(), readings.size());
    }
  }
  const auto& linked = sim_.linked_positions();  // §5.5
  ground_.claim(linked.data(), linked.size(), [this](int cell) { sim_.judge(cell); });
  ground_.age();  // §5.6
  for (auto& agent : agents_) agent.end_step();
  const StepResult& result = sim_.finish_step(ground_.evidence_gain());  // §5.7–8
  if (options_.build_observations) observe();  // §5.9
  return result;
}

void Env::observe() {
  bool planes_ready = false;
  auto global_planes = [&]() {
    if (!planes_ready) {
      ground_.observed().write_planes(global_planes_.data());
      planes_ready = true;
    }
    return global_planes_.data();
  };
  for (int k = 0; k < uav_count(); ++k) agents_[k].observe(world().grid.flat(sim_.position(k)), sim_.time(), global_planes);
}

const EpisodeMetrics& Env::metrics() const {
  metrics_ = sim_.metrics();
  metrics_.records_synced = ground_.synced();
  metrics_.conflicts = ground_.conflicts();
  metrics_.records_buffered = metrics_.records_dropped = 0;
  for (const auto& agent : agents_) {
    metrics_.records_buffered += agent.records_buffered();
    metrics_.records_dropped += agent.records_dropped();
  }
  return metrics_;
}

std::uint64_t episode_digest(const core::Digest& trajectory, const evidence::BeliefMap& map) {
  core::Digest digest = trajectory;
  digest.add(map.digest());
  return digest.value();
}

std::uint64_t Env::digest() const { return episode_digest(sim_.trajectory(), ground_.map()); }

}  // namespace swarm::sim
