// Target motion (docs/model.md §1, targets.motion): each model's statistics
// against its law, hand-worked moves, the rules every model keeps (on the
// grid, one active target a cell), and claims judged where targets are now.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/scenario.hpp"
#include "sim/simulator.hpp"
#include "sim/target_motion.hpp"
#include "sim/world.hpp"

using swarm::core::Cell;
using swarm::core::Scenario;
using swarm::core::TargetMotion;
using swarm::sim::TargetMove;
using swarm::sim::TargetMover;
using swarm::sim::World;

namespace {

Scenario moving(TargetMotion model, double speed, int grid = 201) {
  Scenario s;
  s.grid_size = grid;
  s.uav_count = 1;
  s.target_count = 1;
  s.mission = 1;
  s.zone_count = 0;
  s.target_motion.model = model;
  s.target_motion.speed = speed;
  return s;
}

// Mean displacement and mean squared displacement of one target started at the
// centre, over `episodes` seeds of `steps` steps, the UAV far away.
struct Displacement {
  double dx = 0, dy = 0, squared = 0;
};

Displacement displacement(const Scenario& s, int episodes, int steps) {
  const Cell centre{s.grid_size / 2, s.grid_size / 2};
  Displacement d;
  std::vector<TargetMove> moves;
  for (int e = 0; e < episodes; ++e) {
    World world = swarm::sim::make_world(s, {}, {centre}, {{0, 0}});
    TargetMover mover(s);
    mover.reset(static_cast<std::uint64_t>(e));
    for (int t = 1; t <= steps; ++t) mover.step(t, world, {{0, 0}}, moves);
    const Cell end = world.grid.cell(world.target_cells[0]);
    const double x = end.x - centre.x, y = end.y - centre.y;
    d.dx += x / episodes;
    d.dy += y / episodes;
    d.squared += (x * x + y * y) / episodes;
  }
  return d;
}

}  // namespace

TEST_CASE("A random walk's mean squared displacement grows as speed × steps", "[motion]") {
  // Each move is one cell in a uniform direction, so E|R|² is the expected number of
  // moves, v·n, and E R = 0. |R|² has a standard deviation of about v·n, so over
  // 4000 episodes the mean is within 4σ = 6.3% of v·n.
  const int episodes = 4000, steps = 60;
  for (const double v : {0.1, 0.3, 1.0}) {
    const auto d = displacement(moving(TargetMotion::kRandomWalk, v), episodes, steps);
    CHECK(d.squared == Approx(v * steps).epsilon(0.063));
    CHECK(std::fabs(d.dx) < 4 * std::sqrt(v * steps / 2 / episodes));
    CHECK(std::fabs(d.dy) < 4 * std::sqrt(v * steps / 2 / episodes));
  }
}

TEST_CASE("Drift carries the population by the current, the walk spreads it", "[motion]") {
  Scenario s = moving(TargetMotion::kDrift, 0.2);
  s.target_motion.drift_speed = 0.25;
  s.target_motion.drift_direction = 90;  // north: −y
  const int episodes = 4000, steps = 60;
  const auto d = displacement(s, episodes, steps);
  // The current's mean displacement is drift_speed a step; each component's variance
  // is at most (0.25 + 0.2/2)·60 = 21, so 4σ over 4000 episodes is 0.29 cells.
  CHECK(d.dy == Approx(-0.25 * steps).margin(0.29));
  CHECK(d.dx == Approx(0.0).margin(0.29));
  // A direction drawn per episode: the same for the same seed, spread over the circle.
  s.target_motion.drift_direction = -1;
  TargetMover a(s), b(s);
  a.reset(7);
  b.reset(7);
  CHECK(a.drift_x() == b.drift_x());
  CHECK(std::hypot(a.drift_x(), a.drift_y()) == Approx(0.25));
  double mean_x = 0, mean_y = 0;
  for (std::uint64_t seed = 0; seed < 2000; ++seed) {
    a.reset(seed);
    mean_x += a.drift_x() / 2000;
    mean_y += a.drift_y() / 2000;
  }
  CHECK(std::fabs(mean_x) < 0.25 * 4 / std::sqrt(2 * 2000.0));
  CHECK(std::fabs(mean_y) < 0.25 * 4 / std::sqrt(2 * 2000.0));
}

TEST_CASE("An evasive target flees the nearest UAV whose zone reaches it", "[motion]") {
  Scenario s = moving(TargetMotion::kEvasive, 1.0, 11);
  s.sensor.radius = 2;
  std::vector<TargetMove> moves;
  SECTION("reached at distance 1: it steps to one of the three cells at distance 2") {
    World world = swarm::sim::make_world(s, {}, {{6, 5}}, {{5, 5}});
    TargetMover mover(s);
    mover.reset(3);
    mover.step(1, world, {{5, 5}}, moves);
    const Cell at = world.grid.cell(world.target_cells[0]);
    CHECK(swarm::core::manhattan(at, {5, 5}) == 2);
    REQUIRE(moves.size() == 1);
    CHECK(moves[0].t == 1);
    CHECK(moves[0].cell == world.target_cells[0]);
  }
  SECTION("cornered: no neighbour is farther, so it stays") {
    World world = swarm::sim::make_world(s, {}, {{0, 0}}, {{1, 1}});
    TargetMover mover(s);
    mover.reset(3);
    mover.step(1, world, {{1, 1}}, moves);
    CHECK(world.target_cells[0] == 0);
    CHECK(moves.empty());
  }
  SECTION("over many steps it keeps farther from a UAV than a walker does") {
    Scenario walk = moving(TargetMotion::kRandomWalk, 1.0, 41);
    Scenario flee = moving(TargetMotion::kEvasive, 1.0, 41);
    walk.sensor.radius = flee.sensor.radius = 4;
    double walker = 0, evader = 0;
    for (std::uint64_t seed = 0; seed < 200; ++seed) {
      for (auto* sc : {&walk, &flee}) {
        World world = swarm::sim::make_world(*sc, {}, {{21, 20}}, {{20, 20}});
        TargetMover mover(*sc);
        mover.reset(seed);
        for (int t = 1; t <= 10; ++t) mover.step(t, world, {{20, 20}}, moves);
        const int d = swarm::core::manhattan(world.grid.cell(world.target_cells[0]), {20, 20});
        (sc == &walk ? walker : evader) += d / 200.0;
      }
    }
    // The evader gains a cell a step until it leaves the zone (distance 5), then walks.
    CHECK(evader >= 5.0);
    CHECK(walker < 4.0);
  }
}

TEST_CASE("Every model keeps targets on the grid and one active target a cell", "[motion]") {
  for (const auto model : {TargetMotion::kRandomWalk, TargetMotion::kDrift, TargetMotion::kEvasive}) {
    Scenario s = moving(model, 1.0, 4);
    s.target_count = 10;
    s.target_motion.drift_speed = 1.0;
    s.target_motion.drift_direction = 0;
    World world;
    swarm::sim::generate_world(s, 5, world);
    world.target_active[3] = 0;  // verified: it stays, and another target may enter its cell
    const int verified_cell = world.target_cells[3];
    TargetMover mover(s);
    mover.reset(5);
    std::vector<TargetMove> moves;
    for (int t = 1; t <= 100; ++t) {
      mover.step(t, world, world.starts, moves);
      std::vector<int> holders(world.grid.cells(), 0);
      for (std::size_t h = 0; h < world.target_cells.size(); ++h) {
        REQUIRE(world.target_cells[h] >= 0);
        REQUIRE(world.target_cells[h] < world.grid.cells());
        if (world.target_active[h]) REQUIRE(++holders[world.target_cells[h]] == 1);
        if (world.target_active[h]) REQUIRE(world.target_at[world.target_cells[h]] == static_cast<int>(h));
      }
    }
    CHECK(world.target_cells[3] == verified_cell);
    CHECK(!moves.empty());
  }
}

TEST_CASE("Static targets draw nothing and never move", "[motion]") {
  Scenario s;
  World world;
  swarm::sim::generate_world(s, 1, world);
  const auto cells = world.target_cells;
  TargetMover mover(s);
  mover.reset(1);
  std::vector<TargetMove> moves;
  for (int t = 1; t <= 50; ++t) mover.step(t, world, world.starts, moves);
  CHECK(world.target_cells == cells);
  CHECK(moves.empty());
  CHECK(mover.drift_x() == 0.0);
}

TEST_CASE("A claim is judged on where the target is at the claim's step", "[motion]") {
  Scenario s = moving(TargetMotion::kRandomWalk, 1.0, 20);
  s.target_count = 2;
  s.mission = 2;
  const World world = swarm::sim::make_world(s, {}, {{10, 10}, {3, 3}}, {{0, 0}});
  swarm::sim::Simulator sim(s);
  sim.reset(11, world);
  sim.begin_step({swarm::core::kStay});
  REQUIRE(sim.target_moves().size() == 2);  // speed 1: both move, to free cells
  const int was = world.target_cells[0], now = sim.world().target_cells[0];
  REQUIRE(was != now);
  sim.judge(was, sim.time());  // where it was seen at reset: nothing there now
  sim.judge(now, sim.time());
  const auto& step = sim.finish_step(0.0);
  CHECK(step.false_claims == 1);
  CHECK(step.verified == 1);
  CHECK(sim.target_starts() == world.target_cells);
}

TEST_CASE("Moving worlds are a function of the seed, and static digests stay as they were", "[motion][determinism]") {
  Scenario s;
  s.target_motion.model = TargetMotion::kEvasive;
  auto run = [&](std::uint64_t seed) {
    swarm::sim::Simulator sim(s);
    sim.reset(seed);
    for (int t = 0; t < 40; ++t) {
      sim.begin_step({swarm::core::kEast, swarm::core::kSouth, swarm::core::kWest});
      sim.finish_step(0.0);
    }
    return std::make_pair(sim.trajectory().value(), sim.target_moves().size());
  };
  CHECK(run(4) == run(4));
  CHECK(run(4).first != run(5).first);
  CHECK(run(4).second > 0);
  // The same episode with static targets: its digest does not depend on the motion keys.
  s.target_motion.model = TargetMotion::kStatic;
  const auto still = run(4);
  s.target_motion.speed = 0.9;
  CHECK(run(4) == still);
  CHECK(still.second == 0);
}
