#pragma once
// Training's side of the environment: E in-process environments stepped in
// one thread, each starting a new episode as soon as one ends. Episode k of
// a run (counted over all environments, in the order they begin) is drawn
// from derive_seed(run seed, kWorld, k), so a run reproduces from its seed.
#include <cstdint>
#include <deque>
#include <vector>

#include "core/scenario.hpp"
#include "policies/network_input.hpp"
#include "sim/env.hpp"

namespace swarm::policies::learn {

class VectorEnv {
 public:
  // `started` and `finished` carry a resumed run's counts on.
  VectorEnv(const core::Scenario& scenario, int count, std::uint64_t seed, long long started, long long finished = 0);

  int size() const { return static_cast<int>(envs_.size()); }
  int uavs() const { return uavs_; }
  // Every UAV's network input, as [E, K, spec.floats()] floats.
  void write_inputs(const InputSpec& spec, float* out) const;
  // Steps environment e; when its episode ends, records it and begins the next.
  sim::StepResult step(int e, const std::vector<int>& actions);

  // The last (up to) 20 finished episodes, oldest first.
  const std::deque<sim::EpisodeMetrics>& recent() const { return recent_; }
  long long finished() const { return finished_; }
  long long started() const { return started_; }
  const sim::Env& env(int e) const { return envs_[e]; }
  std::uint64_t seed(int e) const { return seeds_[e]; }  // of environment e's current episode

 private:
  void begin(int e);

  std::uint64_t seed_;
  int uavs_;
  std::vector<sim::Env> envs_;
  std::vector<std::uint64_t> seeds_;
  std::deque<sim::EpisodeMetrics> recent_;
  long long finished_ = 0;
  long long started_ = 0;
};

// Writes every UAV's network input of `env` to `out` ([K, spec.floats()]
// floats) and returns the end of what it wrote.
float* write_uav_inputs(const sim::Env& env, const InputSpec& spec, float* out);

// Set by request_stop() (SIGINT in `swarm train`).
bool stop_requested() noexcept;

}  // namespace swarm::policies::learn
