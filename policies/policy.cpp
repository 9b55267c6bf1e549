#include "policies/policy.hpp"

#include <filesystem>
#include <stdexcept>

#include "policies/greedy_policy.hpp"
#include "policies/random_policy.hpp"
#include "policies/torch_plugin.hpp"
#include "policies/train.hpp"

namespace swarm::policies {

// Here, not beside the learners, so that the command line can name them
// without loading libtorch.
const char* const kAlgorithms = "ppo, mappo, qmix";

const char* const kPolicyNames =
    "random, greedy, torch:PATH (a swarm checkpoint, a training run's folder or a TorchScript module; actions drawn "
    "from its policy), torch-argmax:PATH (its most likely action)";

std::unique_ptr<Policy> make_policy(const std::string& spec, const core::Scenario& scenario, int uav) {
  if (spec == "random") return std::make_unique<RandomPolicy>();
  if (spec == "greedy") {
    if (!scenario.features.belief_obs)
      throw std::invalid_argument("policy 'greedy' reads the belief channels, but features.belief_obs is off in " +
                                  scenario.source);
    if (scenario.belief_model == core::BeliefModel::kBayes)
      throw std::invalid_argument("policy 'greedy' follows the undetermined mass m_U, which belief.model bayes (in " +
                                  scenario.source + ") does not have; allowed with bayes: random, torch:PATH, "
                                  "torch-argmax:PATH");
    return std::make_unique<GreedyPolicy>(scenario.sensor.radius);
  }
  const bool argmax = spec.rfind("torch-argmax:", 0) == 0;
  if (argmax || spec.rfind("torch:", 0) == 0) {
    return torch_plugin("policy '" + spec + "'").load_policy(spec.substr(spec.find(':') + 1), scenario, uav, argmax);
  }
  throw std::invalid_argument("unknown policy '" + spec + "'; allowed: " + kPolicyNames);
}

std::string resolve_policy_spec(const std::string& spec) {
  if (spec == "random" || spec == "greedy") return spec;
  const bool argmax = spec.rfind("torch-argmax:", 0) == 0;
  if (!argmax && spec.rfind("torch:", 0) != 0)
    throw std::invalid_argument("unknown policy '" + spec + "'; allowed: " + kPolicyNames);
  const std::string given = spec.substr(spec.find(':') + 1);
  if (given.empty()) throw std::invalid_argument("policy '" + spec + "' names no file after the colon");
  std::error_code error;
  const std::filesystem::path path = std::filesystem::absolute(given, error);
  if (error || !std::filesystem::exists(path))
    throw std::invalid_argument("policy '" + spec + "': no file or run folder '" + given + "' (looked for " +
                                path.string() + ")");
  return (argmax ? "torch-argmax:" : "torch:") + path.lexically_normal().string();
}

std::string describe_policy(const std::string& spec) {
  if (spec == "random") return "Random: uniform over the five actions (docs/model.md §8)";
  if (spec == "greedy")
    return "Least-Visited Greedy: the move whose coverage zone holds the most undetermined mass (docs/model.md §8)";
  const bool argmax = spec.rfind("torch-argmax:", 0) == 0;
  if (argmax || spec.rfind("torch:", 0) == 0) {
    const std::string description =
        torch_plugin("policy '" + spec + "'").describe_file(spec.substr(spec.find(':') + 1));
    if (description.rfind("qmix", 0) == 0) return description + "; acting on its best utility (QMIX never draws)";
    return description + (argmax ? "; acting on its most likely action" : "; actions drawn from its policy");
  }
  throw std::invalid_argument("unknown policy '" + spec + "'; allowed: " + kPolicyNames);
}

}  // namespace swarm::policies
