#include "policies/coverage_greedy_policy.hpp"

#include <stdexcept>

#include "core/grid.hpp"
#include "policies/baseline_moves.hpp"

namespace swarm::policies {

CoverageGreedyPolicy::CoverageGreedyPolicy(int sensor_radius) : radius_(sensor_radius) {}

int CoverageGreedyPolicy::act(const agents::ObservationView& observation) {
  const Whereabouts at = whereabouts(observation, "coverage-greedy");
  const auto& layout = *observation.layout;
  if (layout.belief < 0 || layout.belief_channels != 3)
    throw std::invalid_argument("policy 'coverage-greedy' needs the belief channels m_T, m_N, m_U in the observation");
  if (at.blocked) return way_out_of_blockage(observation, at.here, rng_);
  const core::Grid grid(layout.size);
  const float* undetermined = observation.channel(layout.belief + 2);
  const MoveScores moves = score_moves(grid, at.here, core::kStay, [&](core::Cell next) {
    double undetermined_mass = 0.0;
    core::for_each_in_ball(grid, next, radius_, [&](int cell, int) { undetermined_mass += undetermined[cell]; });
    return undetermined_mass;
  });
  return pick_best(moves, true, rng_);
}

}  // namespace swarm::policies
