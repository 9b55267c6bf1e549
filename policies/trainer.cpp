// PPO and MAPPO on vectorised in-process environments (docs/learning.md).
#include <atomic>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <thread>

#include "core/rng.hpp"
#include "policies/actor_policy.hpp"
#include "policies/checkpoint.hpp"
#include "policies/coverage_greedy_policy.hpp"
#include "policies/learner.hpp"
#include "policies/metrics_csv.hpp"
#include "policies/networks.hpp"
#include "policies/ppo.hpp"
#include "policies/train.hpp"
#include "policies/vector_env.hpp"
#include "sim/env.hpp"

namespace swarm::policies {

namespace {
std::atomic<bool> g_stop{false};
}

void request_stop() noexcept { g_stop.store(true); }

Hyperparameters default_hyperparameters(const std::string& algorithm) {
  Hyperparameters h;
  if (algorithm == "ppo" || algorithm == "mappo") {
    // Minibatches of 64 joint steps at 5e-4 made MAPPO's success fall back
    // from 0.7 to 0.3–0.5 within 2M steps; 1,024 steps an update in 4
    // minibatches of 256 held 0.9 (docs/learning.md).
    h.rollout = 128;
    h.batch = 256;
    // The evidence reward pays ~+3 a step net of the step cost for as long as
    // an episode lasts, so at γ = 0.99 the discounted worth of going on
    // (~3 / (1 − γ) = 300) outbids the last target's 250: the learner is paid
    // to linger. At 0.9 (~30) finishing wins; MAPPO's length fell from ~168 to
    // ~154 (docs/learning.md, "Discount").
    h.gamma = 0.9;
  } else if (algorithm == "qmix") {
    h.max_grad_norm = 10.0;
    h.gamma = 0.95;
    h.dueling = true;
    // Minibatches of 256 (8 gradient steps an update instead of 32 of 64):
    // the same replay ratio, 1.4× the env steps/s, and a validation success of
    // 0.86–0.93 against 0.87 at the end of an annealed run (docs/learning.md).
    h.batch = 256;
  } else {
    throw std::invalid_argument("unknown algorithm '" + algorithm + "'; allowed: " + kAlgorithms);
  }
  return h;
}

namespace learn {

bool stop_requested() noexcept { return g_stop.load(); }

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

torch::Tensor to_tensor(const std::vector<double>& values) {
  return torch::tensor(std::vector<float>(values.begin(), values.end()), torch::kFloat32);
}

struct UpdateStats {
  double policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0, grad_norm = 0, value_grad_norm = 0;
  int actor_steps = 0, critic_steps = 0;
  void add_actor(const PolicyTerms& p, double norm) {
    policy_loss += p.surrogate_loss.item<double>();
    entropy += p.entropy.item<double>();
    approx_kl += p.approx_kl;
    clip_fraction += p.clip_fraction;
    grad_norm += norm;
    ++actor_steps;
  }
  void add_critic(const torch::Tensor& v, double norm) {
    value_loss += v.item<double>();
    value_grad_norm += norm;
    ++critic_steps;
  }
  void merge(const UpdateStats& o) {
    policy_loss += o.policy_loss, value_loss += o.value_loss, entropy += o.entropy, approx_kl += o.approx_kl;
    clip_fraction += o.clip_fraction, grad_norm += o.grad_norm, value_grad_norm += o.value_grad_norm;
    actor_steps += o.actor_steps, critic_steps += o.critic_steps;
  }
  static double mean(double sum, int n) { return n ? sum / n : 0.0; }
};

// One optimiser's share of an update: the actor or the critic of a group.
// Tasks share no parameters, so they run on any thread in any order and
// give the same result.
struct UpdateTask {
  int group;
  bool actor, critic;  // both with --joint-clip (an ablation: one clip over the two)
};

class PpoLearner final : public Learner {
 public:
  explicit PpoLearner(const TrainOptions& options);
  bool iterate() override {
    if (!collect()) return false;
    update();
    return true;
  }
  long long steps_per_iteration() const override { return static_cast<long long>(steps_) * env_count_; }
  void save(torch::serialize::OutputArchive& archive) override;
  std::string csv_header() const override {
    return "policy_loss,value_loss,entropy,approx_kl,clip_fraction,grad_norm,value_grad_norm";
  }
  std::string csv_values() const override;
  const VectorEnv& envs() const override { return *envs_; }
  double flops_per_env_step() const override;

 private:
  bool collect();
  void evaluate_values();
  void update();
  void run_task(const UpdateTask& task, const torch::Tensor& advantages, const torch::Tensor& returns,
                UpdateStats& stats, TrainTimes& times);
  bool imitating_now() const { return meta_.env_steps < hyper_.imitation_steps; }
  torch::optim::Adam& optimizer(int group, bool actor) { return *optimizers_[2 * group + (actor ? 0 : 1)]; }
  static std::string optimizer_key(int group, bool actor) {
    return std::string(actor ? "actor_optimizer_" : "critic_optimizer_") + std::to_string(group);
  }

  Hyperparameters hyper_;
  CheckpointMeta& meta_ = meta;
  EncoderSpec spec_;
  InputSpec input_;
  int threads_ = 1;
  std::unique_ptr<ActorCriticSet> nets_;
  // Per group, the actor's optimiser then the critic's (Adam is per
  // parameter, so this is the joint optimiser split in two).
  std::vector<std::unique_ptr<torch::optim::Adam>> optimizers_;
  std::unique_ptr<VectorEnv> envs_;
  int steps_ = 0, env_count_ = 0, uavs_ = 0;
  torch::Tensor inputs_;     // [T, E, K, input...]
  torch::Tensor bootstrap_;  // [E, K, input...]: the inputs after the last step
  std::vector<std::int64_t> actions_;  // [T, E, K]
  std::vector<float> log_probs_;       // [T, E, K]
  std::vector<double> values_;         // [T, E] (MAPPO) or [T, E, K] (PPO)
  std::vector<double> rewards_;        // [T, E], scaled
  std::vector<std::uint8_t> dones_;    // [T, E]
  std::vector<double> last_values_;
  UpdateStats stats_;
  std::vector<CoverageGreedyPolicy> teachers_;  // one per UAV, for imitation
};

PpoLearner::PpoLearner(const TrainOptions& options) {
  uavs_ = options.scenario.uav_count;
  threads_ = options.threads;
  torch::serialize::InputArchive archive;
  meta_ = start_or_resume(options, describe(options.algorithm, options.encoder, options.scenario), archive);
  hyper_ = meta_.hyper;  // a resumed run keeps its own settings
  spec_ = make_encoder_spec(meta_.encoder, options.scenario, hyper_);
  input_ = spec_.input();
  torch::manual_seed(meta_.seed);
  nets_ = std::make_unique<ActorCriticSet>(meta_.algorithm, spec_, uavs_);
  if (options.resume) nets_->load(archive);
  torch::serialize::InputArchive initial;
  if (open_init(options, meta_, initial)) nets_->load(initial);  // a fresh optimiser and counters
  for (int g = 0; g < nets_->groups(); ++g) {
    for (const bool actor : {true, false}) {
      const auto parameters = actor ? nets_->actor_parameters(g) : nets_->critic_parameters(g);
      optimizers_.push_back(
          std::make_unique<torch::optim::Adam>(parameters, torch::optim::AdamOptions(hyper_.learning_rate).eps(1e-5)));
      if (!options.resume) continue;
      torch::serialize::InputArchive state;
      if (!archive.try_read(optimizer_key(g, actor), state))
        throw std::invalid_argument("--resume: the checkpoint's optimiser state is of an older format (one optimiser "
                                    "for actor and critic); start a new run from its networks with --init");
      optimizers_.back()->load(state);
    }
  }
  steps_ = hyper_.rollout;
  env_count_ = meta_.envs;
  inputs_ = torch::zeros(batch_shape({steps_, env_count_, uavs_}, input_));
  bootstrap_ = torch::zeros(batch_shape({env_count_, uavs_}, input_));
  const std::size_t samples = static_cast<std::size_t>(steps_) * env_count_;
  actions_.resize(samples * uavs_);
  log_probs_.resize(samples * uavs_);
  values_.resize(nets_->shared() ? samples : samples * uavs_);
  rewards_.resize(samples);
  dones_.resize(samples);
  envs_ = std::make_unique<VectorEnv>(options.scenario, env_count_, meta_.seed, meta_.started, meta_.episodes);
  if (hyper_.imitation_steps > 0) {
    if (!options.scenario.features.belief_obs || options.scenario.observes_probability())
      throw std::invalid_argument("--imitate follows coverage-greedy, which reads the Dempster-Shafer belief channels; "
                                  "this scenario's UAVs observe none (features.belief_obs off, or a Bayesian map)");
    teachers_.assign(static_cast<std::size_t>(uavs_), CoverageGreedyPolicy(options.scenario.sensor.radius));
  }
}

void PpoLearner::save(torch::serialize::OutputArchive& archive) {
  nets_->save(archive);
  for (int g = 0; g < nets_->groups(); ++g)
    for (const bool actor : {true, false}) {
      torch::serialize::OutputArchive state;
      optimizer(g, actor).save(state);
      archive.write(optimizer_key(g, actor), state);
    }
}

std::string PpoLearner::csv_values() const {
  char line[256];
  const int a = stats_.actor_steps, c = stats_.critic_steps;
  std::snprintf(line, sizeof line, "%.6g,%.6g,%.6g,%.6g,%.4f,%.6g,%.6g", UpdateStats::mean(stats_.policy_loss, a),
                UpdateStats::mean(stats_.value_loss, c), UpdateStats::mean(stats_.entropy, a),
                UpdateStats::mean(stats_.approx_kl, a), UpdateStats::mean(stats_.clip_fraction, a),
                UpdateStats::mean(stats_.grad_norm, a), UpdateStats::mean(stats_.value_grad_norm, c));
  return line;
}

// Multiply-adds of the linear layers per sample, ×2 for FLOPs: the compact
// networks are all linear layers (the plane encoders are not counted).
double PpoLearner::flops_per_env_step() const {
  if (!input_.is_compact()) return 0.0;
  // Per joint step: the actor on each UAV (collection, then per epoch
  // forward and backward ≈ 3 forwards), the critic once per joint step
  // (MAPPO) or per UAV (PPO), likewise.
  const double actor = linear_flops(*nets_->actors[0]) * uavs_;
  const double critic = nets_->shared() ? linear_flops(*nets_->central) : linear_flops(*nets_->critics[0]) * uavs_;
  return actor * (1 + 3.0 * hyper_.epochs) + critic * (1 + 3.0 * hyper_.epochs);
}

// Collection: the actors act on every environment; the critics' values wait
// for evaluate_values(), one batched pass over the whole rollout.
bool PpoLearner::collect() {
  torch::NoGradGuard no_grad;
  core::Rng rng(core::derive_seed(meta_.seed, core::Stream::kPolicy, static_cast<std::uint64_t>(meta_.updates)));
  const int agents = env_count_ * uavs_;
  std::vector<int> joint(static_cast<std::size_t>(uavs_));
  // Imitation: the first imitation_steps follow coverage-greedy, the actor learns its choices.
  const bool imitating = imitating_now();
  for (std::size_t k = 0; k < teachers_.size(); ++k)
    teachers_[k].reset(core::derive_seed(meta_.seed ^ 0x544541434845ULL, core::Stream::kPolicy, meta_.updates * 64 + k));
  for (int t = 0; t < steps_ + 1; ++t) {
    auto current = t < steps_ ? inputs_[t] : bootstrap_;
    {
      PhaseTimer timer(times.collect_env);
      envs_->write_inputs(input_, current.data_ptr<float>());
    }
    if (t == steps_) break;
    torch::Tensor logits;
    {
      PhaseTimer timer(times.collect_inference);
      if (nets_->shared()) {
        logits = nets_->actors[0]->forward(current.view(batch_shape({agents}, input_)));
      } else {
        std::vector<torch::Tensor> rows;
        for (int k = 0; k < uavs_; ++k) rows.push_back(nets_->actors[k]->forward(current.select(1, k)));
        logits = torch::stack(rows, 1).view({agents, core::kActionCount});
      }
    }
    const auto log_p = torch::log_softmax(logits, 1).contiguous();
    const auto p = log_p.exp().contiguous();
    const float* lp = log_p.data_ptr<float>();
    const float* pp = p.data_ptr<float>();
    PhaseTimer timer(times.collect_env);
    for (int e = 0; e < env_count_; ++e) {
      for (int k = 0; k < uavs_; ++k) {
        const int i = e * uavs_ + k;
        const double u = rng.uniform();  // drawn while imitating too, so the stream does not depend on it
        const int a = imitating ? teachers_[k].act(envs_->env(e).observation(k)) : inverse_cdf(pp + i * core::kActionCount, u);
        joint[k] = a;
        const std::size_t at = static_cast<std::size_t>(t) * agents + i;
        actions_[at] = a;
        log_probs_[at] = lp[i * core::kActionCount + a];
      }
      const auto step = envs_->step(e, joint);
      rewards_[static_cast<std::size_t>(t) * env_count_ + e] = step.reward * hyper_.reward_scale;
      dones_[static_cast<std::size_t>(t) * env_count_ + e] = step.done ? 1 : 0;
    }
    if (stop_requested()) return false;
  }
  return true;
}

// The critics' values of every collected step and of the inputs after the last.
void PpoLearner::evaluate_values() {
  torch::NoGradGuard no_grad;
  PhaseTimer timer(times.collect_inference);
  const std::int64_t samples = static_cast<std::int64_t>(steps_) * env_count_;
  auto values_of = [&](const torch::Tensor& joint) {  // [N, K, input...] → [N] or [N, K]
    if (nets_->shared()) return nets_->central->forward(joint).contiguous();
    std::vector<torch::Tensor> columns;
    for (int k = 0; k < uavs_; ++k) columns.push_back(nets_->critics[k]->forward(joint.select(1, k)));
    return torch::stack(columns, 1).contiguous();
  };
  const auto values = values_of(inputs_.view(batch_shape({samples, uavs_}, input_)));
  const float* v = values.data_ptr<float>();
  values_.assign(v, v + values.numel());
  const auto last = values_of(bootstrap_);
  const float* l = last.data_ptr<float>();
  last_values_.assign(l, l + last.numel());
}

void PpoLearner::update() {
  evaluate_values();
  for (auto& adam : optimizers_) anneal_learning_rate(*adam, hyper_, meta_.env_steps);
  stats_ = {};
  torch::Tensor advantages, returns;  // [T·E, groups]
  if (nets_->shared()) {
    // One critic value per joint step; every UAV of a step shares its advantage.
    const auto gae = compute_gae(rewards_, values_, dones_, last_values_, steps_, env_count_, hyper_.gamma,
                                 hyper_.gae_lambda);
    advantages = normalise_advantages(to_tensor(gae.advantages)).unsqueeze(1);
    returns = to_tensor(gae.returns).unsqueeze(1);
  } else {
    // Independent learners: each UAV's own values, the team reward and dones.
    const int columns = env_count_ * uavs_;
    std::vector<double> rewards(values_.size());
    std::vector<std::uint8_t> dones(values_.size());
    for (int t = 0; t < steps_; ++t)
      for (int i = 0; i < columns; ++i) {
        rewards[static_cast<std::size_t>(t) * columns + i] = rewards_[static_cast<std::size_t>(t) * env_count_ + i / uavs_];
        dones[static_cast<std::size_t>(t) * columns + i] = dones_[static_cast<std::size_t>(t) * env_count_ + i / uavs_];
      }
    const auto gae = compute_gae(rewards, values_, dones, last_values_, steps_, columns, hyper_.gamma, hyper_.gae_lambda);
    const auto raw = to_tensor(gae.advantages).view({steps_ * env_count_, uavs_});
    std::vector<torch::Tensor> normalised;
    for (int k = 0; k < uavs_; ++k) normalised.push_back(normalise_advantages(raw.select(1, k).contiguous()));
    advantages = torch::stack(normalised, 1);
    returns = to_tensor(gae.returns).view({steps_ * env_count_, uavs_});
  }
  std::vector<UpdateTask> tasks;
  for (int g = 0; g < nets_->groups(); ++g) {
    if (hyper_.joint_clip) tasks.push_back({g, true, true});
    else tasks.push_back({g, true, false}), tasks.push_back({g, false, true});
  }
  // Tasks are dealt round-robin to the workers; each keeps its own stats and
  // times, merged in task order so the figures do not depend on the threads.
  std::vector<UpdateStats> task_stats(tasks.size());
  std::vector<TrainTimes> task_times(tasks.size());
  auto work = [&](std::size_t worker, std::size_t workers) {
    for (std::size_t i = worker; i < tasks.size(); i += workers)
      run_task(tasks[i], advantages.select(1, tasks[i].group).contiguous(),
               returns.select(1, tasks[i].group).contiguous(), task_stats[i], task_times[i]);
  };
  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(std::max(threads_, 1)), tasks.size());
  std::vector<std::thread> pool;
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work, w, workers);
  work(0, workers);
  for (auto& thread : pool) thread.join();
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    stats_.merge(task_stats[i]);
    times.add(task_times[i]);
  }
}

// Epochs of minibatch steps for one optimiser. MAPPO (group 0 of a shared
// set): minibatches of joint steps, the actor on every UAV of each, the
// central critic on their stacked inputs. PPO: UAV `group` alone. The actor
// and the critic of a group walk the same minibatches: the shuffle's stream
// depends on the update and the group only.
void PpoLearner::run_task(const UpdateTask& task, const torch::Tensor& advantages, const torch::Tensor& returns,
                          UpdateStats& stats, TrainTimes& task_times) {
  core::Rng rng(core::derive_seed(meta_.seed ^ 0x5348554646ULL, core::Stream::kPolicy,
                                  static_cast<std::uint64_t>(meta_.updates) * 64 + static_cast<std::uint64_t>(task.group)));
  const std::int64_t samples = static_cast<std::int64_t>(steps_) * env_count_;
  const auto joint = inputs_.view(batch_shape({samples, uavs_}, input_));
  const auto all_actions = torch::from_blob(actions_.data(), {samples, uavs_}, torch::kInt64);
  const auto all_log_probs = torch::from_blob(log_probs_.data(), {samples, uavs_}, torch::kFloat32);
  std::vector<torch::Tensor> parameters;
  if (task.actor) parameters = nets_->actor_parameters(task.group);
  if (task.critic) {
    const auto critic = nets_->critic_parameters(task.group);
    parameters.insert(parameters.end(), critic.begin(), critic.end());
  }
  const bool shared = nets_->shared();
  const bool imitating = imitating_now();
  const int g = task.group;
  const double entropy_coef = entropy_coef_at(hyper_, meta_.env_steps);
  for (int epoch = 0; epoch < hyper_.epochs; ++epoch) {
    const auto order = shuffled(samples, rng);
    for (std::int64_t start = 0; start < samples; start += hyper_.batch) {
      const std::int64_t end = std::min<std::int64_t>(start + hyper_.batch, samples);
      const auto index = torch::from_blob(const_cast<std::int64_t*>(order.data()) + start, {end - start}, torch::kInt64);
      const std::int64_t b = end - start;
      torch::Tensor loss = torch::zeros({});
      PolicyTerms terms;
      torch::Tensor value;
      {
        PhaseTimer timer(task_times.forward);
        const auto obs = joint.index_select(0, index);
        if (task.actor) {
          torch::Tensor logits, actions, old_log_probs, adv;
          if (shared) {
            logits = nets_->actors[0]->forward(obs.view(batch_shape({b * uavs_}, input_)));
            actions = all_actions.index_select(0, index).view({-1});
            old_log_probs = all_log_probs.index_select(0, index).view({-1});
            adv = advantages.index_select(0, index).unsqueeze(1).expand({b, uavs_}).reshape({-1});
          } else {
            logits = nets_->actors[g]->forward(obs.select(1, g));
            actions = all_actions.index_select(0, index).select(1, g);
            old_log_probs = all_log_probs.index_select(0, index).select(1, g);
            adv = advantages.index_select(0, index);
          }
          terms = policy_terms(logits, actions, old_log_probs, adv, hyper_.clip);
          if (imitating) terms.surrogate_loss = imitation_loss(logits, actions);
          loss = loss + terms.surrogate_loss - entropy_coef * terms.entropy;
        }
        if (task.critic) {
          const auto predicted = shared ? nets_->central->forward(obs) : nets_->critics[g]->forward(obs.select(1, g));
          value = value_loss(predicted, returns.index_select(0, index));
          loss = loss + hyper_.value_coef * value;
        }
      }
      {
        PhaseTimer timer(task_times.backward);
        if (task.actor) optimizer(g, true).zero_grad();
        if (task.critic) optimizer(g, false).zero_grad();
        loss.backward();
      }
      PhaseTimer timer(task_times.optimiser);
      // Clipped apart (a task is the actor or the critic): the critic's error
      // (targets of ~10) must not shrink the actor's step.
      const double norm = clip_gradients(parameters, hyper_.max_grad_norm);
      if (task.actor) optimizer(g, true).step(), stats.add_actor(terms, norm);
      if (task.critic) optimizer(g, false).step(), stats.add_critic(value, norm);
    }
  }
}

}  // namespace

// A permutation of 0..n-1 from our own stream, so that runs reproduce.
std::vector<std::int64_t> shuffled(std::int64_t n, core::Rng& rng) {
  std::vector<std::int64_t> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  for (std::int64_t i = n - 1; i > 0; --i) {
    const auto j = static_cast<std::int64_t>(rng.next() % static_cast<std::uint64_t>(i + 1));
    std::swap(order[i], order[j]);
  }
  return order;
}

namespace {
// Appends how `saved` differs from `wanted` in what the networks depend on.
void note_kind_differences(std::string& differences, const CheckpointMeta& saved, const CheckpointMeta& wanted) {
  auto compare = [&](const char* what, const std::string& theirs, const std::string& ours) {
    note_difference(differences, what, theirs, ours, "now");
  };
  compare("algorithm", saved.algorithm, wanted.algorithm);
  compare("encoder", saved.encoder, wanted.encoder);
  compare("features", saved.features, wanted.features);
  compare("UAVs", std::to_string(saved.uavs), std::to_string(wanted.uavs));
}
}  // namespace

bool open_init(const TrainOptions& options, const CheckpointMeta& wanted, torch::serialize::InputArchive& archive) {
  if (options.init.empty()) return false;
  const std::string path = checkpoint_file(options.init);
  if (!fs::exists(path)) throw std::invalid_argument("--init: no checkpoint at " + path);
  try {
    archive.load_from(path);
  } catch (const c10::Error&) {
    throw std::invalid_argument("--init: " + path + " is not a swarm checkpoint");
  }
  CheckpointMeta saved;
  if (!read_meta(archive, saved)) throw std::invalid_argument("--init: " + path + " is not a swarm checkpoint");
  if (saved.contents != "full")
    throw std::invalid_argument("--init: " + path + " holds a policy only (swarm export: no critic or optimiser); give "
                                "the full checkpoint it was exported from");
  std::string differences = misfit(saved, options.scenario);
  note_kind_differences(differences, saved, wanted);
  if (!differences.empty()) throw std::invalid_argument("--init: " + path + " does not fit this run: " + differences);
  return true;
}

namespace {

// --resume goes on with the run's own settings: a setting given that differs
// from the run's would be ignored, so it is refused.
void refuse_changed_settings(const TrainOptions& options, const CheckpointMeta& saved) {
  std::string differences;
  for (const auto& [flag, key] : options.given_settings) {
    std::string run, given;
    if (key == "envs") run = std::to_string(saved.envs), given = std::to_string(options.envs);
    else if (key == "seed") run = std::to_string(saved.seed), given = std::to_string(options.seed);
    else if (key == "encoder") run = saved.encoder, given = options.encoder;
    else run = hyperparameter_text(saved.hyper, key), given = hyperparameter_text(options.hyper, key);
    if (run != given) differences += (differences.empty() ? "" : "; ") + flag + " gives " + given + ", the run has " + run;
  }
  if (!differences.empty())
    throw std::invalid_argument("--resume goes on with the run's own settings (its run.txt), so these would be ignored: " +
                                differences + "; to change them, start a new run, e.g. with --init " + options.out);
}

}  // namespace

CheckpointMeta start_or_resume(const TrainOptions& options, const CheckpointMeta& wanted,
                               torch::serialize::InputArchive& archive) {
  const std::string latest = (fs::path(options.out) / "checkpoint.pt").string();
  if (options.resume && !options.init.empty())
    throw std::invalid_argument("--init starts a new run from a checkpoint's networks and --resume continues a run: "
                                "give one of them");
  if (!options.resume) {
    if (fs::exists(latest))
      throw std::invalid_argument(options.out + " already holds a run (checkpoint.pt); pass --resume to continue it or "
                                  "choose another --out");
    CheckpointMeta meta = wanted;
    meta.seed = options.seed;
    meta.envs = options.envs;
    meta.hyper = options.hyper;
    meta.init = options.init;
    if (meta.hyper.rollout < 1 || meta.hyper.epochs < 1 || meta.hyper.batch < 1)
      throw std::invalid_argument("rollout, epochs and batch must be at least 1");
    return meta;
  }
  if (!fs::exists(latest)) throw std::invalid_argument("--resume: no checkpoint at " + latest);
  archive.load_from(latest);
  CheckpointMeta saved;
  if (!read_meta(archive, saved)) throw std::invalid_argument(latest + " is not a swarm checkpoint");
  if (saved.contents != "full")
    throw std::invalid_argument("--resume: " + latest + " holds a policy only (swarm export); it cannot be resumed");
  if (saved.format < 2)
    throw std::invalid_argument("--resume: " + latest + " is of checkpoint format " + std::to_string(saved.format) +
                                ", whose optimiser state and replay this build does not continue; start a new run "
                                "from its networks with --init");
  std::string differences = misfit(saved, options.scenario);
  note_kind_differences(differences, saved, wanted);
  if (!differences.empty()) throw std::invalid_argument("--resume: " + latest + " does not fit this run: " + differences);
  refuse_changed_settings(options, saved);
  return saved;
}

namespace {

TrainProgress progress_of(const Learner& learner, long long total, double session_seconds, long long session_steps) {
  TrainProgress p;
  p.env_steps = learner.meta.env_steps;
  p.total_steps = total;
  p.episodes = learner.meta.episodes;
  p.steps_per_second = session_seconds > 0 ? static_cast<double>(session_steps) / session_seconds : 0.0;
  const auto& recent = learner.envs().recent();
  p.recent = static_cast<int>(recent.size());
  for (const auto& m : recent) {
    p.mean_return += m.episode_return / static_cast<double>(recent.size());
    p.success_rate += (m.success ? 1.0 : 0.0) / static_cast<double>(recent.size());
    p.mean_length += m.length / static_cast<double>(recent.size());
  }
  return p;
}

void save_checkpoint(Learner& learner, const std::string& path) {
  torch::serialize::OutputArchive archive;
  write_meta(archive, learner.meta);
  learner.save(archive);
  save_atomically(archive, path);
}

void log_start(const fs::path& out, const TrainOptions& options, const CheckpointMeta& meta) {
  std::ofstream run(out / "run.txt", std::ios::app);
  const std::time_t now = std::time(nullptr);
  char stamp[64];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
  const auto& h = meta.hyper;
  run << stamp << (options.resume ? " resume" : " start") << " algorithm=" << meta.algorithm
      << " encoder=" << meta.encoder << " scenario=" << meta.scenario << " features=" << meta.features
      << " seed=" << meta.seed << " envs=" << meta.envs << " steps=" << options.steps << " threads=" << options.threads
      << " lr=" << h.learning_rate << (h.lr_anneal_steps > 0 ? " lr_anneal_steps=" + std::to_string(h.lr_anneal_steps) : "")
      << " gamma=" << h.gamma << " hidden=" << h.hidden << "," << h.hidden2 << " rollout=" << h.rollout
      << " epochs=" << h.epochs << " batch=" << h.batch << " max_grad_norm=" << h.max_grad_norm
      << (h.no_time_left ? " no_time_left=1" : "");
  const Hyperparameters defaults;
  if (meta.encoder == "compact" &&
      (h.compact_window != defaults.compact_window || h.compact_pooled != defaults.compact_pooled))
    run << " window_radius=" << h.compact_window << " pooled=" << h.compact_pooled;
  if (meta.algorithm == "qmix")
    run << " epsilon=" << h.epsilon_start << "->" << h.epsilon_end << "/" << h.epsilon_steps
        << " replay=" << h.replay_capacity << " target_interval=" << h.target_interval << " n_step=" << h.n_step
        << " dueling=" << h.dueling << " double_q=" << h.double_q << " mixer_hidden=" << h.mixer_hidden
        << (h.replay_by_episode ? " replay_by_episode=1" : "");
  else
    run << " gae_lambda=" << h.gae_lambda << " entropy_coef=" << h.entropy_coef
        << (h.entropy_anneal_steps > 0 ? " entropy_anneal_steps=" + std::to_string(h.entropy_anneal_steps) : "")
        << " clip=" << h.clip
        << " value_coef=" << h.value_coef << " imitation_steps=" << h.imitation_steps
        << (h.joint_clip ? " joint_clip=1" : "");
  run << " from_step=" << meta.env_steps << (meta.init.empty() ? "" : " init=" + meta.init) << "\n";
}

TrainResult run_training(Learner& learner, const TrainOptions& options, const ProgressCallback& progress) {
  const fs::path out(options.out);
  fs::create_directories(out);
  const fs::path csv_path = out / "metrics.csv";
  // Resumed: the rows the interrupted run wrote past its last checkpoint are redone.
  drop_metrics_after(csv_path.string(), learner.meta.env_steps);
  const bool fresh_csv = !fs::exists(csv_path);
  std::ofstream csv(csv_path, std::ios::app);
  if (!csv) throw std::runtime_error("cannot write " + csv_path.string());
  if (fresh_csv)
    csv << "update,env_steps,episodes,wall_seconds,steps_per_second,mean_return,success_rate,mean_length,"
           "recent_episodes," << learner.csv_header() << "\n";
  log_start(out, options, learner.meta);
  auto& meta = learner.meta;
  const auto start = Clock::now();
  const double seconds_before = meta.seconds;
  const long long steps_before = meta.env_steps;
  const long long per_iteration = learner.steps_per_iteration();
  const long long interval = std::max(1LL, options.checkpoint_every);
  const std::string latest = (out / "checkpoint.pt").string();
  TrainResult result;
  while (meta.env_steps < options.steps) {
    if (!learner.iterate()) {
      result.interrupted = true;
      break;
    }
    meta.env_steps += per_iteration;
    meta.updates += 1;
    meta.episodes = learner.envs().finished();
    meta.started = learner.envs().started();
    const double session = std::chrono::duration<double>(Clock::now() - start).count();
    meta.seconds = seconds_before + session;
    const auto p = progress_of(learner, options.steps, session, meta.env_steps - steps_before);
    char row[256];
    std::snprintf(row, sizeof row, "%lld,%lld,%lld,%.1f,%.6g,", meta.updates, meta.env_steps, meta.episodes,
                  meta.seconds, p.steps_per_second);
    csv << row;
    // Blank, not 0, while no episode has finished: there is nothing to average yet.
    if (p.recent > 0)
      std::snprintf(row, sizeof row, "%.2f,%.3f,%.1f,%d,", p.mean_return, p.success_rate, p.mean_length, p.recent);
    else
      std::snprintf(row, sizeof row, ",,,0,");
    csv << row << learner.csv_values() << "\n" << std::flush;
    if (meta.env_steps / interval != (meta.env_steps - per_iteration) / interval) {
      char name[64];
      std::snprintf(name, sizeof name, "checkpoint-%09lld.pt", meta.env_steps);
      save_checkpoint(learner, (out / name).string());
      save_checkpoint(learner, latest);
    }
    if (progress) progress(p);
    if (stop_requested()) {
      result.interrupted = true;
      break;
    }
    if (options.time_limit > 0 && session >= options.time_limit) {
      result.out_of_time = true;
      break;
    }
  }
  save_checkpoint(learner, latest);
  result.env_steps = meta.env_steps;
  result.updates = meta.updates;
  result.checkpoint = latest;
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  result.times = learner.times;
  result.flops_per_env_step = learner.flops_per_env_step();
  return result;
}

}  // namespace

std::unique_ptr<Learner> make_ppo_learner(const TrainOptions& options) { return std::make_unique<PpoLearner>(options); }

}  // namespace learn

TrainResult train(const TrainOptions& options, const ProgressCallback& progress) {
  g_stop.store(false);
  learn::configure_cpu(1);  // intra-op threads made these small networks slower; the update has workers
  learn::keep_freed_tensor_memory();
  std::unique_ptr<learn::Learner> learner;
  if (options.algorithm == "ppo" || options.algorithm == "mappo") learner = learn::make_ppo_learner(options);
  else if (options.algorithm == "qmix") learner = learn::make_qmix_learner(options);
  else throw std::invalid_argument("unknown algorithm '" + options.algorithm + "'; allowed: " + kAlgorithms);
  return learn::run_training(*learner, options, progress);
}

}  // namespace swarm::policies
