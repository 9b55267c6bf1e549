#pragma once
#include "core/rng.hpp"
#include "policies/policy.hpp"

namespace swarm::policies {

// Coverage greedy (docs/model.md §8; ours, not the paper's): on an accessible
// cell it takes the move (or stay) whose coverage zone holds the most
// undetermined mass m_U in the belief the UAV holds, a one-step information
// gain on the team's fused map; on a blocked cell it steps along a shortest
// path to the nearest accessible cell. Ties go to its own random stream.
// Until issue 24 this was the project's `greedy`, which stays its alias.
class CoverageGreedyPolicy final : public Policy {
 public:
  explicit CoverageGreedyPolicy(int sensor_radius);
  std::string name() const override { return "coverage-greedy"; }
  void reset(std::uint64_t seed) override { rng_.reseed(seed); }
  int act(const agents::ObservationView& observation) override;

 private:
  int radius_;  // of the coverage zone
  core::Rng rng_;
};

}  // namespace swarm::policies
