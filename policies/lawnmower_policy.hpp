#pragma once
#include <vector>

#include "policies/policy.hpp"

namespace swarm::policies {

// Lawnmower (ours, not the paper's): a memoryless back-and-forth sweep, a
// function of the UAV's own cell alone. It reads no belief, no blockage and no
// clock, so it shows what an input holding only a position can do, such as
// the vanilla learners' (docs/model.md §8).
//
// Lanes are an even number n of rows, spaced at most 2r + 1 apart (r: the
// sensor radius) so that their coverage zones cover every row. Lane j runs
// east if j is even and west if odd, over columns 1 … L−1; from a lane's end
// it steps south to the next lane; from the last lane's end (column 1) it
// steps west to column 0 and flies north there back to lane 0: a closed loop.
// Off the loop it heads for it (to the nearest lane, south above the first
// and north below the last). It flies through blocked zones: a sweep does not
// turn away from them. Deterministic: it draws nothing.
class LawnmowerPolicy final : public Policy {
 public:
  explicit LawnmowerPolicy(int sensor_radius);
  std::string name() const override { return "lawnmower"; }
  void reset(std::uint64_t) override {}
  int act(const agents::ObservationView& observation) override;

  // The lane rows on an L × L grid, ascending (empty when L < 3: it stays).
  std::vector<int> lanes(int size) const;

 private:
  int radius_;
  int size_ = -1;
  std::vector<int> lanes_;  // for size_
};

}  // namespace swarm::policies
