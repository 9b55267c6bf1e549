#pragma once
// TorchScript modules as policies. No libtorch header here: they cost ~15 s
// per translation unit, so they stay inside torch_policy.cpp.
//
// Contract (docs/policies.md): forward(x) takes a float32 tensor
// [B, C, L, L] — the observation planes of MODEL.md §6 in ObservationLayout's
// channel order — and returns [B, 5] logits over the actions 0..4. The policy
// draws its action from softmax(logits) with its own random stream, on one
// thread.
#include <memory>
#include <string>

#include "agents/observation.hpp"
#include "policies/policy.hpp"

namespace swarm::policies {

// Throws std::invalid_argument naming the file when it cannot be loaded or
// does not fit the layout (checked with a forward pass of a batch of two).
std::unique_ptr<Policy> load_torchscript_policy(const std::string& path, const agents::ObservationLayout& layout);

}  // namespace swarm::policies
