#include "sim/sensor.hpp"

namespace swarm::sim {

Sensor::Sensor(const core::SensorConfig& config) : config_(config), coverage_(core::manhattan_ball(config.radius)) {
  for (int d = 0; d <= config.radius; ++d) {
    const double p_h = config.hit_rate(d), p_f = config.false_rate(d);
    hit_threshold_.push_back(core::Rng::bernoulli_threshold(p_h));
    false_threshold_.push_back(core::Rng::bernoulli_threshold(p_f));
    // z = 1 supports T by the likelihood ratio; z = 0 supports N (docs/model.md §2).
    on_hit_.push_back({1.0 - p_f / p_h, 0.0, p_f / p_h});
    const double miss_ratio = (1.0 - p_h) / (1.0 - p_f);
    on_miss_.push_back({0.0, 1.0 - miss_ratio, miss_ratio});
  }
}

Sensor::Thresholds Sensor::faulty(const core::SensorFault& fault) const {
  Thresholds t;
  for (int d = 0; d <= config_.radius; ++d) {
    switch (fault.kind) {
      case core::FaultKind::kFalseAlarm:
        t.hit.push_back(hit_threshold_[d]);
        t.false_alarm.push_back(core::Rng::bernoulli_threshold(fault.rate * config_.range_factor(d)));
        break;
      case core::FaultKind::kDead:
        t.hit.push_back(0);
        t.false_alarm.push_back(0);
        break;
      case core::FaultKind::kStuck:
        t.hit.push_back(std::uint64_t{1} << 53);
        t.false_alarm.push_back(std::uint64_t{1} << 53);
        break;
    }
  }
  return t;
}

}  // namespace swarm::sim
