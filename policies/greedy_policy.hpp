#pragma once
#include <vector>

#include "core/grid.hpp"
#include "core/rng.hpp"
#include "policies/policy.hpp"

namespace swarm::policies {

// Least-Visited Greedy (docs/model.md §8), a policy of the observation alone. On an
// accessible cell it takes the move (or stay) whose coverage zone holds the most
// undetermined mass m_U in the belief the UAV holds; on a blocked cell it steps
// along a shortest path to the nearest accessible cell. Ties go to its own
// random stream.
class GreedyPolicy final : public Policy {
 public:
  explicit GreedyPolicy(int sensor_radius);
  std::string name() const override { return "greedy"; }
  void reset(std::uint64_t seed) override { rng_.reseed(seed); }
  int act(const agents::ObservationView& observation) override;

 private:
  int most_undetermined_move(const agents::ObservationView& observation, core::Cell here);
  int way_out_of_blockage(const agents::ObservationView& observation, core::Cell here);
  int pick_best(const double* scores, const bool* allowed, bool maximise);

  int radius_;  // of the coverage zone
  core::Rng rng_;
};

}  // namespace swarm::policies
