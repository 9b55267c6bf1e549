// PPO and MAPPO on vectorised in-process environments (docs/learning.md).
#include <atomic>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numeric>
#include <stdexcept>

#include "core/rng.hpp"
#include "policies/actor_policy.hpp"
#include "policies/checkpoint.hpp"
#include "policies/greedy_policy.hpp"
#include "policies/learner.hpp"
#include "policies/networks.hpp"
#include "policies/ppo.hpp"
#include "policies/train.hpp"
#include "policies/vector_env.hpp"
#include "sim/env.hpp"

namespace swarm::policies {

const char* const kAlgorithms = "ppo, mappo, qmix";

namespace {
std::atomic<bool> g_stop{false};
}

void request_stop() noexcept { g_stop.store(true); }

namespace learn {

bool stop_requested() noexcept { return g_stop.load(); }

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

torch::Tensor to_tensor(const std::vector<double>& values) {
  return torch::tensor(std::vector<float>(values.begin(), values.end()), torch::kFloat32);
}

struct UpdateStats {
  double policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0, grad_norm = 0;
  int minibatches = 0;
  void add(const PolicyTerms& p, const torch::Tensor& v, double norm) {
    policy_loss += p.surrogate_loss.item<double>();
    value_loss += v.item<double>();
    entropy += p.entropy.item<double>();
    approx_kl += p.approx_kl;
    clip_fraction += p.clip_fraction;
    grad_norm += norm;
    ++minibatches;
  }
  double mean(double sum) const { return minibatches ? sum / minibatches : 0.0; }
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
    return "policy_loss,value_loss,entropy,approx_kl,clip_fraction,grad_norm";
  }
  std::string csv_values() const override;
  const VectorEnv& envs() const override { return *envs_; }

 private:
  bool collect();
  void update();
  void update_group(int group, const torch::Tensor& advantages, const torch::Tensor& returns, core::Rng& rng);
  bool imitating_now() const { return meta_.env_steps < hyper_.imitation_steps; }

  Hyperparameters hyper_;
  CheckpointMeta& meta_ = meta;
  EncoderSpec spec_;
  std::unique_ptr<ActorCriticSet> nets_;
  std::vector<std::unique_ptr<torch::optim::Adam>> optimizers_;
  std::unique_ptr<VectorEnv> envs_;
  int steps_ = 0, env_count_ = 0, uavs_ = 0;
  torch::Tensor observations_;  // [T, E, K, C, L, L]
  torch::Tensor bootstrap_;     // [E, K, C, L, L]: the observations after the last step
  std::vector<std::int64_t> actions_;  // [T, E, K]
  std::vector<float> log_probs_;       // [T, E, K]
  std::vector<double> values_;         // [T, E] (MAPPO) or [T, E, K] (PPO)
  std::vector<double> rewards_;        // [T, E], scaled
  std::vector<std::uint8_t> dones_;    // [T, E]
  std::vector<double> last_values_;
  UpdateStats stats_;
  std::vector<GreedyPolicy> teachers_;  // one per UAV, for imitation
};

PpoLearner::PpoLearner(const TrainOptions& options) {
  spec_.kind = parse_encoder(options.encoder);
  spec_.layout = agents::ObservationLayout::make(options.scenario.grid_size, options.scenario.features);
  uavs_ = options.scenario.uav_count;
  torch::serialize::InputArchive archive;
  meta_ = start_or_resume(options, describe(options.algorithm, options.encoder, options.scenario), archive);
  hyper_ = meta_.hyper;  // a resumed run keeps its own settings
  torch::manual_seed(meta_.seed);
  nets_ = std::make_unique<ActorCriticSet>(meta_.algorithm, spec_, uavs_);
  if (options.resume) nets_->load(archive);
  torch::serialize::InputArchive initial;
  if (open_init(options, meta_, initial)) nets_->load(initial);  // a fresh optimiser and counters
  for (int g = 0; g < nets_->groups(); ++g) {
    optimizers_.push_back(std::make_unique<torch::optim::Adam>(
        nets_->parameters(g), torch::optim::AdamOptions(hyper_.learning_rate).eps(1e-5)));
    if (!options.resume) continue;
    torch::serialize::InputArchive state;
    archive.read("optimizer_" + std::to_string(g), state);
    optimizers_.back()->load(state);
  }
  steps_ = hyper_.rollout;
  env_count_ = meta_.envs;
  const std::int64_t c = spec_.layout.channels, l = spec_.layout.size;
  observations_ = torch::zeros({steps_, env_count_, uavs_, c, l, l});
  bootstrap_ = torch::zeros({env_count_, uavs_, c, l, l});
  const std::size_t samples = static_cast<std::size_t>(steps_) * env_count_;
  actions_.resize(samples * uavs_);
  log_probs_.resize(samples * uavs_);
  values_.resize(nets_->shared() ? samples : samples * uavs_);
  rewards_.resize(samples);
  dones_.resize(samples);
  envs_ = std::make_unique<VectorEnv>(options.scenario, env_count_, meta_.seed, meta_.started, meta_.episodes);
  if (hyper_.imitation_steps > 0) {
    if (!options.scenario.features.belief_obs)
      throw std::invalid_argument("--imitate follows greedy, which reads the belief channels; features.belief_obs is off");
    teachers_.assign(static_cast<std::size_t>(uavs_), GreedyPolicy(options.scenario.sensor.radius));
  }
}

void PpoLearner::save(torch::serialize::OutputArchive& archive) {
  nets_->save(archive);
  for (int g = 0; g < nets_->groups(); ++g) {
    torch::serialize::OutputArchive state;
    optimizers_[g]->save(state);
    archive.write("optimizer_" + std::to_string(g), state);
  }
}

std::string PpoLearner::csv_values() const {
  char line[256];
  std::snprintf(line, sizeof line, "%.6g,%.6g,%.6g,%.6g,%.4f,%.6g", stats_.mean(stats_.policy_loss),
                stats_.mean(stats_.value_loss), stats_.mean(stats_.entropy), stats_.mean(stats_.approx_kl),
                stats_.mean(stats_.clip_fraction), stats_.mean(stats_.grad_norm));
  return line;
}

bool PpoLearner::collect() {
  torch::NoGradGuard no_grad;
  core::Rng rng(core::derive_seed(meta_.seed, core::Stream::kPolicy, static_cast<std::uint64_t>(meta_.updates)));
  const std::int64_t c = spec_.layout.channels, l = spec_.layout.size;
  const int agents = env_count_ * uavs_;
  std::vector<int> joint(static_cast<std::size_t>(uavs_));
  // Imitation: the first imitation_steps follow greedy, the actor learns its choices.
  const bool imitating = imitating_now();
  for (std::size_t k = 0; k < teachers_.size(); ++k)
    teachers_[k].reset(core::derive_seed(meta_.seed ^ 0x544541434845ULL, core::Stream::kPolicy, meta_.updates * 64 + k));
  for (int t = 0; t < steps_ + 1; ++t) {
    auto current = t < steps_ ? observations_[t] : bootstrap_;
    envs_->write_observations(current.data_ptr<float>());
    torch::Tensor values;
    if (nets_->shared()) {
      values = nets_->central->forward(current);
    } else {
      std::vector<torch::Tensor> columns;
      for (int k = 0; k < uavs_; ++k) columns.push_back(nets_->critics[k]->forward(current.select(1, k)));
      values = torch::stack(columns, 1);
    }
    values = values.contiguous();
    const float* v = values.data_ptr<float>();
    if (t == steps_) {
      last_values_.assign(v, v + values.numel());
      break;
    }
    std::copy(v, v + values.numel(), values_.begin() + static_cast<std::ptrdiff_t>(t) * values.numel());
    torch::Tensor logits;
    if (nets_->shared()) {
      logits = nets_->actors[0]->forward(current.view({agents, c, l, l}));
    } else {
      std::vector<torch::Tensor> rows;
      for (int k = 0; k < uavs_; ++k) rows.push_back(nets_->actors[k]->forward(current.select(1, k)));
      logits = torch::stack(rows, 1).view({agents, core::kActionCount});
    }
    const auto log_p = torch::log_softmax(logits, 1).contiguous();
    const auto p = log_p.exp().contiguous();
    const float* lp = log_p.data_ptr<float>();
    const float* pp = p.data_ptr<float>();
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

void PpoLearner::update() {
  core::Rng rng(core::derive_seed(meta_.seed ^ 0x5348554646ULL, core::Stream::kPolicy,
                                  static_cast<std::uint64_t>(meta_.updates)));
  stats_ = {};
  if (nets_->shared()) {
    // One critic value per joint step; every UAV of a step shares its advantage.
    const auto gae = compute_gae(rewards_, values_, dones_, last_values_, steps_, env_count_, hyper_.gamma,
                                 hyper_.gae_lambda);
    update_group(0, normalise_advantages(to_tensor(gae.advantages)), to_tensor(gae.returns), rng);
    return;
  }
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
  const auto advantages = to_tensor(gae.advantages).view({steps_ * env_count_, uavs_});
  const auto returns = to_tensor(gae.returns).view({steps_ * env_count_, uavs_});
  for (int k = 0; k < uavs_; ++k)
    update_group(k, normalise_advantages(advantages.select(1, k).contiguous()), returns.select(1, k).contiguous(), rng);
}

// Epochs of minibatch steps for one optimiser. MAPPO (group 0 of a shared
// set): minibatches of joint steps, the actor on every UAV of each, the
// central critic on their stacked observations. PPO: UAV `group` alone.
void PpoLearner::update_group(int group, const torch::Tensor& advantages, const torch::Tensor& returns, core::Rng& rng) {
  const std::int64_t c = spec_.layout.channels, l = spec_.layout.size;
  const std::int64_t samples = static_cast<std::int64_t>(steps_) * env_count_;
  const auto joint = observations_.view({samples, uavs_, c, l, l});
  const auto all_actions = torch::tensor(actions_, torch::kInt64).view({samples, uavs_});
  const auto all_log_probs = torch::tensor(log_probs_, torch::kFloat32).view({samples, uavs_});
  auto& optimizer = *optimizers_[group];
  const auto parameters = nets_->parameters(group);
  const bool shared = nets_->shared();
  const bool imitating = imitating_now();
  for (int epoch = 0; epoch < hyper_.epochs; ++epoch) {
    const auto order = shuffled(samples, rng);
    for (std::int64_t start = 0; start < samples; start += hyper_.batch) {
      const std::int64_t end = std::min<std::int64_t>(start + hyper_.batch, samples);
      const auto index = torch::tensor(std::vector<std::int64_t>(order.begin() + start, order.begin() + end), torch::kInt64);
      const std::int64_t b = end - start;
      torch::Tensor logits, actions, old_log_probs, adv, value;
      if (shared) {
        const auto obs = joint.index_select(0, index);
        logits = nets_->actors[0]->forward(obs.view({b * uavs_, c, l, l}));
        actions = all_actions.index_select(0, index).view({-1});
        old_log_probs = all_log_probs.index_select(0, index).view({-1});
        adv = advantages.index_select(0, index).unsqueeze(1).expand({b, uavs_}).reshape({-1});
        value = value_loss(nets_->central->forward(obs), returns.index_select(0, index));
      } else {
        const auto obs = joint.index_select(0, index).select(1, group);
        logits = nets_->actors[group]->forward(obs);
        actions = all_actions.index_select(0, index).select(1, group);
        old_log_probs = all_log_probs.index_select(0, index).select(1, group);
        adv = advantages.index_select(0, index);
        value = value_loss(nets_->critics[group]->forward(obs), returns.index_select(0, index));
      }
      PolicyTerms terms = policy_terms(logits, actions, old_log_probs, adv, hyper_.clip);
      if (imitating) terms.surrogate_loss = imitation_loss(logits, actions);
      const auto loss = total_loss(terms, value, hyper_.value_coef, hyper_.entropy_coef);
      optimizer.zero_grad();
      loss.backward();
      const double norm = clip_gradients(parameters, hyper_.max_grad_norm);
      optimizer.step();
      stats_.add(terms, value, norm);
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
  std::string differences = misfit(saved, options.scenario);
  note_kind_differences(differences, saved, wanted);
  if (!differences.empty()) throw std::invalid_argument("--init: " + path + " does not fit this run: " + differences);
  return true;
}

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
  std::string differences = misfit(saved, options.scenario);
  note_kind_differences(differences, saved, wanted);
  if (!differences.empty()) throw std::invalid_argument("--resume: " + latest + " does not fit this run: " + differences);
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
      << " lr=" << h.learning_rate << " gamma=" << h.gamma << " entropy_coef=" << h.entropy_coef
      << " imitation_steps=" << h.imitation_steps << " rollout=" << h.rollout << " epochs=" << h.epochs << " batch=" << h.batch
      << " from_step=" << meta.env_steps << (meta.init.empty() ? "" : " init=" + meta.init) << "\n";
}

TrainResult run_training(Learner& learner, const TrainOptions& options, const ProgressCallback& progress) {
  const fs::path out(options.out);
  fs::create_directories(out);
  const fs::path csv_path = out / "metrics.csv";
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
    std::snprintf(row, sizeof row, "%lld,%lld,%lld,%.1f,%.6g,%.2f,%.3f,%.1f,%d,", meta.updates, meta.env_steps,
                  meta.episodes, meta.seconds, p.steps_per_second, p.mean_return, p.success_rate, p.mean_length,
                  p.recent);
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
  return result;
}

}  // namespace

std::unique_ptr<Learner> make_ppo_learner(const TrainOptions& options) { return std::make_unique<PpoLearner>(options); }

}  // namespace learn

TrainResult train(const TrainOptions& options, const ProgressCallback& progress) {
  g_stop.store(false);
  learn::configure_cpu(options.threads);
  std::unique_ptr<learn::Learner> learner;
  if (options.algorithm == "ppo" || options.algorithm == "mappo") learner = learn::make_ppo_learner(options);
  else if (options.algorithm == "qmix") learner = learn::make_qmix_learner(options);
  else throw std::invalid_argument("unknown algorithm '" + options.algorithm + "'; allowed: " + kAlgorithms);
  return learn::run_training(*learner, options, progress);
}

}  // namespace swarm::policies
