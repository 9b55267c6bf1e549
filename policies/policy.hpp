#pragma once
// A policy maps one UAV's observation to an action. Each instance belongs to one
// UAV and owns its random stream, reseeded per episode.
#include <cstdint>
#include <memory>
#include <string>

#include "agents/observation.hpp"
#include "core/scenario.hpp"

namespace swarm::policies {

class Policy {
 public:
  virtual ~Policy() = default;
  virtual std::string name() const = 0;
  virtual void reset(std::uint64_t seed) = 0;
  virtual int act(const agents::ObservationView& observation) = 0;
};

// One of kPolicyNames ("least-visited", "coverage-greedy" and its alias
// "greedy", "random", "torch:PATH", "torch-argmax:PATH"), for UAV `uav`
// (independent-PPO checkpoints hold an actor per UAV). Throws
// std::invalid_argument naming what is allowed, or when the scenario lacks
// what the policy needs (coverage-greedy needs the DS belief planes; a
// checkpoint must fit the scenario).
std::unique_ptr<Policy> make_policy(const std::string& spec, const core::Scenario& scenario, int uav = 0);
extern const char* const kPolicyNames;

// `spec` with a torch: or torch-argmax: path made absolute against the
// current directory, so that a process elsewhere (an agent) finds the same
// file. Throws std::invalid_argument, without loading anything, for a name
// that is none of kPolicyNames or a torch path that does not exist.
std::string resolve_policy_spec(const std::string& spec);

// What a policy spec names, in a line: the baseline's rule, or a torch file's
// own description (describe_torch_file). Throws like make_policy for a spec
// it does not know or a file it cannot read.
std::string describe_policy(const std::string& spec);

}  // namespace swarm::policies
