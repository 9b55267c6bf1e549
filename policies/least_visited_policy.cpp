#include "policies/least_visited_policy.hpp"

#include "core/grid.hpp"
#include "policies/baseline_moves.hpp"

namespace swarm::policies {

LeastVisitedPolicy::LeastVisitedPolicy(int sensor_radius) : radius_(sensor_radius) {}

void LeastVisitedPolicy::reset(std::uint64_t seed) {
  rng_.reseed(seed);
  visits_.clear();  // sized by the first observation of the episode
}

int LeastVisitedPolicy::act(const agents::ObservationView& observation) {
  const Whereabouts at = whereabouts(observation, "least-visited");
  const core::Grid grid(observation.layout->size);
  if (visits_.size() != static_cast<std::size_t>(grid.cells())) visits_.assign(static_cast<std::size_t>(grid.cells()), 0);
  core::for_each_in_ball(grid, at.here, radius_, [&](int cell, int) { ++visits_[static_cast<std::size_t>(cell)]; });
  if (at.blocked) return way_out_of_blockage(observation, at.here, rng_);
  const MoveScores moves = score_moves(grid, at.here, core::kStay, [&](core::Cell next) {
    return static_cast<double>(visits_[static_cast<std::size_t>(grid.flat(next))]);
  });
  return pick_best(moves, false, rng_);
}

}  // namespace swarm::policies
