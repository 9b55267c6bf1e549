#pragma once
// The in-process environment: the simulator, the ground station and every
// UAV's agent wired together by direct calls, stepping exactly as docs/model.md §5
// orders it. The DDS processes wire the same three classes over topics.
// After the first reset, step() allocates nothing.
#include <cstdint>
#include <vector>

#include "agents/agent.hpp"
#include "agents/compact_input.hpp"
#include "core/scenario.hpp"
#include "ground_station/ground_station.hpp"
#include "sim/delay_line.hpp"
#include "sim/simulator.hpp"

namespace swarm::sim {

struct EnvOptions {
  bool build_observations = true;  // off for rollouts that never look (benchmarks)
};

class Env {
 public:
  explicit Env(core::Scenario scenario, EnvOptions options = {});

  // Draws a new world from `seed` and starts an episode (no sensing at reset).
  void reset(std::uint64_t seed);
  // Starts an episode on a given world; `seed` seeds the sensors.
  void reset(std::uint64_t seed, const World& world);

  // Advances one step; actions[k] in 0..4 for every UAV k.
  // Throws std::invalid_argument on a bad action, std::logic_error when done.
  const StepResult& step(const std::vector<int>& actions);

  // Records UAV k has sent that the channel has not delivered yet.
  std::size_t in_flight(int uav) const { return in_flight_[uav].size(); }

  // UAV k's observation; its data is null when observations are not built.
  agents::ObservationView observation(int uav) const {
    return options_.build_observations ? agents_[uav].observation().view()
                                       : agents::ObservationView{nullptr, &layout_};
  }
  const agents::ObservationLayout& observation_layout() const { return layout_; }

  const core::Scenario& scenario() const { return scenario_; }
  const World& world() const { return sim_.world(); }
  const Simulator& simulator() const { return sim_; }
  // The ground station's map, which claims are judged on.
  const evidence::BeliefMap& belief() const { return ground_.map(); }
  // Each UAV's reliability weight this step (reliability.discount; all 1 without).
  const std::vector<double>& reliability() const { return ground_.reliability(); }
  // The map the UAVs are sent: belief() itself, or MARL-DSC's Bayesian map.
  const evidence::BeliefMap& observed_belief() const { return ground_.observed(); }
  // The belief UAV k holds now (docs/model.md §6).
  const evidence::BeliefMap& held_belief(int uav) const { return agents_[uav].held(ground_.observed()); }
  const agents::OnboardState& onboard(int uav) const { return agents_[uav].state(); }
  core::Cell position(int uav) const { return sim_.position(uav); }
  bool linked(int uav) const { return sim_.linked(uav); }
  int uav_count() const { return scenario_.uav_count; }
  int time() const { return sim_.time(); }
  // How many episodes have begun (resets so far): what caches of an episode key on.
  long long episodes_begun() const { return episodes_begun_; }
  bool done() const { return sim_.done(); }
  const StepResult& last_step() const { return sim_.last_step(); }
  const EpisodeMetrics& metrics() const;

  // Digest of the trajectory so far (positions, verified targets, rewards)
  // combined with the current belief map.
  std::uint64_t digest() const;

 private:
  void start_episode();
  void observe();

  core::Scenario scenario_;
  EnvOptions options_;
  agents::ObservationLayout layout_;
  Simulator sim_;
  gs::GroundStation ground_;
  std::vector<agents::Agent> agents_;
  std::vector<DelayLine> in_flight_;  // per UAV: uplinks the channel delays
  long long records_delayed_ = 0, delay_steps_ = 0;
  long long episodes_begun_ = 0;
  std::vector<float> global_planes_;  // the global map as observation planes
  mutable EpisodeMetrics metrics_;
};

// Every UAV's compact network input, [K, layout.floats()] (agents/compact_input.hpp):
// the pooled maps the UAVs share (the blockage; the global belief, for those
// holding it) computed once. Throws std::invalid_argument without observations.
void write_compact_inputs(const Env& env, const agents::CompactLayout& layout, float* out,
                          const float* pooled_blockage = nullptr);

// The same for one environment step after step, the pooled blockage (fixed
// for an episode) computed once an episode.
class CompactInputs {
 public:
  explicit CompactInputs(const agents::CompactLayout& layout) : layout_(layout) {}
  void write(const Env& env, float* out);
  const agents::CompactLayout& layout() const { return layout_; }

 private:
  agents::CompactLayout layout_;
  std::vector<float> pooled_blockage_;
  const Env* env_ = nullptr;
  long long episode_ = -1;  // of env_, whose blockage pooled_blockage_ holds
};

// Trajectory digest ⊕ map digest: what `swarm episode` and `swarm run` print.
std::uint64_t episode_digest(const core::Digest& trajectory, const evidence::BeliefMap& map);

}  // namespace swarm::sim
