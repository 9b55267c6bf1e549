#pragma once
// The channel of each UAV's link to the ground station (docs/model.md §4, "The
// channel"; scenario keys link.*). It decides, once a step and for both
// directions at once, whether a UAV's exchange with the station gets through:
// the blockage map as before, then the range (log-distance path loss, with or
// without Rayleigh fading), then a Gilbert–Elliott burst process. It also
// draws when an uplink sent now arrives (latency and jitter, first in first
// out). Each link draws from its own stream, so the channel never shifts
// another entity's numbers, and the in-process Env and swarm-sim, both through
// the Simulator, see the same links.
#include <cstdint>
#include <vector>

#include "core/grid.hpp"
#include "core/rng.hpp"
#include "core/scenario.hpp"

namespace swarm::sim {

// The Gilbert–Elliott process of one link: a two-state Markov chain (good,
// bad) stepped once a step, and a loss probability in each state.
struct BurstProcess {
  double enter = 0.0, leave = 1.0;  // P(good → bad), P(bad → good) a step
  double loss_good = 0.0, loss_bad = 1.0;

  // The long-run share of steps in the bad state, enter / (enter + leave).
  double stationary_bad() const { return enter / (enter + leave); }
  // The long-run loss rate: π_good·loss_good + π_bad·loss_bad.
  double stationary_loss() const {
    const double bad = stationary_bad();
    return (1.0 - bad) * loss_good + bad * loss_bad;
  }
  // The mean number of steps a stay in the bad state lasts, 1 / leave.
  double mean_bad_run() const { return 1.0 / leave; }
};

// The range models' curve: the probability that an exchange over `distance`
// cells gets through. Log-distance path loss puts the mean received power at
// P(d) = P(R) − 10·n·log10(d/R) dB, R the distance where it meets the
// receiver's threshold: threshold → 1 for d ≤ R, else 0; rayleigh (the
// received power exponential about its mean) → exp(−(d/R)^n).
double delivery_probability(const core::LinkConfig& link, double distance);

class Channel {
 public:
  explicit Channel(const core::Scenario& scenario);

  // A new episode: each link's stream from the seed, its burst state drawn
  // from the stationary distribution, nothing in flight.
  void reset(std::uint64_t seed);

  // §5.2: whether UAV `uav`, on `cell` at step t, has its link this step
  // (`accessible`: the cell is not blocked). Steps the link's burst process
  // whatever the cell; call once a step for every UAV, in UAV order.
  bool link(int uav, core::Cell cell, bool accessible);

  // The step at which an uplink UAV `uav` sends at step t arrives: t plus the
  // latency and a jitter draw, and never before the link's previous uplink
  // (a link delivers in order). Call once for each linked step.
  int arrival(int uav, int t);

  // The station's position (cells) and a UAV cell's distance to it.
  double station_x() const { return station_x_; }
  double station_y() const { return station_y_; }
  double distance(core::Cell cell) const;
  bool in_bad_state(int uav) const { return links_[static_cast<std::size_t>(uav)].bad; }

 private:
  struct Link {
    core::Rng rng;
    bool bad = false;
    int last_arrival = 0;
  };

  core::LinkConfig config_;
  BurstProcess burst_;
  double station_x_, station_y_;
  int grid_size_;
  // Per cell, for the range models: the Bernoulli threshold of its delivery
  // probability (Rng::bernoulli_threshold), so that a step draws without pow()
  // or exp() and exactly as bernoulli(p) would.
  std::vector<std::uint64_t> delivery_threshold_;
  std::vector<Link> links_;
};

}  // namespace swarm::sim
