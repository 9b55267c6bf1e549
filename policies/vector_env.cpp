#include "policies/vector_env.hpp"

#include <algorithm>

#include "core/rng.hpp"

namespace swarm::policies::learn {

namespace {
constexpr std::size_t kRecentEpisodes = 20;
}

VectorEnv::VectorEnv(const core::Scenario& scenario, int count, std::uint64_t seed, long long started,
                     long long finished)
    : seed_(seed), uavs_(scenario.uav_count), finished_(finished), started_(started) {
  envs_.reserve(static_cast<std::size_t>(count));
  seeds_.resize(static_cast<std::size_t>(count));
  for (int e = 0; e < count; ++e) {
    envs_.emplace_back(scenario);
    begin(e);
  }
}

void VectorEnv::begin(int e) {
  seeds_[e] = core::derive_seed(seed_, core::Stream::kWorld, static_cast<std::uint64_t>(started_++));
  envs_[e].reset(seeds_[e]);
}

float* write_uav_inputs(const sim::Env& env, const InputSpec& spec, float* out) {
  const std::size_t floats = spec.floats();
  if (spec.is_compact()) {  // the UAVs' shared pooled maps computed once
    sim::write_compact_inputs(env, spec.compact, out);
    return out + floats * static_cast<std::size_t>(env.uav_count());
  }
  for (int k = 0; k < env.uav_count(); ++k, out += floats) spec.write(env.observation(k), out);
  return out;
}

void VectorEnv::write_inputs(const InputSpec& spec, float* out) const {
  for (const auto& env : envs_) out = write_uav_inputs(env, spec, out);
}

sim::StepResult VectorEnv::step(int e, const std::vector<int>& actions) {
  const sim::StepResult result = envs_[e].step(actions);
  if (result.done) {
    recent_.push_back(envs_[e].metrics());
    if (recent_.size() > kRecentEpisodes) recent_.pop_front();
    ++finished_;
    begin(e);
  }
  return result;
}

}  // namespace swarm::policies::learn
