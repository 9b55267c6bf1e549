#include "sim/target_motion.hpp"

#include <cmath>
#include <limits>

namespace swarm::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

// A draw of the walk: one of the four directions, uniform.
constexpr int kWalkActions[4] = {core::kNorth, core::kSouth, core::kWest, core::kEast};

// −1, 0 or +1 with E = v for |v| ≤ 1: a unit step in v's sign with probability |v|.
int unit_step(core::Rng& rng, double v) {
  if (v == 0.0 || !rng.bernoulli(std::fabs(v))) return 0;
  return v > 0 ? 1 : -1;
}

}  // namespace

TargetMover::TargetMover(const core::Scenario& scenario)
    : config_(scenario.target_motion),
      sensor_radius_(scenario.sensor.radius),
      move_threshold_(core::Rng::bernoulli_threshold(scenario.target_motion.speed)) {}

void TargetMover::reset(std::uint64_t seed) {
  rng_.reseed(core::derive_seed(seed, core::Stream::kTargets));
  drift_x_ = drift_y_ = 0.0;
  if (config_.model != core::TargetMotion::kDrift) return;
  const double degrees = config_.drift_direction >= 0 ? config_.drift_direction : 360.0 * rng_.uniform();
  const double radians = degrees * kPi / 180.0;
  drift_x_ = config_.drift_speed * std::cos(radians);
  drift_y_ = -config_.drift_speed * std::sin(radians);  // north is −y
}

core::Cell TargetMover::walk(const core::Grid& grid, core::Cell from) {
  if (!rng_.bernoulli_below(move_threshold_)) return from;
  // A draw off the grid leaves the target where it is, as a UAV's move does, so
  // the walk keeps the uniform distribution.
  return grid.moved(from, kWalkActions[rng_.below(4)]);
}

// The current's part of a drift step; a component that would leave the grid is not made,
// so targets the current carries to an edge gather there.
core::Cell TargetMover::drifted(const core::Grid& grid, core::Cell from) {
  const int dx = unit_step(rng_, drift_x_);
  const int dy = unit_step(rng_, drift_y_);
  core::Cell to = from;
  if (grid.contains({from.x + dx, from.y})) to.x += dx;
  if (grid.contains({to.x, from.y + dy})) to.y += dy;
  return to;
}

bool TargetMover::reached(core::Cell target, const std::vector<core::Cell>& uavs) const {
  for (const auto uav : uavs)
    if (core::manhattan(uav, target) <= sensor_radius_) return true;
  return false;
}

// The 4-neighbour farthest from the nearest UAV (ties drawn), or `from` when
// none is farther than `from` itself: a cornered target stays.
core::Cell TargetMover::fled(const World& world, core::Cell from, const std::vector<core::Cell>& uavs) {
  core::Cell nearest = uavs.front();
  for (const auto uav : uavs)
    if (core::manhattan(uav, from) < core::manhattan(nearest, from)) nearest = uav;
  const int here = core::manhattan(nearest, from);
  int best = here;
  core::Cell options[4];
  int count = 0;
  for (const int action : kWalkActions) {
    const core::Cell next = world.grid.moved(from, action);
    if (next == from || world.active_target_at(world.grid.flat(next)) >= 0) continue;
    const int distance = core::manhattan(nearest, next);
    if (distance > best) best = distance, count = 0;
    if (distance == best && best > here) options[count++] = next;
  }
  return count == 0 ? from : options[count == 1 ? 0 : rng_.below(static_cast<std::uint64_t>(count))];
}

void TargetMover::step(int t, World& world, const std::vector<core::Cell>& uavs, std::vector<TargetMove>& moves) {
  if (!config_.moves()) return;
  for (std::size_t h = 0; h < world.target_cells.size(); ++h) {
    if (!world.target_active[h]) continue;
    const core::Cell from = world.grid.cell(world.target_cells[h]);
    core::Cell to = from;
    switch (config_.model) {
      case core::TargetMotion::kRandomWalk: to = walk(world.grid, from); break;
      case core::TargetMotion::kDrift: to = walk(world.grid, drifted(world.grid, from)); break;
      case core::TargetMotion::kEvasive:
        to = !uavs.empty() && reached(from, uavs) ? (rng_.bernoulli_below(move_threshold_) ? fled(world, from, uavs) : from)
                                                  : walk(world.grid, from);
        break;
      case core::TargetMotion::kStatic: break;
    }
    if (to == from) continue;
    const int cell = world.grid.flat(to);
    if (world.active_target_at(cell) >= 0) continue;  // another target holds it
    if (world.target_at[world.target_cells[h]] == static_cast<int>(h)) world.target_at[world.target_cells[h]] = -1;
    world.target_at[cell] = static_cast<int>(h);
    world.target_cells[h] = cell;
    moves.push_back({t, static_cast<int>(h), cell, world.grid.flat(from)});
  }
}

}  // namespace swarm::sim
