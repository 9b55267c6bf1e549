#include "policies/ppo.hpp"

#include <algorithm>
#include <stdexcept>

namespace swarm::policies::learn {

Advantages compute_gae(const std::vector<double>& rewards, const std::vector<double>& values,
                       const std::vector<std::uint8_t>& dones, const std::vector<double>& last_values, int steps,
                       int columns, double gamma, double lambda) {
  const auto count = static_cast<std::size_t>(steps) * columns;
  if (rewards.size() != count || values.size() != count || dones.size() != count ||
      last_values.size() != static_cast<std::size_t>(columns))
    throw std::invalid_argument("compute_gae: rewards, values and dones need steps × columns entries, last_values columns");
  Advantages out{std::vector<double>(count), std::vector<double>(count)};
  for (int n = 0; n < columns; ++n) {
    double next_value = last_values[n];
    double running = 0.0;
    for (int t = steps - 1; t >= 0; --t) {
      const std::size_t i = static_cast<std::size_t>(t) * columns + n;
      const double continues = dones[i] ? 0.0 : 1.0;
      const double delta = rewards[i] + gamma * next_value * continues - values[i];
      running = delta + gamma * lambda * continues * running;
      out.advantages[i] = running;
      out.returns[i] = running + values[i];
      next_value = values[i];
    }
  }
  return out;
}

torch::Tensor normalise_advantages(const torch::Tensor& advantages) {
  return (advantages - advantages.mean()) / (advantages.std(/*unbiased=*/false) + 1e-8);
}

torch::Tensor imitation_loss(const torch::Tensor& logits, const torch::Tensor& teacher_actions) {
  return -log_probs(logits, teacher_actions).mean();
}

torch::Tensor log_probs(const torch::Tensor& logits, const torch::Tensor& actions) {
  return torch::log_softmax(logits, 1).gather(1, actions.unsqueeze(1)).squeeze(1);
}

PolicyTerms policy_terms(const torch::Tensor& logits, const torch::Tensor& actions, const torch::Tensor& old_log_probs,
                         const torch::Tensor& advantages, double clip) {
  const auto log_p = torch::log_softmax(logits, 1);
  const auto new_log_probs = log_p.gather(1, actions.unsqueeze(1)).squeeze(1);
  const auto log_ratio = new_log_probs - old_log_probs;
  const auto ratio = log_ratio.exp();
  const auto unclipped = ratio * advantages;
  const auto clipped = ratio.clamp(1.0 - clip, 1.0 + clip) * advantages;
  PolicyTerms terms;
  terms.surrogate_loss = -torch::min(unclipped, clipped).mean();
  terms.entropy = -(log_p.exp() * log_p).sum(1).mean();
  torch::NoGradGuard no_grad;
  terms.clip_fraction = ((ratio - 1.0).abs() > clip).to(torch::kFloat64).mean().item<double>();
  terms.approx_kl = ((ratio - 1.0) - log_ratio).mean().item<double>();
  return terms;
}

torch::Tensor value_loss(const torch::Tensor& values, const torch::Tensor& returns) {
  return (values - returns).pow(2).mean();
}

torch::Tensor total_loss(const PolicyTerms& policy, const torch::Tensor& value, double value_coef, double entropy_coef) {
  return policy.surrogate_loss + value_coef * value - entropy_coef * policy.entropy;
}

double clip_gradients(const std::vector<torch::Tensor>& parameters, double max_norm) {
  return torch::nn::utils::clip_grad_norm_(parameters, max_norm);
}

namespace {
// `start` falling linearly to 0 at `end_steps` env steps, and 0 after; the
// shared shape of --lr-anneal and --entropy-anneal (end_steps > 0).
double linearly_to_zero(double start, long long end_steps, long long env_steps) {
  const double left = 1.0 - static_cast<double>(env_steps) / static_cast<double>(end_steps);
  return start * std::max(0.0, left);
}
}  // namespace

double entropy_coef_at(const Hyperparameters& hyper, long long env_steps) {
  if (hyper.entropy_anneal_steps <= 0) return hyper.entropy_coef;
  return linearly_to_zero(hyper.entropy_coef, hyper.entropy_anneal_steps, env_steps);
}

void anneal_learning_rate(torch::optim::Adam& adam, const Hyperparameters& hyper, long long env_steps) {
  if (hyper.lr_anneal_steps <= 0) return;
  const double rate = linearly_to_zero(hyper.learning_rate, hyper.lr_anneal_steps, env_steps);
  for (auto& group : adam.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(rate);
}

}  // namespace swarm::policies::learn
