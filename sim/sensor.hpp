#pragma once
// The range-dependent binary sensor and its likelihood-based evidence (docs/model.md §2).
#include <cstdint>
#include <vector>

#include "core/grid.hpp"
#include "core/rng.hpp"
#include "core/scenario.hpp"
#include "evidence/mass.hpp"

namespace swarm::sim {

class Sensor {
 public:
  explicit Sensor(const core::SensorConfig& config);

  // The coverage zone's offsets, in ascending flat-index order for any centre.
  const std::vector<core::BallOffset>& coverage() const { return coverage_; }

  // Draws a reading z for a cell at `distance`; `target` is whether the cell
  // holds an active target.
  bool read(core::Rng& rng, int distance, bool target) const {
    return rng.bernoulli_below(target ? hit_threshold_[distance] : false_threshold_[distance]);
  }

  // The consonant mass of reading z at `distance`.
  const evidence::Mass& evidence(int distance, bool reading) const {
    return reading ? on_hit_[distance] : on_miss_[distance];
  }

 private:
  std::vector<core::BallOffset> coverage_;
  std::vector<std::uint64_t> hit_threshold_, false_threshold_;  // see Rng::bernoulli_threshold
  std::vector<evidence::Mass> on_hit_, on_miss_;
};

}  // namespace swarm::sim
