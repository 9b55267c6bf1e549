#pragma once
// How targets move (docs/model.md §1, targets.motion): one step of the active
// targets, drawn from the episode's own target stream so that every run of a
// seed, in process or over DDS, moves them alike. Static targets draw nothing.
#include <cstdint>
#include <vector>

#include "core/grid.hpp"
#include "core/rng.hpp"
#include "core/scenario.hpp"
#include "sim/world.hpp"

namespace swarm::sim {

// One target's move: at step t it entered `cell`.
struct TargetMove {
  int t = 0;
  int target = 0;
  int cell = 0;
  int from = -1;  // the cell it left (-1 where not known: a move read back from a report)
};

class TargetMover {
 public:
  explicit TargetMover(const core::Scenario& scenario);

  // Seeds the episode's target stream and draws its drift direction (when set
  // to random).
  void reset(std::uint64_t seed);

  // Moves every active target once, in target order, and appends each move to
  // `moves`. `uavs` are the UAVs' cells the targets react to (evasive). A target
  // never leaves the grid nor enters a cell another active target holds: such
  // a move is not made.
  void step(int t, World& world, const std::vector<core::Cell>& uavs, std::vector<TargetMove>& moves);

  // The episode's current in cells a step (drift; zero otherwise).
  double drift_x() const { return drift_x_; }
  double drift_y() const { return drift_y_; }  // positive: south (y grows southwards)

 private:
  core::Cell walk(const core::Grid& grid, core::Cell from);
  core::Cell drifted(const core::Grid& grid, core::Cell from);
  core::Cell fled(const World& world, core::Cell from, const std::vector<core::Cell>& uavs);
  bool reached(core::Cell target, const std::vector<core::Cell>& uavs) const;

  core::TargetMotionConfig config_;
  int sensor_radius_;
  core::Rng rng_;
  std::uint64_t move_threshold_;
  double drift_x_ = 0.0, drift_y_ = 0.0;
};

}  // namespace swarm::sim
