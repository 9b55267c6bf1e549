#pragma once
// The arithmetic of PPO and MAPPO (docs/learning.md), as pure functions so
// that tests check them on hand-worked values.
#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "policies/train.hpp"

namespace swarm::policies::learn {

// Generalised advantage estimation over `steps` × `columns` samples stored
// row-major (index t·columns + n). dones[t·columns + n] is 1 when the episode
// of column n ended with step t: nothing is bootstrapped across it.
// last_values[n] bootstraps the step after the last.
struct Advantages {
  std::vector<double> advantages;
  std::vector<double> returns;  // advantages + values: the critic's targets
};
Advantages compute_gae(const std::vector<double>& rewards, const std::vector<double>& values,
                       const std::vector<std::uint8_t>& dones, const std::vector<double>& last_values, int steps,
                       int columns, double gamma, double lambda);

// (a − mean) / (std + 1e-8), with the population standard deviation.
torch::Tensor normalise_advantages(const torch::Tensor& advantages);

// The clipped surrogate (to be minimised: −mean min(ρA, clip(ρ, 1−ε, 1+ε)A))
// and the mean entropy of the action distributions.
struct PolicyTerms {
  torch::Tensor surrogate_loss;
  torch::Tensor entropy;
  double clip_fraction = 0.0;  // share of samples where the clip was active
  double approx_kl = 0.0;      // mean of (ρ − 1) − log ρ
};
PolicyTerms policy_terms(const torch::Tensor& logits, const torch::Tensor& actions, const torch::Tensor& old_log_probs,
                         const torch::Tensor& advantages, double clip);

// mean (V − R)².
torch::Tensor value_loss(const torch::Tensor& values, const torch::Tensor& returns);

// surrogate + value_coef · value − entropy_coef · entropy.
torch::Tensor total_loss(const PolicyTerms& policy, const torch::Tensor& value, double value_coef, double entropy_coef);

// Scales the gradients of `parameters` so that their joint L2 norm is at most
// max_norm; returns the norm before clipping.
double clip_gradients(const std::vector<torch::Tensor>& parameters, double max_norm);

// --lr-anneal: sets the optimiser's rate to learning_rate falling linearly to 0
// at lr_anneal_steps env steps; leaves it alone when the run does not anneal.
void anneal_learning_rate(torch::optim::Adam& adam, const Hyperparameters& hyper, long long env_steps);

// --entropy-anneal: entropy_coef falling linearly to 0 at entropy_anneal_steps
// env steps; entropy_coef itself when the run does not anneal it.
double entropy_coef_at(const Hyperparameters& hyper, long long env_steps);

// Behaviour cloning: mean −log π(a) of the teacher's actions.
torch::Tensor imitation_loss(const torch::Tensor& logits, const torch::Tensor& teacher_actions);

// log π(a) of the actions under the logits, [B, 5] and [B] → [B].
torch::Tensor log_probs(const torch::Tensor& logits, const torch::Tensor& actions);

}  // namespace swarm::policies::learn
