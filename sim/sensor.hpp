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

  // Reads as a faulty sensor would (sensor.faults): `fault` holds its hit and
  // false-alarm thresholds by distance; the draw is the same one.
  struct Thresholds {
    std::vector<std::uint64_t> hit, false_alarm;
  };
  static bool read(core::Rng& rng, int distance, bool target, const Thresholds& fault) {
    return rng.bernoulli_below(target ? fault.hit[distance] : fault.false_alarm[distance]);
  }
  // A fault's thresholds: false_alarm raises the false-alarm rate to
  // rate·f(d) (hits as nominal); dead never reads a hit; stuck always does.
  Thresholds faulty(const core::SensorFault& fault) const;

  // The consonant mass of reading z at `distance`.
  const evidence::Mass& evidence(int distance, bool reading) const {
    return reading ? on_hit_[distance] : on_miss_[distance];
  }

 private:
  core::SensorConfig config_;
  std::vector<core::BallOffset> coverage_;
  std::vector<std::uint64_t> hit_threshold_, false_threshold_;  // see Rng::bernoulli_threshold
  std::vector<evidence::Mass> on_hit_, on_miss_;
};

}  // namespace swarm::sim
