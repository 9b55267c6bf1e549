#pragma once
// The learners' networks (docs/learning.md). Internal to policies/: this
// header pulls in libtorch, so only the learning sources include it.
//
// Every network reads observations as float32 [B, C, L, L] in
// ObservationLayout's channel order (MODEL.md §6).
#include <torch/torch.h>

#include <string>

#include "agents/observation.hpp"

namespace swarm::policies::learn {

enum class EncoderKind {
  kWindow,  // default: a full-resolution window around the UAV plus a pooled global map
  kPaper,   // the paper's CNN over the whole L×L observation
};
EncoderKind parse_encoder(const std::string& name);  // "window" | "paper"; throws std::invalid_argument
std::string encoder_name(EncoderKind kind);

struct EncoderSpec {
  EncoderKind kind = EncoderKind::kWindow;
  agents::ObservationLayout layout;
  int window_radius = 7;  // window side 2r+1, centred on the UAV's cell
  int pooled = 10;        // global map average-pooled to pooled × pooled
};

// [B, C, L, L] → [B, features()].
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
  int features_ = 0;
  torch::nn::Sequential local_{nullptr}, global_{nullptr}, trunk_{nullptr};
};
TORCH_MODULE(Encoder);

// A policy head over an encoder: [B, C, L, L] → [B, 5] logits.
class ActorImpl : public torch::nn::Module {
 public:
  explicit ActorImpl(const EncoderSpec& spec);
  torch::Tensor forward(const torch::Tensor& observations);

 private:
  Encoder encoder_{nullptr};
  torch::nn::Linear head_{nullptr};
};
TORCH_MODULE(Actor);

// A value head over one UAV's observation (independent PPO): [B, C, L, L] → [B].
class LocalCriticImpl : public torch::nn::Module {
 public:
  explicit LocalCriticImpl(const EncoderSpec& spec);
  torch::Tensor forward(const torch::Tensor& observations);

 private:
  Encoder encoder_{nullptr};
  torch::nn::Linear head_{nullptr};
};
TORCH_MODULE(LocalCritic);

// MAPPO's centralised critic: the stacked observations of all K UAVs,
// [B, K, C, L, L] → [B]. One encoder, shared over the UAVs, whose features are
// concatenated in UAV order before the value layers.
class CentralCriticImpl : public torch::nn::Module {
 public:
  CentralCriticImpl(const EncoderSpec& spec, int uavs);
  torch::Tensor forward(const torch::Tensor& joint_observations);
  int uavs() const { return uavs_; }
  Encoder& encoder() { return encoder_; }
  torch::nn::Sequential& head() { return head_; }

 private:
  int uavs_;
  Encoder encoder_{nullptr};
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
  // Every parameter UAV k's loss reaches (all of them for MAPPO).
  std::vector<torch::Tensor> parameters(int group) const;
  int groups() const { return static_cast<int>(actors.size()); }
  void save(torch::serialize::OutputArchive& archive) const;
  void load_actors(torch::serialize::InputArchive& archive);
  void load(torch::serialize::InputArchive& archive);

  std::vector<Actor> actors;
  std::vector<LocalCritic> critics;  // PPO
  CentralCritic central{nullptr};    // MAPPO
};

// Sets libtorch's intra-op threads and, when libtorch runs on OpenBLAS, its
// own pool too: OpenBLAS otherwise starts a thread per core that spins in
// sched_yield between the small products of these networks. Also keeps freed
// tensors' memory in the heap, where glibc would unmap and fault it back in.
void configure_cpu(int threads);

// Orthogonal weights with the given gain and zero biases, as PPO practice has it.
void orthogonal_init(torch::nn::Module& module, double gain);

}  // namespace swarm::policies::learn
