#include "sim/env.hpp"

#include "core/grid.hpp"

namespace swarm::sim {

Env::Env(core::Scenario scenario, EnvOptions options)
    : scenario_(std::move(scenario)),
      options_(options),
      layout_(agents::ObservationLayout::make(scenario_)),
      sim_(scenario_),
      ground_(scenario_) {
  agents_.reserve(scenario_.uav_count);
  for (int k = 0; k < scenario_.uav_count; ++k) agents_.emplace_back(scenario_, options_.build_observations);
  in_flight_.resize(static_cast<std::size_t>(scenario_.uav_count));
  // A delayed link holds at most its delay's worth of steps, each a coverage zone (a blockage's buffer more).
  const std::size_t coverage = core::manhattan_ball(scenario_.sensor.radius).size();
  for (auto& line : in_flight_)
    line.configure(scenario_.link.delays() ? coverage * static_cast<std::size_t>(scenario_.link.max_delay() + 1) : 1);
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
  ++episodes_begun_;
  ground_.reset();
  for (auto& line : in_flight_) line.clear();  // what was in flight went with the episode
  records_delayed_ = delay_steps_ = 0;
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
    const auto deliver = [&](const evidence::EvidenceRecord& record) { ground_.deliver(record, t, k); };
    in_flight_[k].deliver_due(t, deliver);  // §5.4: earlier uplinks the channel delayed, as sent
    if (sim_.linked(k)) {  // then this step's uplink: buffered records first, then this step's
      const int arrival = sim_.uplink_arrival(k);
      if (arrival == t) {
        agent.uplink(readings.begin(), readings.size(), deliver);
      } else {
        auto& line = in_flight_[k];
        const auto sent = static_cast<long long>(agent.uplink(
            readings.begin(), readings.size(), [&](const evidence::EvidenceRecord& record) { line.push(arrival, record); }));
        records_delayed_ += sent;
        delay_steps_ += sent * (arrival - t);
      }
    } else {
      agent.keep(readings.begin(), readings.size());
    }
  }
  const auto& linked = sim_.linked_positions();  // §5.5
  ground_.claim(linked.data(), linked.size(), [this](int cell, int observed) { sim_.judge(cell, observed); });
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
  metrics_.records_delayed = records_delayed_;
  metrics_.delay_steps = delay_steps_;
  metrics_.records_buffered = metrics_.records_dropped = 0;
  for (const auto& agent : agents_) {
    metrics_.records_buffered += agent.records_buffered();
    metrics_.records_dropped += agent.records_dropped();
  }
  return metrics_;
}

void write_compact_inputs(const Env& env, const agents::CompactLayout& layout, float* out,
                          const float* pooled_blockage) {
  thread_local std::vector<agents::ObservationView> views;
  thread_local std::vector<std::uint8_t> shares_belief;
  views.clear();
  shares_belief.clear();
  for (int k = 0; k < env.uav_count(); ++k) {
    views.push_back(env.observation(k));
    shares_belief.push_back(env.onboard(k).belief_is_global ? 1 : 0);
  }
  agents::write_compact_inputs(views.data(), shares_belief.data(), views.size(), layout, out, pooled_blockage);
}

void CompactInputs::write(const Env& env, float* out) {
  if (&env != env_ || env.episodes_begun() != episode_) {
    write_compact_inputs(env, layout_, out);
    const std::size_t blocks = static_cast<std::size_t>(layout_.pooled) * layout_.pooled;
    const float* pooled = out + layout_.pooled_offset() + (layout_.belief ? 2 * blocks : 0);
    pooled_blockage_.assign(pooled, pooled + blocks);
    env_ = &env;
    episode_ = env.episodes_begun();
    return;
  }
  write_compact_inputs(env, layout_, out, pooled_blockage_.data());
}

std::uint64_t episode_digest(const core::Digest& trajectory, const evidence::BeliefMap& map) {
  core::Digest digest = trajectory;
  digest.add(map.digest());
  return digest.value();
}

std::uint64_t Env::digest() const { return episode_digest(sim_.trajectory(), ground_.map()); }

}  // namespace swarm::sim
