#pragma once
// Ground truth of one episode (docs/model.md §1): blockage map, targets, UAV starts.
#include <cstdint>
#include <vector>

#include "core/grid.hpp"
#include "core/scenario.hpp"

namespace swarm::sim {

struct World {
  core::Grid grid;
  std::vector<core::Cell> zone_centres;
  std::vector<std::uint8_t> blocked;         // B, one per cell
  std::vector<int> target_cells;             // H distinct cells
  std::vector<std::uint8_t> target_active;   // 1 until verified
  std::vector<int> target_at;                // cell → the last target on it, or −1 (read through active_target_at)
  std::vector<core::Cell> starts;            // one per UAV, accessible

  bool has_link(core::Cell c) const { return !blocked[grid.flat(c)]; }
  int active_target_at(int cell) const {
    const int target = target_at[cell];
    return target >= 0 && target_active[target] ? target : -1;
  }
};

// Draws a world from the episode seed, reusing `world`'s storage.
// Throws std::runtime_error when the zones leave no accessible start cell.
void generate_world(const core::Scenario& scenario, std::uint64_t seed, World& world);

// Builds a world by hand (tests, scripted scenarios): zones as given, targets at
// the given cells, UAVs at the given starts. Throws std::invalid_argument on
// cells outside the grid, repeated targets or a count that does not match.
World make_world(const core::Scenario& scenario, const std::vector<core::Cell>& zone_centres,
                 const std::vector<core::Cell>& targets, const std::vector<core::Cell>& starts);

}  // namespace swarm::sim
