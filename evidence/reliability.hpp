#pragma once
// Shafer's discounting by source reliability, with each source's reliability
// estimated online from how much its readings conflict with the map
// (docs/model.md §3, "Reliability"; reliability.*). The ground station keeps
// one per run and feeds it every record it fuses, before fusing it.
//
// For UAV k, over the records whose cell the map already commits to
// (m_T + m_N ≥ reliability.commitment), the conflict of its reading e with the
// map m is κ = m_T·e_N + m_N·e_T (Dempster's k). Its sums S_k = Σκ and W_k =
// Σ1 are multiplied by γ (reliability.memory) at every step, so the estimate
// C_k = S_k / W_k follows a fault that starts late. At the start of a step
// the weights for the step are fixed: w_k = 1 while W_k < min_records (start
// up); otherwise, with C_ref the median of C_j over the UAVs past start-up,
// w_k = min(1, (C_ref + ε) / (C_k + ε)), ε = reliability.floor. A UAV whose
// readings conflict as the swarm's typically do keeps w = 1; one that
// conflicts ten times as often is discounted to about a tenth.
#include <vector>

#include "core/scenario.hpp"
#include "evidence/mass.hpp"

namespace swarm::evidence {

class ReliabilityEstimator {
 public:
  ReliabilityEstimator(int sources, const core::ReliabilityConfig& config);

  void reset();  // a new episode: no evidence about anyone, every weight 1
  // The start of a step: forgets by γ, then fixes every weight for the step.
  void begin_step();
  // A record of `source` with evidence e about a cell the map holds as m,
  // before it is fused.
  void observe(int source, const Mass& map, const Mass& e) noexcept {
    if (map.t + map.n < config_.commitment) return;
    conflict_sum_[source] += map.t * e.n + map.n * e.t;
    records_[source] += 1.0;
  }

  double weight(int source) const noexcept { return weight_[source]; }
  const std::vector<double>& weights() const noexcept { return weight_; }
  // C_k as the step's weights were fixed, and the records it rests on.
  double conflict(int source) const noexcept { return conflict_[source]; }
  double records(int source) const noexcept { return records_[source]; }

 private:
  core::ReliabilityConfig config_;
  std::vector<double> conflict_sum_, records_;  // S_k, W_k
  std::vector<double> conflict_, weight_;       // C_k (NaN before start-up ends), w_k
  std::vector<double> scratch_;
};

}  // namespace swarm::evidence
