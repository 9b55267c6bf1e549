#pragma once
// QMIX (docs/learning.md): per-UAV utilities on the shared encoders, a
// monotonic mixer whose weights come from hypernetworks over the global state
// (every UAV's observation, as MAPPO's critic sees it), target networks, and
// an episode replay that stores seeds and actions and rebuilds observations.
#include <torch/torch.h>

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/rng.hpp"
#include "policies/networks.hpp"
#include "policies/policy.hpp"
#include "policies/train.hpp"

namespace swarm::policies::learn {

// Q_k(o_k, ·): the encoder's features and a one-hot of the UAV's id → 5
// utilities. Dueling: Q = V + A − mean_a A, from a value and an advantage head.
class UtilityImpl : public torch::nn::Module {
 public:
  UtilityImpl(const EncoderSpec& spec, int uavs, bool dueling = false);
  // observations [B, C, L, L], ids [B] (int64) → [B, 5]
  torch::Tensor forward(const torch::Tensor& observations, const torch::Tensor& ids);
  int uavs() const { return uavs_; }

 private:
  int uavs_;
  Encoder encoder_{nullptr};
  torch::nn::Sequential trunk_{nullptr};
  torch::nn::Linear advantage_{nullptr}, value_{nullptr};  // value_ only when dueling
};
TORCH_MODULE(Utility);

// Q_tot = w2ᵀ elu(W1ᵀ q + b1) + b2 with W1 = |hyper_w1(s)|, w2 = |hyper_w2(s)|,
// so ∂Q_tot/∂Q_k ≥ 0 everywhere. s: the UAVs' encodings side by side.
class MixerImpl : public torch::nn::Module {
 public:
  MixerImpl(const EncoderSpec& spec, int uavs, int hidden);
  // The global state of stacked observations [B, K, C, L, L] → [B, S].
  torch::Tensor state(const torch::Tensor& joint_observations);
  // utilities [B, K], state [B, S] → [B]
  torch::Tensor mix(const torch::Tensor& utilities, const torch::Tensor& state);
  torch::Tensor forward(const torch::Tensor& utilities, const torch::Tensor& joint_observations) {
    return mix(utilities, state(joint_observations));
  }
  // The mixing weights W1 [B, K, H] and w2 [B, H, 1] for a state.
  std::pair<torch::Tensor, torch::Tensor> weights(const torch::Tensor& state);
  int state_size() const { return state_size_; }

 private:
  int uavs_, hidden_, state_size_;
  Encoder encoder_{nullptr};
  torch::nn::Linear hyper_w1_{nullptr}, hyper_b1_{nullptr}, hyper_w2_{nullptr};
  torch::nn::Sequential hyper_b2_{nullptr};
};
TORCH_MODULE(Mixer);

// y = r + γ (1 − done) Q_tot'(s'): the TD targets. With n-step returns r is
// the discounted reward of n steps, s' the state n steps on, γ stands for γ^n
// and done says the episode ended within those steps.
torch::Tensor td_targets(const torch::Tensor& rewards, const torch::Tensor& dones, const torch::Tensor& next_q_total,
                         double gamma);

// Each UAV's next-step utility for the target: the action is the argmax of the
// online utilities (double Q) or of the target's, valued by the target.
// [B, K, 5] × 2 → [B, K].
torch::Tensor next_utilities(const torch::Tensor& online_next, const torch::Tensor& target_next, bool double_q);

// ε after `env_steps` steps: linear from epsilon_start to epsilon_end over
// epsilon_steps, then constant.
double epsilon_at(const Hyperparameters& hyper, long long env_steps);

// Copies every parameter and buffer of `from` into `to` (same architecture).
void copy_parameters(const torch::nn::Module& from, torch::nn::Module& to);

// Whole episodes as their world seed and joint actions: replaying them in the
// deterministic environment rebuilds every observation and reward exactly.
struct StoredEpisode {
  std::uint64_t seed = 0;
  std::vector<std::uint8_t> actions;  // [length, K]
};

class EpisodeReplay {
 public:
  EpisodeReplay(int capacity, int uavs);
  void add(StoredEpisode episode);  // the oldest goes when full
  int size() const { return static_cast<int>(episodes_.size()); }
  int capacity() const { return capacity_; }
  int length(int i) const { return static_cast<int>(episodes_[i].actions.size()) / uavs_; }
  const StoredEpisode& at(int i) const { return episodes_[i]; }
  std::size_t bytes() const;
  // `count` transitions (episode, step): `episodes` distinct episodes drawn
  // uniformly (all of them when fewer are stored), then steps uniformly
  // within their lengths. Sorted by episode, then step.
  std::vector<std::pair<int, int>> sample(int episodes, int count, core::Rng& rng) const;

  void save(torch::serialize::OutputArchive& archive) const;
  void load(torch::serialize::InputArchive& archive);

 private:
  int capacity_, uavs_;
  std::deque<StoredEpisode> episodes_;
};

// A QMIX checkpoint's utilities as UAV k's policy: the greedy action of
// Q_k(o_k, ·), ties to the lowest action.
std::unique_ptr<Policy> make_qmix_policy(torch::serialize::InputArchive& archive, const EncoderSpec& spec, int uavs,
                                         bool dueling, int uav, const std::string& path);

}  // namespace swarm::policies::learn
