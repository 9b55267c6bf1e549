#include "policies/greedy_policy.hpp"

#include <limits>
#include <stdexcept>

namespace swarm::policies {

namespace {
// Scores this close count as a tie: sums of the same float masses taken in
// different orders may differ in the last bits.
constexpr double kTieTolerance = 1e-9;
}  // namespace

GreedyPolicy::GreedyPolicy(int sensor_radius) : radius_(sensor_radius) {}

int GreedyPolicy::act(const agents::ObservationView& observation) {
  const auto& layout = *observation.layout;
  if (!observation.data) throw std::invalid_argument("the greedy policy needs observations, but none are built");
  if (layout.belief < 0) throw std::invalid_argument("the greedy policy needs the belief channels (features.belief_obs)");
  const core::Grid grid(layout.size);
  const int own = observation.own_cell();
  if (own >= static_cast<int>(layout.plane())) throw std::invalid_argument("observation has no own-cell one-hot");
  const core::Cell here = grid.cell(own);
  const bool blocked = observation.channel(layout.blockage)[own] != 0.0f;
  return blocked ? way_out_of_blockage(observation, here) : most_undetermined_move(observation, here);
}

int GreedyPolicy::most_undetermined_move(const agents::ObservationView& observation, core::Cell here) {
  const auto& layout = *observation.layout;
  const core::Grid grid(layout.size);
  const float* undetermined = observation.channel(layout.belief + 2);
  double scores[core::kActionCount] = {};
  bool allowed[core::kActionCount] = {};
  for (int action = 0; action < core::kActionCount; ++action) {
    const core::Cell next{here.x + core::kActionDx[action], here.y + core::kActionDy[action]};
    if (!grid.contains(next)) continue;  // same as staying
    allowed[action] = true;
    core::for_each_in_ball(grid, next, radius_, [&](int cell, int) { scores[action] += undetermined[cell]; });
  }
  return pick_best(scores, allowed, true);
}

int GreedyPolicy::way_out_of_blockage(const agents::ObservationView& observation, core::Cell here) {
  const auto& layout = *observation.layout;
  const core::Grid grid(layout.size);
  const float* blocked = observation.channel(layout.blockage);
  // Distance from a cell to the nearest accessible one, by growing Manhattan rings.
  auto distance_out = [&](core::Cell from) {
    for (int d = 0; d <= 2 * layout.size; ++d)
      for (int dy = -d; dy <= d; ++dy) {
        const int reach = d - std::abs(dy);
        for (int dx : {-reach, reach}) {
          const core::Cell c{from.x + dx, from.y + dy};
          if (grid.contains(c) && blocked[grid.flat(c)] == 0.0f) return static_cast<double>(d);
          if (reach == 0) break;
        }
      }
    return std::numeric_limits<double>::infinity();
  };
  double scores[core::kActionCount] = {};
  bool allowed[core::kActionCount] = {};
  for (int action = 1; action < core::kActionCount; ++action) {
    const core::Cell next{here.x + core::kActionDx[action], here.y + core::kActionDy[action]};
    if (!grid.contains(next)) continue;
    allowed[action] = true;
    scores[action] = distance_out(next);
  }
  bool any = false;
  for (int action = 1; action < core::kActionCount; ++action)
    any = any || (allowed[action] && scores[action] < std::numeric_limits<double>::infinity());
  if (!any) return core::kStay;  // the whole grid is blocked
  return pick_best(scores, allowed, false);
}

int GreedyPolicy::pick_best(const double* scores, const bool* allowed, bool maximise) {
  double best = maximise ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  for (int a = 0; a < core::kActionCount; ++a)
    if (allowed[a] && (maximise ? scores[a] > best : scores[a] < best)) best = scores[a];
  int ties[core::kActionCount];
  int count = 0;
  for (int a = 0; a < core::kActionCount; ++a)
    if (allowed[a] && std::abs(scores[a] - best) <= kTieTolerance) ties[count++] = a;
  return ties[count == 1 ? 0 : rng_.below(static_cast<std::uint64_t>(count))];
}

}  // namespace swarm::policies
