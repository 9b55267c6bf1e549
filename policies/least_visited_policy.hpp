#pragma once
#include <cstdint>
#include <vector>

#include "core/rng.hpp"
#include "policies/policy.hpp"

namespace swarm::policies {

// Least-Visited Greedy, the paper's greedy baseline (docs/model.md §8; §5.1 of
// the paper: it "steers toward under-explored cells and promptly exits
// blocked zones when trapped"). The UAV keeps, on board, a count per cell of
// the steps that cell has spent inside its own coverage zone: each decision
// first counts the zone around the cell it stands on (the zone it sensed that
// step; at reset, the zone it starts in). On an accessible cell it then moves
// to the neighbour, or stays, whose cell has the lowest count; on a blocked
// cell it takes a shortest path to the nearest accessible cell. Ties go to its
// own random stream. It never reads the belief map. The counts are its
// memory: they survive a blockage and are forgotten at reset (a new episode).
class LeastVisitedPolicy final : public Policy {
 public:
  explicit LeastVisitedPolicy(int sensor_radius);
  std::string name() const override { return "least-visited"; }
  void reset(std::uint64_t seed) override;
  int act(const agents::ObservationView& observation) override;

  // Per cell (flat index), the decisions at which it was inside the UAV's
  // coverage zone this episode; empty before the first.
  const std::vector<std::uint32_t>& visits() const { return visits_; }

 private:
  int radius_;  // of the coverage zone
  core::Rng rng_;
  std::vector<std::uint32_t> visits_;
};

}  // namespace swarm::policies
