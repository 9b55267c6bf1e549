#include "policies/policy.hpp"

#include <filesystem>
#include <stdexcept>

#include "policies/coverage_greedy_policy.hpp"
#include "policies/lawnmower_policy.hpp"
#include "policies/least_visited_policy.hpp"
#include "policies/random_policy.hpp"
#include "policies/torch_plugin.hpp"
#include "policies/train.hpp"

namespace swarm::policies {

// Here, not beside the learners, so that the command line can name them
// without loading libtorch.
const char* const kAlgorithms = "ppo, mappo, qmix";

const char* const kPolicyNames =
    "least-visited (the paper's Least-Visited Greedy), coverage-greedy (ours: the most undetermined mass), greedy "
    "(an alias of coverage-greedy, its name before; not the paper's greedy), lawnmower (ours: a memoryless sweep), "
    "random, torch:PATH (a swarm checkpoint, "
    "a training run's folder or a TorchScript module; actions drawn from its policy), torch-argmax:PATH (its most "
    "likely action)";

namespace {

std::unique_ptr<Policy> make_coverage_greedy(const std::string& spec, const core::Scenario& scenario) {
  if (!scenario.features.belief_obs)
    throw std::invalid_argument("policy '" + spec + "' reads the belief channels, but features.belief_obs is off in " +
                                scenario.source + "; least-visited needs no belief");
  if (scenario.observes_probability())
    throw std::invalid_argument("policy '" + spec + "' follows the undetermined mass m_U, which the Bayesian map the "
                                "UAVs observe in " + scenario.source + " (belief.model or belief.observed bayes) does "
                                "not have; allowed there: least-visited, lawnmower, random, torch:PATH, torch-argmax:PATH");
  return std::make_unique<CoverageGreedyPolicy>(scenario.sensor.radius);
}

// The rule-based baselines: each spec, what it is (or the spec it is an alias
// of), and how it is made.
struct Baseline {
  const char* spec;
  const char* description;
  std::unique_ptr<Policy> (*make)(const std::string& spec, const core::Scenario& scenario);
  const char* alias_of = nullptr;
};
const Baseline kBaselines[] = {
    {"random", "Random: uniform over the five actions (docs/model.md §8)",
     [](const std::string&, const core::Scenario&) -> std::unique_ptr<Policy> {
       return std::make_unique<RandomPolicy>();
     }},
    {"least-visited",
     "Least-Visited Greedy (the paper's): the neighbour or stay whose cell has been least often inside the UAV's own "
     "coverage zone, by its on-board counts (docs/model.md §8)",
     [](const std::string&, const core::Scenario& s) -> std::unique_ptr<Policy> {
       return std::make_unique<LeastVisitedPolicy>(s.sensor.radius);
     }},
    {"lawnmower",
     "Lawnmower (ours, not the paper's): a memoryless back-and-forth sweep, lanes 2r + 1 rows apart in a closed loop, "
     "a function of the UAV's cell alone (docs/model.md §8)",
     [](const std::string&, const core::Scenario& s) -> std::unique_ptr<Policy> {
       return std::make_unique<LawnmowerPolicy>(s.sensor.radius);
     }},
    {"coverage-greedy",
     "Coverage greedy (ours, not the paper's): the move whose coverage zone holds the most undetermined mass in the "
     "belief the UAV holds (docs/model.md §8)",
     make_coverage_greedy},
    {"greedy", nullptr, make_coverage_greedy, "coverage-greedy"},
};

const Baseline* find_baseline(const std::string& spec) {
  for (const auto& baseline : kBaselines)
    if (spec == baseline.spec) return &baseline;
  return nullptr;
}

}  // namespace

std::unique_ptr<Policy> make_policy(const std::string& spec, const core::Scenario& scenario, int uav) {
  if (const Baseline* baseline = find_baseline(spec)) return baseline->make(spec, scenario);
  const bool argmax = spec.rfind("torch-argmax:", 0) == 0;
  if (argmax || spec.rfind("torch:", 0) == 0) {
    return torch_plugin("policy '" + spec + "'").load_policy(spec.substr(spec.find(':') + 1), scenario, uav, argmax);
  }
  throw std::invalid_argument("unknown policy '" + spec + "'; allowed: " + kPolicyNames);
}

std::string resolve_policy_spec(const std::string& spec) {
  if (find_baseline(spec)) return spec;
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
  if (const Baseline* baseline = find_baseline(spec)) {
    if (!baseline->alias_of) return baseline->description;
    return spec + ", an alias of " + baseline->alias_of + ": " + find_baseline(baseline->alias_of)->description;
  }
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
