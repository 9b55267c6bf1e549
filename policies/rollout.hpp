#pragma once
// Runs whole episodes of the in-process environment under per-UAV policies.
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "policies/policy.hpp"
#include "sim/env.hpp"

namespace swarm::policies {

struct EpisodeResult {
  std::uint64_t seed = 0;
  sim::EpisodeMetrics metrics;
  std::uint64_t digest = 0;
  // Moving targets only (targets.motion not static): each target's cell at
  // reset and every move in order, the episode's ground truth of the tracks.
  std::vector<int> target_starts;
  std::vector<sim::TargetMove> target_moves;
  // The step of each verification, in order (a step that verifies two targets
  // appears twice): targets found by step t is how many are at most t.
  std::vector<int> verified_at;
  // reliability.discount: each UAV's reliability weight at the end (else empty).
  std::vector<double> reliability;
  // Every claim of the episode as judged, in order.
  std::vector<sim::ClaimEvent> claims;
};

// One policy per UAV, built from the same spec.
std::vector<std::unique_ptr<Policy>> make_team(const std::string& spec, const core::Scenario& scenario);

// Called after reset (step 0) and after every step.
using StepObserver = std::function<void(const sim::Env&)>;

// Resets `env` with `seed`, seeds every policy from it, and steps to the end.
EpisodeResult run_episode(sim::Env& env, std::vector<std::unique_ptr<Policy>>& team, std::uint64_t seed,
                          const StepObserver& observer = {});

}  // namespace swarm::policies
