#pragma once
// TorchScript modules as policies. No libtorch header here: they cost ~15 s
// per translation unit, so they stay inside torch_policy.cpp.
//
// Contract (docs/policies.md): forward(x) takes a float32 tensor
// [B, C, L, L] — the observation planes of docs/model.md §6 in ObservationLayout's
// channel order — and returns [B, 5] logits over the actions 0..4. The policy
// draws its action from softmax(logits) with its own random stream, on one
// thread.
#include <memory>
#include <string>

#include "agents/observation.hpp"
#include "core/scenario.hpp"
#include "policies/policy.hpp"

namespace swarm::policies {

// PATH is a swarm checkpoint (or a training run's folder, meaning its
// checkpoint.pt) or a TorchScript module. A checkpoint is checked against the
// scenario by its own description; a module by a forward pass of a batch of
// two. Throws std::invalid_argument naming the file and what does not fit.
// `uav` picks UAV k's actor from an independent-PPO checkpoint. `argmax`:
// the most likely action instead of a draw (QMIX always takes its best).
std::unique_ptr<Policy> load_torch_policy(const std::string& path, const core::Scenario& scenario, int uav,
                                          bool argmax = false);

// One line saying what PATH holds, from its own description: for a swarm file
// the algorithm, contents, encoder, features, grid, UAVs and training (steps,
// minutes, seed, scenario); for a TorchScript module, that it is one. Throws
// std::invalid_argument when the file is missing or is neither.
std::string describe_torch_file(const std::string& path);

// `swarm info`: describe_torch_file's line, then for a swarm file its
// training counters and every hyperparameter, a "key = value" line each.
std::string torch_file_report(const std::string& path);

}  // namespace swarm::policies
