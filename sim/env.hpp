#pragma once
// The in-process environment: world, sensing, link rule, ground-station fusion
// and every UAV's on-board state in one object, stepping exactly as MODEL.md §5
// orders it. After the first reset, step() allocates nothing.
#include <cstdint>
#include <vector>

#include "agents/observation.hpp"
#include "agents/onboard.hpp"
#include "core/digest.hpp"
#include "core/scenario.hpp"
#include "ground_station/belief_map.hpp"
#include "ground_station/evidence.hpp"
#include "sim/sensor.hpp"
#include "sim/world.hpp"

namespace swarm::sim {

struct EnvOptions {
  bool build_observations = true;  // off for rollouts that never look (benchmarks)
};

// What one step produced. The reward is w_v·verified + w_g·evidence_gain
// − w_f·staleness − c_s, with the terms the features switch off left out.
struct StepResult {
  double reward = 0.0;
  int verified = 0;            // n_t
  double evidence_gain = 0.0;  // G_t
  double staleness = 0.0;      // Σ_k min(Δ_k/Δmax, 1)
  int false_claims = 0;
  bool done = false;
  bool success = false;
};

// Episode metrics of MODEL.md §5.
struct EpisodeMetrics {
  double episode_return = 0.0;
  bool success = false;
  int verified = 0;
  int length = 0;
  int false_claims = 0;
  long long blocked_steps = 0;  // UAV-steps spent on blocked cells
  int peak_freshness = 0;       // peak Δ over UAVs and steps
  double mean_freshness = 0.0;  // mean Δ over UAVs and steps
  long long records_buffered = 0;
  long long records_synced = 0;
  long long records_dropped = 0;
  long long conflicts = 0;  // total-conflict events on the global map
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

  // UAV k's observation; its data is null when observations are not built.
  agents::ObservationView observation(int uav) const {
    return observations_.empty() ? agents::ObservationView{nullptr, &layout_} : observations_[uav].view();
  }
  const agents::ObservationLayout& observation_layout() const { return layout_; }

  const core::Scenario& scenario() const { return scenario_; }
  const World& world() const { return world_; }
  const gs::BeliefMap& belief() const { return global_; }
  // The belief UAV k holds now (MODEL.md §6).
  const gs::BeliefMap& held_belief(int uav) const;
  const agents::OnboardState& onboard(int uav) const { return onboard_[uav]; }
  core::Cell position(int uav) const { return positions_[uav]; }
  bool linked(int uav) const { return linked_[uav] != 0; }
  int uav_count() const { return scenario_.uav_count; }
  int time() const { return t_; }
  bool done() const { return done_; }
  const StepResult& last_step() const { return result_; }
  const EpisodeMetrics& metrics() const { return metrics_; }

  // Digest of the trajectory so far (positions, verified targets, rewards)
  // combined with the current belief map.
  std::uint64_t digest() const;

 private:
  void start_episode(std::uint64_t seed);
  void check_actions(const std::vector<int>& actions) const;
  void move_and_link(const std::vector<int>& actions);
  void sense();
  void fuse();
  void fuse_into_global(int cell, const gs::Mass& evidence);
  void verify();
  void decay();
  void finish_step();
  void build_observations();

  core::Scenario scenario_;
  EnvOptions options_;
  Sensor sensor_;
  gs::SyncRule sync_;
  gs::ClaimRule claim_;
  agents::ObservationLayout layout_;

  World world_;
  gs::BeliefMap global_;
  std::vector<agents::OnboardState> onboard_;
  std::vector<agents::Observation> observations_;
  std::vector<core::Cell> positions_;
  std::vector<std::uint8_t> linked_;
  std::vector<core::Rng> sensor_rngs_;
  // One UAV's readings of this step, in storage sized once for a whole
  // coverage zone so that sensing writes through a plain pointer.
  struct Readings {
    std::vector<gs::EvidenceRecord> storage;
    std::size_t count = 0;
    const gs::EvidenceRecord* begin() const { return storage.data(); }
    const gs::EvidenceRecord* end() const { return storage.data() + count; }
    std::size_t size() const { return count; }
  };
  std::vector<Readings> fresh_;
  std::vector<std::uint64_t> judged_in_;  // per cell: the judging round that last saw it
  std::uint64_t judging_round_ = 0;
  std::vector<float> global_planes_;      // the global map as observation planes
  gs::GainLedger gain_ledger_;

  int t_ = 0;
  bool done_ = true;
  long long freshness_sum_ = 0;
  StepResult result_;
  EpisodeMetrics metrics_;
  core::Digest trajectory_;
};

}  // namespace swarm::sim
