#pragma once
// Policies over libtorch networks: the actor of a PPO or MAPPO checkpoint, and
// the action draw they share with TorchScript modules. Internal to policies/.
#include <torch/torch.h>

#include <string>

#include "core/grid.hpp"
#include "core/rng.hpp"
#include "policies/networks.hpp"
#include "policies/policy.hpp"

namespace swarm::policies {

// The action whose cumulative probability first exceeds u (inverse CDF):
// training's draws and the deployed policies' are the same rule.
template <typename Probability>
int inverse_cdf(const Probability* p, double u) {
  double cumulative = 0.0;
  for (int a = 0; a < core::kActionCount - 1; ++a) {
    cumulative += p[a];
    if (u < cumulative) return a;
  }
  return core::kActionCount - 1;
}

// Inverse-CDF draw from softmax(logits) with one uniform of the policy's own stream.
inline int sample_action(const torch::Tensor& logits, core::Rng& rng) {
  const auto probabilities = torch::softmax(logits.to(torch::kFloat64).reshape({core::kActionCount}), 0);
  return inverse_cdf(probabilities.data_ptr<double>(), rng.uniform());
}

// The observation as a batch of one; `scratch` holds it when its channels
// are not in one block (ObservationView::belief).
inline torch::Tensor as_batch(const agents::ObservationView& observation, const agents::ObservationLayout& layout,
                              const std::string& name, std::vector<float>& scratch) {
  if (!observation.data) throw std::invalid_argument("policy " + name + " needs observations, but none are built");
  return torch::from_blob(const_cast<float*>(observation.contiguous(scratch)),
                          {1, layout.channels, layout.size, layout.size}, torch::kFloat32);
}

// A batch of one network input, written into `buffer`.
inline torch::Tensor input_batch(const agents::ObservationView& observation, const learn::InputSpec& spec,
                                 std::vector<float>& buffer, const std::string& name) {
  if (!observation.data) throw std::invalid_argument("policy " + name + " needs observations, but none are built");
  buffer.resize(spec.floats());
  spec.write(observation, buffer.data());
  return torch::from_blob(buffer.data(), learn::batch_shape({1}, spec), torch::kFloat32);
}

// The most likely action (ties to the lowest).
inline int argmax_action(const torch::Tensor& logits) {
  return static_cast<int>(logits.reshape({core::kActionCount}).argmax().item<std::int64_t>());
}

// A PPO or MAPPO checkpoint's actor (UAV k's own for independent PPO):
// actions drawn from it, or its most likely one (`torch-argmax:`).
class ActorPolicy final : public Policy {
 public:
  ActorPolicy(learn::Actor actor, std::string path, const learn::InputSpec& input, bool argmax = false)
      : actor_(std::move(actor)), path_(std::move(path)), input_(input), argmax_(argmax) {
    actor_->eval();
  }
  std::string name() const override { return (argmax_ ? "torch-argmax:" : "torch:") + path_; }
  void reset(std::uint64_t seed) override { rng_.reseed(seed); }
  int act(const agents::ObservationView& observation) override {
    torch::NoGradGuard no_grad;
    const auto logits = actor_->forward(input_batch(observation, input_, buffer_, name()));
    return argmax_ ? argmax_action(logits) : sample_action(logits, rng_);
  }

 private:
  learn::Actor actor_;
  std::string path_;
  learn::InputSpec input_;
  bool argmax_;
  core::Rng rng_;
  std::vector<float> buffer_;
};

}  // namespace swarm::policies
