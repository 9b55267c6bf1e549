#pragma once
// Evidence records and the rules the ground station applies to them.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "evidence/ageing.hpp"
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
// `now` (docs/model.md §4): discounted by ψ = exp(−η (now − t_obs)) (aoi.rule
// exponential), or its weights aged by the law of motion at its age (aoi.rule
// motion), or left whole without AoI weighting.
struct SyncRule {
  double rate = 0.05;
  bool aoi_weighting = true;
  bool motion = false;
  AgeingLaw law;
  // ψ by age, 0 .. horizon, for aoi.rule exponential: the same exp() as
  // freshness_weight, taken once. With a delaying channel every record is
  // fused late, and an exp() each was a third of a step.
  std::vector<double> by_age;

  static SyncRule of(const core::Scenario& s) {
    SyncRule rule{s.aoi_rate, s.features.aoi_weighting, s.aoi_rule == core::FreshnessRule::kMotion,
                  AgeingLaw::of(turnover(s)), {}};
    if (rule.aoi_weighting && !rule.motion)
      for (int age = 0; age <= s.horizon; ++age) rule.by_age.push_back(freshness_weight(s.aoi_rate, age));
    return rule;
  }
  Mass weighted(const EvidenceRecord& record, int now) const noexcept {
    const int age = now - record.t_obs;
    // Without weighting the record is discounted by 1, which recomputes its
    // m_U as 1 − m_T − m_N: kept, so that every digest from before aoi.rule stays.
    if (!aoi_weighting) return discount(record.evidence, 1.0);
    if (motion) return mass_of(law.aged(weights_of(record.evidence), age));
    const double psi = age >= 0 && static_cast<std::size_t>(age) < by_age.size() ? by_age[static_cast<std::size_t>(age)]
                                                                                : freshness_weight(rate, age);
    return discount(record.evidence, psi);
  }
};

// When the ground station claims a cell (docs/model.md §3, verification).
struct ClaimRule {
  double belief = 0.8;        // τ_T
  double undetermined = 0.1;  // τ_U
  bool qualifies(const Mass& m) const noexcept { return m.t >= belief && m.u <= undetermined; }
};

}  // namespace swarm::evidence
