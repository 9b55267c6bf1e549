#include "evidence/reliability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarm::evidence {

ReliabilityEstimator::ReliabilityEstimator(int sources, const core::ReliabilityConfig& config)
    : config_(config),
      conflict_sum_(static_cast<std::size_t>(sources)),
      records_(static_cast<std::size_t>(sources)),
      conflict_(static_cast<std::size_t>(sources)),
      weight_(static_cast<std::size_t>(sources)) {
  scratch_.reserve(static_cast<std::size_t>(sources));
  reset();
}

void ReliabilityEstimator::reset() {
  std::fill(conflict_sum_.begin(), conflict_sum_.end(), 0.0);
  std::fill(records_.begin(), records_.end(), 0.0);
  std::fill(conflict_.begin(), conflict_.end(), std::numeric_limits<double>::quiet_NaN());
  std::fill(weight_.begin(), weight_.end(), 1.0);
}

void ReliabilityEstimator::begin_step() {
  scratch_.clear();
  for (std::size_t k = 0; k < records_.size(); ++k) {
    conflict_sum_[k] *= config_.memory;
    records_[k] *= config_.memory;
    const bool estimated = records_[k] >= config_.min_records;
    conflict_[k] = estimated ? conflict_sum_[k] / records_[k] : std::numeric_limits<double>::quiet_NaN();
    if (estimated) scratch_.push_back(conflict_[k]);
  }
  std::fill(weight_.begin(), weight_.end(), 1.0);
  if (scratch_.empty()) return;
  std::sort(scratch_.begin(), scratch_.end());
  const std::size_t n = scratch_.size();
  const double reference = n % 2 == 1 ? scratch_[n / 2] : 0.5 * (scratch_[n / 2 - 1] + scratch_[n / 2]);
  for (std::size_t k = 0; k < records_.size(); ++k)
    if (!std::isnan(conflict_[k]))
      weight_[k] = std::min(1.0, (reference + config_.floor) / (conflict_[k] + config_.floor));
}

}  // namespace swarm::evidence
