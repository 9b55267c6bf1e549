#pragma once
#include "core/rng.hpp"
#include "policies/policy.hpp"

namespace swarm::policies {

// Uniform over the five actions (docs/model.md §8).
class RandomPolicy final : public Policy {
 public:
  std::string name() const override { return "random"; }
  void reset(std::uint64_t seed) override { rng_.reseed(seed); }
  int act(const agents::ObservationView&) override { return static_cast<int>(rng_.below(5)); }

 private:
  core::Rng rng_;
};

}  // namespace swarm::policies
