#pragma once
// Evidence records and the rules the ground station applies to them.
#include <cstdint>

#include "evidence/mass.hpp"

namespace swarm::evidence {

// One local evidence mass for one cell, observed at step t_obs. Over DDS a
// record also carries its UAV's sequence number, for exactly-once fusion.
struct EvidenceRecord {
  std::int32_t cell = 0;
  std::int32_t t_obs = 0;
  Mass evidence;
  std::uint64_t seq = 0;
};

// How a record observed at t_obs is weighted when it reaches the map at step
// `now` (docs/model.md §4): ψ = exp(−η (now − t_obs)), or 1 without AoI weighting.
struct SyncRule {
  double rate = 0.05;
  bool aoi_weighting = true;
  double weight(int now, int t_obs) const noexcept {
    return aoi_weighting ? freshness_weight(rate, now - t_obs) : 1.0;
  }
  Mass weighted(const EvidenceRecord& record, int now) const noexcept {
    return discount(record.evidence, weight(now, record.t_obs));
  }
};

// When the ground station claims a cell (docs/model.md §3, verification).
struct ClaimRule {
  double belief = 0.8;        // τ_T
  double undetermined = 0.1;  // τ_U
  bool qualifies(const Mass& m) const noexcept { return m.t >= belief && m.u <= undetermined; }
};

}  // namespace swarm::evidence
