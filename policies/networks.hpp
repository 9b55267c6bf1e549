#pragma once
// The learners' networks (docs/learning.md). Internal to policies/: this
// header pulls in libtorch, so only the learning sources include it.
//
// Every network reads one UAV's input as InputSpec describes it: the compact
// vector [B, D] (default) or the observation planes [B, C, L, L] in
// ObservationLayout's channel order (docs/model.md §6).
#include <torch/torch.h>

#include <string>

#include "agents/observation.hpp"
#include "core/scenario.hpp"
#include "policies/network_input.hpp"
#include "policies/train.hpp"

namespace swarm::policies::learn {

struct EncoderSpec {
  EncoderKind kind = EncoderKind::kCompact;
  agents::ObservationLayout layout;  // the observation planes (docs/model.md §6)
  // `compact`: the input's window radius and pooled side, the MLP's widths.
  int compact_window = 5;
  int compact_pooled = 8;
  int hidden = 128;
  int hidden2 = 64;
  bool time_left = true;  // off: the time-left scalar held at 1 (an ablation)
  // `window`: the CNN's window radius (side 2r+1) and pooled side.
  int window_radius = 7;
  int pooled = 10;

  InputSpec input() const { return make_input_spec(kind, layout, compact_window, compact_pooled, time_left); }
};

// The spec of `encoder` ("compact" | "window" | "paper") on a scenario's
// observations, with the compact sizes of `hyper`.
EncoderSpec make_encoder_spec(const std::string& encoder, const core::Scenario& scenario, const Hyperparameters& hyper);

// The shape of a batch of inputs: the leading dimensions, then one input's.
std::vector<std::int64_t> batch_shape(std::initializer_list<std::int64_t> lead, const InputSpec& input);

// One UAV's input [B, D] (compact) or [B, C, L, L] (planes) → [B, features()].
class EncoderImpl : public torch::nn::Module {
 public:
  explicit EncoderImpl(const EncoderSpec& spec);
  torch::Tensor forward(const torch::Tensor& observations);
  int features() const { return features_; }

  // The window of (C + 1) planes around each UAV: its observation planes and
  // an inside-the-grid mask, zero beyond the border. [B, C+1, 2r+1, 2r+1].
  torch::Tensor window(const torch::Tensor& observations) const;

 private:
  torch::Tensor forward_window(const torch::Tensor& observations);
  torch::Tensor forward_paper(const torch::Tensor& observations);

  EncoderSpec spec_;
  InputSpec input_;
  int features_ = 0;
  torch::nn::Sequential local_{nullptr}, global_{nullptr}, trunk_{nullptr};
};
TORCH_MODULE(Encoder);

// A policy head over an encoder: one UAV's input → [B, 5] logits.
class ActorImpl : public torch::nn::Module {
 public:
  explicit ActorImpl(const EncoderSpec& spec);
  torch::Tensor forward(const torch::Tensor& observations);

 private:
  Encoder encoder_{nullptr};
  torch::nn::Linear head_{nullptr};
};
TORCH_MODULE(Actor);

// A value head over one UAV's input (independent PPO) → [B].
class LocalCriticImpl : public torch::nn::Module {
 public:
  explicit LocalCriticImpl(const EncoderSpec& spec);
  torch::Tensor forward(const torch::Tensor& observations);

 private:
  Encoder encoder_{nullptr};
  torch::nn::Linear head_{nullptr};
};
TORCH_MODULE(LocalCritic);

// MAPPO's centralised critic over the stacked inputs of all K UAVs,
// [B, K, ...] → [B]. Compact: the global state, the K inputs side by side in
// UAV order, is encoded once per joint step by one MLP (K·D → hidden →
// hidden2 → 1). Planes: one encoder, shared over the UAVs, whose features are
// concatenated in UAV order before the value layers (K·F → 128 → 1).
class CentralCriticImpl : public torch::nn::Module {
 public:
  CentralCriticImpl(const EncoderSpec& spec, int uavs);
  torch::Tensor forward(const torch::Tensor& joint_inputs);
  int uavs() const { return uavs_; }
  bool per_uav_encoder() const { return !encoder_.is_empty(); }
  Encoder& encoder() { return encoder_; }
  torch::nn::Sequential& head() { return head_; }

 private:
  int uavs_;
  std::vector<std::int64_t> input_shape_;
  Encoder encoder_{nullptr};        // planes only
  torch::nn::Sequential head_{nullptr};
};
TORCH_MODULE(CentralCritic);

// The networks of one PPO or MAPPO run. Independent PPO: an actor and a local
// critic per UAV. MAPPO: one actor shared by every UAV and the central critic.
// Archive keys: "actor"/"critic" (MAPPO), "actor_k"/"critic_k" (PPO).
struct ActorCriticSet {
  ActorCriticSet(const std::string& algorithm, const EncoderSpec& spec, int uavs);
  bool shared() const { return !central.is_empty(); }
  Actor& actor(int uav) { return actors[shared() ? 0 : uav]; }
  // The actor's and the critic's parameters of a group (UAV k for PPO; the
  // one group of MAPPO).
  std::vector<torch::Tensor> actor_parameters(int group) const;
  std::vector<torch::Tensor> critic_parameters(int group) const;
  int groups() const { return static_cast<int>(actors.size()); }
  void save(torch::serialize::OutputArchive& archive) const;
  void save_actors(torch::serialize::OutputArchive& archive) const;
  void load_actors(torch::serialize::InputArchive& archive);
  void load(torch::serialize::InputArchive& archive);

  std::vector<Actor> actors;
  std::vector<LocalCritic> critics;  // PPO
  CentralCritic central{nullptr};    // MAPPO
};

// Module::load, then a check of what it loaded: libtorch's loader replaces
// each tensor with the file's, whatever its shape. Every parameter and buffer
// must come back with the shape and type it was built with, on the CPU,
// contiguous and inside its storage; else std::invalid_argument naming
// `name` and the first tensor that is not.
void load_checked(torch::nn::Module& module, torch::serialize::InputArchive& archive, const std::string& name);

// UAV `uav`'s actor alone from a PPO ("actor_<uav>") or MAPPO ("actor")
// archive, loaded with load_checked: what a policy needs, without building
// the critics (a MAPPO critic's size grows with the UAVs it was trained on).
Actor load_actor(torch::serialize::InputArchive& archive, const std::string& algorithm, const EncoderSpec& spec,
                 int uav);

// Sets libtorch's intra-op threads and, when libtorch runs on OpenBLAS, its
// own pool too: OpenBLAS otherwise starts a thread per core that spins in
// sched_yield between the small products of these networks. It also caps
// oneDNN, which runs libtorch's convolutions, at AVX2 kernels (unless
// DNNL_MAX_CPU_ISA is set already): oneDNN picks its kernels by the CPU's
// instruction set, and AVX2 and AVX-512 kernels sum in different orders, so a
// CNN encoder trained on one CPU would otherwise not give another's bits (its
// training diverges from the first update). Called before libtorch's first
// convolution, by training and by loading a policy.
void configure_cpu(int threads);

// For training: keeps freed tensors' memory in the heap, where glibc would
// unmap and fault it back in at every minibatch. Not for agents and other
// long-lived processes, whose freed memory this would keep resident.
void keep_freed_tensor_memory();

// 2 × the weights of a module's linear layers (its 2-D parameters): the FLOPs
// of one sample's forward pass through networks made of linear layers.
double linear_flops(const torch::nn::Module& module);

// Orthogonal weights with the given gain and zero biases, as PPO practice has it.
void orthogonal_init(torch::nn::Module& module, double gain);

}  // namespace swarm::policies::learn
