#include "sim/channel.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::sim {

double delivery_probability(const core::LinkConfig& link, double distance) {
  switch (link.range) {
    case core::RangeModel::kThreshold: return distance <= link.range_radius ? 1.0 : 0.0;
    case core::RangeModel::kRayleigh: return std::exp(-std::pow(distance / link.range_radius, link.range_exponent));
    case core::RangeModel::kNone: break;
  }
  return 1.0;
}

Channel::Channel(const core::Scenario& scenario)
    : config_(scenario.link),
      burst_{scenario.link.burst_enter, scenario.link.burst_leave, scenario.link.loss_good, scenario.link.loss_bad},
      station_x_(scenario.link.station_x_on(scenario.grid_size)),
      station_y_(scenario.link.station_y_on(scenario.grid_size)),
      grid_size_(scenario.grid_size),
      links_(static_cast<std::size_t>(scenario.uav_count)) {
  if (config_.range == core::RangeModel::kNone) return;
  delivery_threshold_.resize(static_cast<std::size_t>(grid_size_) * static_cast<std::size_t>(grid_size_));
  for (int y = 0; y < grid_size_; ++y)
    for (int x = 0; x < grid_size_; ++x)
      delivery_threshold_[static_cast<std::size_t>(y) * grid_size_ + x] =
          core::Rng::bernoulli_threshold(delivery_probability(config_, distance({x, y})));
}

void Channel::reset(std::uint64_t seed) {
  for (std::size_t k = 0; k < links_.size(); ++k) {
    Link& link = links_[k];
    link.rng.reseed(core::derive_seed(seed, core::Stream::kChannel, k));
    link.bad = config_.bursty() && link.rng.bernoulli(burst_.stationary_bad());
    link.last_arrival = 0;
  }
}

double Channel::distance(core::Cell cell) const { return std::hypot(cell.x - station_x_, cell.y - station_y_); }

// The draws of a step, in this order on the link's stream: the burst state's
// transition, the loss in the new state, the fading (rayleigh). Each is drawn
// only when its model is on, whatever the cell, so a link's numbers do not
// depend on where its UAV flies.
bool Channel::link(int uav, core::Cell cell, bool accessible) {
  Link& link = links_[static_cast<std::size_t>(uav)];
  bool through = accessible;
  if (config_.bursty()) {
    link.bad = link.rng.bernoulli(link.bad ? 1.0 - burst_.leave : burst_.enter);
    through = !link.rng.bernoulli(link.bad ? burst_.loss_bad : burst_.loss_good) && through;
  }
  if (config_.range == core::RangeModel::kNone) return through;
  const std::uint64_t threshold = delivery_threshold_[static_cast<std::size_t>(cell.y) * grid_size_ + cell.x];
  if (config_.range == core::RangeModel::kThreshold) return through && threshold != 0;  // p is 0 or 1: no draw
  return link.rng.bernoulli_below(threshold) && through;
}

int Channel::arrival(int uav, int t) {
  Link& link = links_[static_cast<std::size_t>(uav)];
  int delay = config_.latency;
  if (config_.jitter > 0) delay += static_cast<int>(link.rng.below(static_cast<std::uint64_t>(config_.jitter) + 1));
  link.last_arrival = std::max(t + delay, link.last_arrival);
  return link.last_arrival;
}

}  // namespace swarm::sim
