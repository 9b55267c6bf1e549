#pragma once
// QMIX (docs/learning.md): per-UAV utilities on the shared encoders, a
// monotonic mixer whose weights come from hypernetworks over the global state
// (every UAV's input, as MAPPO's critic sees it), target networks, and a
// replay of joint steps kept as network inputs.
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
#include "sim/env.hpp"

namespace swarm::policies::learn {

// Q_k(o_k, ·): the encoder's features and a one-hot of the UAV's id → 5
// utilities. Dueling: Q = V + A − mean_a A, from a value and an advantage head.
class UtilityImpl : public torch::nn::Module {
 public:
  UtilityImpl(const EncoderSpec& spec, int uavs, bool dueling = false);
  // inputs [B, input...], ids [B] (int64) → [B, 5]
  torch::Tensor forward(const torch::Tensor& inputs, const torch::Tensor& ids);
  int uavs() const { return uavs_; }

 private:
  int uavs_;
  Encoder encoder_{nullptr};
  torch::nn::Sequential trunk_{nullptr};
  torch::nn::Linear advantage_{nullptr}, value_{nullptr};  // value_ only when dueling
};
TORCH_MODULE(Utility);

// Q_tot = w2ᵀ elu(W1ᵀ q + b1) + b2 with W1 = |hyper_w1(s)|, w2 = |hyper_w2(s)|,
// so ∂Q_tot/∂Q_k ≥ 0 everywhere. s: the global state, encoded once per joint
// step: compact, the K inputs side by side through linear · ReLU (hidden);
// planes, each UAV's encoding by a shared encoder, side by side.
class MixerImpl : public torch::nn::Module {
 public:
  MixerImpl(const EncoderSpec& spec, int uavs, int hidden);
  // The global state of stacked inputs [B, K, input...] → [B, S].
  torch::Tensor state(const torch::Tensor& joint_inputs);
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
  Encoder encoder_{nullptr};                 // planes
  torch::nn::Sequential state_mlp_{nullptr};  // compact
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

// A finished episode as its world seed and joint actions: replaying them in
// the deterministic environment rebuilds every input and reward exactly.
struct StoredEpisode {
  std::uint64_t seed = 0;
  std::vector<std::uint8_t> actions;  // [length, K]
};

// One joint step as the learner needs it.
struct TransitionView {
  const float* inputs;          // [K, D] before the step
  const std::uint8_t* actions;  // [K]
  float reward;                 // scaled
  bool last;                    // the episode ended with this step
};

// QMIX's memory: the newest `capacity` joint steps, as network inputs, in a
// ring; whole episodes go in as they finish and the oldest steps go first.
// A transition is drawn uniformly among the stored steps. Checkpoints keep
// the episodes' seeds and actions (and where each one's kept part begins),
// from which load() rebuilds the inputs.
class TransitionReplay {
 public:
  TransitionReplay(int capacity, int uavs, std::size_t input_floats);
  // An episode of `length` steps: inputs [length, K, D], actions [length, K],
  // scaled rewards [length]. Its last step ends it.
  void add(StoredEpisode episode, const float* inputs, const float* rewards);
  int size() const { return size_; }
  int capacity() const { return capacity_; }
  std::size_t bytes() const;  // held in memory
  TransitionView at(int i) const;  // 0 = the oldest stored step
  // `count` indices drawn uniformly over the stored steps; `by_episode`: an
  // episode first, uniformly, then a step in it (the old rule, an ablation).
  std::vector<int> sample(int count, core::Rng& rng, bool by_episode = false) const;
  // The n-step piece of transition i: Σ_{j<n} γ^j r_{i+j} up to the
  // episode's end, whether it ended within those steps, and (when it did
  // not) the index of the step n on.
  struct NStep {
    double reward;
    bool done;
    int next;
  };
  NStep n_step(int i, int n, double gamma) const;

  // Bytes a replay of `capacity` steps would hold.
  static double estimate_bytes(long long capacity, int uavs, std::size_t input_floats);

  void save(torch::serialize::OutputArchive& archive) const;
  // Rebuilds the inputs by replaying the saved episodes in `env`.
  void load(torch::serialize::InputArchive& archive, sim::Env& env, const InputSpec& spec, double reward_scale);

 private:
  int slot(int i) const { return (head_ + i) % capacity_; }
  void evict_oldest();
  void drop_evicted_episodes();

  int capacity_, uavs_;
  std::size_t input_floats_;
  std::vector<float> inputs_;          // [capacity, K, D]
  std::vector<std::uint8_t> actions_;  // [capacity, K]
  std::vector<float> rewards_;
  std::vector<std::uint8_t> last_;
  int head_ = 0, size_ = 0;
  // The episodes with steps in the ring, oldest first, and how many of the
  // oldest one's first steps were already evicted.
  std::deque<StoredEpisode> episodes_;
  int evicted_of_oldest_ = 0;
};

// Refuses a replay whose memory would exceed half of this machine's, naming the estimate.
void check_replay_memory(long long capacity, int uavs, std::size_t input_floats);

// A QMIX checkpoint's utilities, loaded with load_checked; `path` names the
// file in the error when the archive has none.
Utility load_utility(torch::serialize::InputArchive& archive, const EncoderSpec& spec, int uavs, bool dueling,
                     const std::string& path);

// A QMIX checkpoint's utilities as UAV k's policy: the greedy action of
// Q_k(o_k, ·), ties to the lowest action.
std::unique_ptr<Policy> make_qmix_policy(torch::serialize::InputArchive& archive, const EncoderSpec& spec, int uavs,
                                         bool dueling, int uav, const std::string& path);

}  // namespace swarm::policies::learn
