#include <catch2/catch.hpp>
#include <set>

#include "sim/world.hpp"

using swarm::core::Cell;

TEST_CASE("Generated worlds follow docs/model.md §1", "[world]") {
  swarm::core::Scenario s;
  swarm::sim::World world;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    swarm::sim::generate_world(s, seed, world);
    REQUIRE(world.zone_centres.size() == 2);
    // B = 1 exactly within Manhattan radius 4 of some centre.
    for (int cell = 0; cell < world.grid.cells(); ++cell) {
      bool near = false;
      for (Cell c : world.zone_centres) near = near || swarm::core::manhattan(c, world.grid.cell(cell)) <= 4;
      REQUIRE(bool(world.blocked[cell]) == near);
    }
    std::set<int> distinct(world.target_cells.begin(), world.target_cells.end());
    REQUIRE(distinct.size() == 15);
    for (std::size_t h = 0; h < world.target_cells.size(); ++h) {
      REQUIRE(world.target_at[world.target_cells[h]] == int(h));
      REQUIRE(world.target_active[h] == 1);
    }
    REQUIRE(world.starts.size() == 3);
    for (Cell start : world.starts) REQUIRE(world.has_link(start));
  }
}

TEST_CASE("A world is a function of its seed", "[world][determinism]") {
  swarm::core::Scenario s;
  swarm::sim::World a, b;
  swarm::sim::generate_world(s, 42, a);
  swarm::sim::generate_world(s, 42, b);
  REQUIRE(a.target_cells == b.target_cells);
  REQUIRE(a.blocked == b.blocked);
  swarm::sim::generate_world(s, 43, b);
  REQUIRE(a.target_cells != b.target_cells);
}

TEST_CASE("A grid with no accessible cell is an error, not a hang", "[world][errors]") {
  swarm::core::Scenario s;
  s.grid_size = 3;
  s.target_count = 1;
  s.mission = 1;
  s.zone_count = 1;
  s.zone_radius = 4;
  swarm::sim::World world;
  REQUIRE_THROWS_WITH(swarm::sim::generate_world(s, 0, world), Catch::Contains("no accessible cell"));
}

TEST_CASE("Hand-built worlds are checked", "[world][errors]") {
  swarm::core::Scenario s;
  s.grid_size = 10;
  s.uav_count = 1;
  REQUIRE_THROWS_WITH(swarm::sim::make_world(s, {}, {{10, 0}}, {{0, 0}}), Catch::Contains("outside the 10x10 grid"));
  REQUIRE_THROWS_WITH(swarm::sim::make_world(s, {}, {{1, 1}, {1, 1}}, {{0, 0}}), Catch::Contains("given twice"));
  REQUIRE_THROWS_WITH(swarm::sim::make_world(s, {}, {{1, 1}}, {}), Catch::Contains("starts given"));
}
