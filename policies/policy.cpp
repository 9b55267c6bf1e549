#include "policies/policy.hpp"

#include <stdexcept>

#include "policies/greedy_policy.hpp"
#include "policies/random_policy.hpp"

namespace swarm::policies {

const char* const kPolicyNames = "random, greedy";

std::unique_ptr<Policy> make_policy(const std::string& spec, const core::Scenario& scenario) {
  if (spec == "random") return std::make_unique<RandomPolicy>();
  if (spec == "greedy") {
    if (!scenario.features.belief_obs)
      throw std::invalid_argument("policy 'greedy' reads the belief channels, but features.belief_obs is off in " +
                                  scenario.source);
    return std::make_unique<GreedyPolicy>(scenario.sensor.radius);
  }
  throw std::invalid_argument("unknown policy '" + spec + "'; allowed: " + kPolicyNames);
}

}  // namespace swarm::policies
