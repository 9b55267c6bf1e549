#include "policies/baseline_moves.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace swarm::policies {

namespace {
// Scores this close count as a tie: sums of the same float masses taken in
// different orders may differ in the last bits.
constexpr double kTieTolerance = 1e-9;
constexpr double kUnreachable = std::numeric_limits<double>::infinity();

// Distance from `from` to the nearest accessible cell, by growing Manhattan rings.
double distance_out(const core::Grid& grid, const float* blocked, core::Cell from) {
  for (int d = 0; d <= 2 * grid.size(); ++d)
    for (int dy = -d; dy <= d; ++dy) {
      const int reach = d - std::abs(dy);
      for (int dx : {-reach, reach}) {
        const core::Cell c{from.x + dx, from.y + dy};
        if (grid.contains(c) && blocked[grid.flat(c)] == 0.0f) return static_cast<double>(d);
        if (reach == 0) break;
      }
    }
  return kUnreachable;
}
}  // namespace

Whereabouts whereabouts(const agents::ObservationView& observation, const char* policy) {
  if (!observation.data)
    throw std::invalid_argument(std::string("policy '") + policy + "' needs observations, but none are built");
  const auto& layout = *observation.layout;
  const int own = observation.own_cell();
  if (own >= static_cast<int>(layout.plane()))
    throw std::invalid_argument(std::string("policy '") + policy + "': the observation has no own-cell one-hot");
  return {core::Grid(layout.size).cell(own), observation.channel(layout.blockage)[own] != 0.0f};
}

int pick_best(const MoveScores& moves, bool maximise, core::Rng& rng) {
  double best = maximise ? -kUnreachable : kUnreachable;
  for (int a = 0; a < core::kActionCount; ++a)
    if (moves.allowed[a] && (maximise ? moves.score[a] > best : moves.score[a] < best)) best = moves.score[a];
  int ties[core::kActionCount];
  int count = 0;
  for (int a = 0; a < core::kActionCount; ++a)
    if (moves.allowed[a] && std::abs(moves.score[a] - best) <= kTieTolerance) ties[count++] = a;
  return ties[count == 1 ? 0 : rng.below(static_cast<std::uint64_t>(count))];
}

int way_out_of_blockage(const agents::ObservationView& observation, core::Cell here, core::Rng& rng) {
  const auto& layout = *observation.layout;
  const core::Grid grid(layout.size);
  const float* blocked = observation.channel(layout.blockage);
  // Staying never leads out.
  const MoveScores moves = score_moves(grid, here, core::kNorth, [&](core::Cell next) { return distance_out(grid, blocked, next); });
  bool any = false;
  for (int action = core::kNorth; action < core::kActionCount; ++action)
    any = any || (moves.allowed[action] && moves.score[action] < kUnreachable);
  if (!any) return core::kStay;  // the whole grid is blocked
  return pick_best(moves, false, rng);
}

}  // namespace swarm::policies
