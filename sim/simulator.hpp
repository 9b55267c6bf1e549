#pragma once
// The simulator's logic (docs/model.md §1, §2, §5): ground truth, the clock, UAV
// kinematics, the link rule, sensor draws, the judging of claims, the reward.
// The in-process Env and the swarm-sim process both drive this class.
#include <cstdint>
#include <limits>
#include <vector>

#include "core/digest.hpp"
#include "core/rng.hpp"
#include "core/scenario.hpp"
#include "evidence/evidence.hpp"
#include "sim/channel.hpp"
#include "sim/sensor.hpp"
#include "sim/target_motion.hpp"
#include "sim/world.hpp"

namespace swarm::sim {

// One claim of the ground station, as the simulator judged it: the step it
// was made, the cell, the observation step it speaks for (claims.judge
// observed judges it against the targets' positions then) and the target it
// verified (-1: a false claim).
struct ClaimEvent {
  int t = 0;
  int cell = 0;
  int observed = 0;
  int target = -1;
  bool verified() const { return target >= 0; }
  friend bool operator==(const ClaimEvent& a, const ClaimEvent& b) {
    return a.t == b.t && a.cell == b.cell && a.observed == b.observed && a.target == b.target;
  }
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

double team_reward(const core::Scenario& scenario, int verified, double evidence_gain, double staleness,
                   int false_claims = 0);

// Episode metrics of docs/model.md §5.
struct EpisodeMetrics {
  double episode_return = 0.0;
  bool success = false;
  int verified = 0;
  int length = 0;
  int false_claims = 0;
  int first_false_claim = 0;      // the step of the episode's first false claim; 0: none
  bool false_claims_exceeded = false;  // ended, failed, by targets.max_false_claims
  long long blocked_steps = 0;  // UAV-steps spent on blocked cells
  long long outage_steps = 0;   // UAV-steps on accessible cells without a link (range, burst loss)
  int peak_freshness = 0;       // peak Δ over UAVs and steps
  double mean_freshness = 0.0;  // mean Δ over UAVs and steps
  long long records_buffered = 0;
  long long records_synced = 0;
  long long records_dropped = 0;
  long long records_delayed = 0;  // records that arrived at least a step after their uplink was sent
  long long delay_steps = 0;      // Σ over those records of the steps they took
  long long conflicts = 0;  // total-conflict events on the global map
};

// True claims over all claims of an episode (docs/model.md §5); NaN when it
// made none, so that averages leave it out.
inline double claim_precision(const EpisodeMetrics& m) {
  const int claims = m.verified + m.false_claims;
  return claims > 0 ? static_cast<double>(m.verified) / claims : std::numeric_limits<double>::quiet_NaN();
}

// The step of an episode's first false claim; NaN when it made none, so that
// averages leave it out.
inline double first_false_claim_step(const EpisodeMetrics& m) {
  return m.first_false_claim > 0 ? static_cast<double>(m.first_false_claim) : std::numeric_limits<double>::quiet_NaN();
}

// One UAV's readings of a step, in storage sized once for a whole coverage
// zone so that sensing writes through a plain pointer.
struct Readings {
  std::vector<evidence::EvidenceRecord> storage;
  std::size_t count = 0;
  const evidence::EvidenceRecord* begin() const { return storage.data(); }
  const evidence::EvidenceRecord* end() const { return storage.data() + count; }
  std::size_t size() const { return count; }
};

class Simulator {
 public:
  explicit Simulator(const core::Scenario& scenario);

  void reset(std::uint64_t seed);                      // draws the world from the seed
  void reset(std::uint64_t seed, const World& world);  // a given world; the seed seeds the sensors

  // §5.1–2: t ← t + 1, the targets move (reacting to the UAVs' cells at t − 1),
  // the UAVs move, links. Throws std::invalid_argument on a bad
  // action, std::logic_error when the episode is over.
  void begin_step(const std::vector<int>& actions);
  // §5.3: UAV k's readings of this step, ascending flat index.
  const Readings& sense(int uav);
  // Whether UAV k's sensor is faulty at this step (sensor.faults).
  bool faulty(int uav) const { return t_ >= fault_from_[uav]; }
  // §5.5: the ground station claimed `cell`, speaking for its evidence of
  // step `observed`: verifies the active target there (now, or with
  // claims.judge observed where one was at step `observed`), or counts a
  // false claim. Returns the claim as judged.
  const ClaimEvent& judge(int cell, int observed);
  // The active target that was on `cell` at step `step` (≤ now), -1 if none.
  int active_target_at(int cell, int step);
  // This episode's claims, in the order judged.
  const std::vector<ClaimEvent>& claims() const { return claims_; }
  // §5.7–8: reward, done, metrics.
  const StepResult& finish_step(double evidence_gain);

  const core::Scenario& scenario() const { return scenario_; }
  const World& world() const { return world_; }
  const Sensor& sensor() const { return sensor_; }
  int uav_count() const { return scenario_.uav_count; }
  int time() const { return t_; }
  bool done() const { return done_; }
  core::Cell position(int uav) const { return positions_[uav]; }
  const std::vector<core::Cell>& positions() const { return positions_; }
  bool linked(int uav) const { return linked_[uav] != 0; }
  // The step at which UAV k's uplink of this step arrives (linked UAVs only):
  // this step itself unless the channel delays it.
  int uplink_arrival(int uav) const { return arrival_[uav]; }
  const Channel& channel() const { return channel_; }
  int freshness(int uav) const { return freshness_[uav]; }  // Δ_k after the step
  // Positions of the UAVs with a link this step, in UAV order.
  const std::vector<core::Cell>& linked_positions() const { return linked_positions_; }
  const StepResult& last_step() const { return result_; }
  // Metrics the simulator knows; buffer and map counters come from elsewhere.
  const EpisodeMetrics& metrics() const { return metrics_; }
  const core::Digest& trajectory() const { return trajectory_; }
  // Ground truth of the targets' tracks, moving targets only (both empty when
  // targets.motion is static): their cells at reset, then every move in order.
  const std::vector<int>& target_starts() const { return target_starts_; }
  const std::vector<TargetMove>& target_moves() const { return target_moves_; }

 private:
  void check_actions(const std::vector<int>& actions) const;
  void start_episode(std::uint64_t seed);
  void move_targets();

  core::Scenario scenario_;
  Sensor sensor_;
  World world_;
  std::vector<core::Cell> positions_;
  std::vector<core::Cell> linked_positions_;
  std::vector<std::uint8_t> linked_;
  std::vector<int> arrival_;  // per UAV: when its uplink of this step arrives
  Channel channel_;
  std::vector<int> freshness_;  // Δ_k, for the reward and the metrics
  std::vector<core::Rng> sensor_rngs_;
  // sensor.faults: per UAV, the step its fault starts (none: past the horizon) and its thresholds.
  std::vector<int> fault_from_;
  std::vector<Sensor::Thresholds> fault_thresholds_;
  std::vector<Readings> readings_;
  TargetMover mover_;
  std::vector<int> target_starts_;
  std::vector<TargetMove> target_moves_;
  std::vector<int> cells_then_;  // every target's cell at step cells_then_step_ (moving targets' claims)
  int cells_then_step_ = -1;
  int cells_then_t_ = -1;        // the step at which cells_then_ was rebuilt
  std::vector<ClaimEvent> claims_;
  int t_ = 0;
  bool done_ = true;
  long long freshness_sum_ = 0;
  StepResult result_;
  EpisodeMetrics metrics_;
  core::Digest trajectory_;
};

}  // namespace swarm::sim
