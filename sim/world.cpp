#include "sim/world.hpp"

#include <stdexcept>
#include <string>

#include "core/rng.hpp"

namespace swarm::sim {

namespace {

// The field of the scenario's files (zones.map, zones.terrain), then the
// episode's discs on top.
void paint_zones(const core::Scenario& scenario, World& world) {
  if (scenario.field.empty()) {
    world.blocked.assign(world.grid.cells(), 0);
  } else {
    if (scenario.field.size() != static_cast<std::size_t>(world.grid.cells()))
      throw std::invalid_argument("the scenario's field has " + std::to_string(scenario.field.size()) +
                                  " cells, but the grid has " + std::to_string(world.grid.cells()));
    world.blocked = scenario.field;
  }
  for (const core::Cell centre : world.zone_centres)
    core::for_each_in_ball(world.grid, centre, scenario.zone_radius, [&](int cell, int) { world.blocked[cell] = 1; });
}

void index_targets(World& world) {
  world.target_at.assign(world.grid.cells(), -1);
  for (std::size_t h = 0; h < world.target_cells.size(); ++h)
    world.target_at[world.target_cells[h]] = static_cast<int>(h);
  world.target_active.assign(world.target_cells.size(), 1);
}

std::string describe(core::Cell c) { return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")"; }

}  // namespace

void generate_world(const core::Scenario& scenario, std::uint64_t seed, World& world) {
  core::Rng rng(core::derive_seed(seed, core::Stream::kWorld));
  world.grid = core::Grid(scenario.grid_size);
  const auto cells = static_cast<std::uint64_t>(world.grid.cells());

  world.zone_centres.resize(scenario.zone_count);
  for (auto& centre : world.zone_centres) centre = world.grid.cell(static_cast<int>(rng.below(cells)));
  paint_zones(scenario, world);

  // Distinct target cells, uniform without replacement: redraw repeats.
  world.target_at.assign(world.grid.cells(), -1);
  world.target_cells.clear();
  while (world.target_cells.size() < static_cast<std::size_t>(scenario.target_count)) {
    const int cell = static_cast<int>(rng.below(cells));
    if (world.target_at[cell] >= 0) continue;
    world.target_at[cell] = static_cast<int>(world.target_cells.size());
    world.target_cells.push_back(cell);
  }
  world.target_active.assign(world.target_cells.size(), 1);

  std::vector<int> accessible;
  accessible.reserve(world.grid.cells());
  for (int cell = 0; cell < world.grid.cells(); ++cell)
    if (!world.blocked[cell]) accessible.push_back(cell);
  if (accessible.empty())
    throw std::runtime_error("seed " + std::to_string(seed) + ": the " + std::to_string(scenario.zone_count) +
                             " blocked zones" + (scenario.field.empty() ? "" : " and the field of zones.map/terrain") +
                             " cover the whole grid; no accessible cell to start a UAV on");
  world.starts.resize(scenario.uav_count);
  for (auto& start : world.starts) start = world.grid.cell(accessible[rng.below(accessible.size())]);
}

World make_world(const core::Scenario& scenario, const std::vector<core::Cell>& zone_centres,
                 const std::vector<core::Cell>& targets, const std::vector<core::Cell>& starts) {
  World world;
  world.grid = core::Grid(scenario.grid_size);
  auto check_inside = [&](core::Cell c, const char* what) {
    if (!world.grid.contains(c))
      throw std::invalid_argument(std::string(what) + " " + describe(c) + " is outside the " +
                                  std::to_string(scenario.grid_size) + "x" + std::to_string(scenario.grid_size) +
                                  " grid");
  };
  for (const auto c : zone_centres) check_inside(c, "zone centre");
  for (const auto c : targets) check_inside(c, "target");
  for (const auto c : starts) check_inside(c, "start");
  if (static_cast<int>(starts.size()) != scenario.uav_count)
    throw std::invalid_argument(std::to_string(starts.size()) + " starts given for uavs.count = " +
                                std::to_string(scenario.uav_count));
  world.zone_centres = zone_centres;
  paint_zones(scenario, world);
  for (const auto c : targets) world.target_cells.push_back(world.grid.flat(c));
  index_targets(world);
  for (std::size_t h = 0; h < targets.size(); ++h)
    if (world.target_at[world.target_cells[h]] != static_cast<int>(h))
      throw std::invalid_argument("target " + describe(targets[h]) + " is given twice");
  world.starts = starts;
  return world;
}

}  // namespace swarm::sim
