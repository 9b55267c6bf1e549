#include "policies/policy.hpp"

#include <stdexcept>

#include "policies/greedy_policy.hpp"
#include "policies/random_policy.hpp"
#include "policies/torch_policy.hpp"

namespace swarm::policies {

const char* const kPolicyNames =
    "random, greedy, torch:PATH (a swarm checkpoint, a training run's folder or a TorchScript module; actions drawn "
    "from its policy), torch-argmax:PATH (its most likely action)";

std::unique_ptr<Policy> make_policy(const std::string& spec, const core::Scenario& scenario, int uav) {
  if (spec == "random") return std::make_unique<RandomPolicy>();
  if (spec == "greedy") {
    if (!scenario.features.belief_obs)
      throw std::invalid_argument("policy 'greedy' reads the belief channels, but features.belief_obs is off in " +
                                  scenario.source);
    return std::make_unique<GreedyPolicy>(scenario.sensor.radius);
  }
  const bool argmax = spec.rfind("torch-argmax:", 0) == 0;
  if (argmax || spec.rfind("torch:", 0) == 0) {
#ifdef SWARM_WITH_TORCH
    return load_torch_policy(spec.substr(spec.find(':') + 1), scenario, uav, argmax);
#else
    throw std::invalid_argument("policy '" + spec + "': this build has no libtorch (install libtorch-dev and rebuild)");
#endif
  }
  throw std::invalid_argument("unknown policy '" + spec + "'; allowed: " + kPolicyNames);
}

std::string describe_policy(const std::string& spec) {
  if (spec == "random") return "Random: uniform over the five actions (MODEL.md §8)";
  if (spec == "greedy")
    return "Least-Visited Greedy: the move whose coverage zone holds the most undetermined mass (MODEL.md §8)";
  const bool argmax = spec.rfind("torch-argmax:", 0) == 0;
  if (argmax || spec.rfind("torch:", 0) == 0) {
#ifdef SWARM_WITH_TORCH
    const std::string description = describe_torch_file(spec.substr(spec.find(':') + 1));
    if (description.rfind("qmix", 0) == 0) return description + "; acting on its best utility (QMIX never draws)";
    return description + (argmax ? "; acting on its most likely action" : "; actions drawn from its policy");
#else
    throw std::invalid_argument("policy '" + spec + "': this build has no libtorch (install libtorch-dev and rebuild)");
#endif
  }
  throw std::invalid_argument("unknown policy '" + spec + "'; allowed: " + kPolicyNames);
}

}  // namespace swarm::policies
