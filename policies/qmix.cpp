#include "policies/qmix.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include <unistd.h>

#include "policies/actor_policy.hpp"
#include "policies/learner.hpp"
#include "policies/ppo.hpp"
#include "sim/env.hpp"

namespace swarm::policies::learn {

namespace nn = torch::nn;

UtilityImpl::UtilityImpl(const EncoderSpec& spec, int uavs, bool dueling) : uavs_(uavs) {
  encoder_ = register_module("encoder", Encoder(spec));
  trunk_ = register_module("trunk", nn::Sequential(nn::Linear(encoder_->features() + uavs, 128), nn::ReLU()));
  advantage_ = register_module("head", nn::Linear(128, core::kActionCount));
  if (dueling) value_ = register_module("value", nn::Linear(128, 1));
  orthogonal_init(*this, std::sqrt(2.0));
}

torch::Tensor UtilityImpl::forward(const torch::Tensor& inputs, const torch::Tensor& ids) {
  const auto id = torch::one_hot(ids, uavs_).to(torch::kFloat32);
  const auto features = trunk_->forward(torch::cat({encoder_->forward(inputs), id}, 1));
  const auto advantage = advantage_->forward(features);
  if (value_.is_empty()) return advantage;
  return value_->forward(features) + advantage - advantage.mean(1, /*keepdim=*/true);
}

MixerImpl::MixerImpl(const EncoderSpec& spec, int uavs, int hidden) : uavs_(uavs), hidden_(hidden) {
  if (spec.kind == EncoderKind::kCompact) {
    const auto joint = static_cast<std::int64_t>(uavs * spec.input().floats());
    state_mlp_ = register_module("state_mlp", nn::Sequential(nn::Linear(joint, spec.hidden), nn::ReLU()));
    orthogonal_init(*state_mlp_, std::sqrt(2.0));
    state_size_ = spec.hidden;
  } else {
    encoder_ = register_module("encoder", Encoder(spec));
    state_size_ = uavs * encoder_->features();
  }
  hyper_w1_ = register_module("hyper_w1", nn::Linear(state_size_, uavs * hidden));
  hyper_b1_ = register_module("hyper_b1", nn::Linear(state_size_, hidden));
  hyper_w2_ = register_module("hyper_w2", nn::Linear(state_size_, hidden));
  hyper_b2_ = register_module("hyper_b2", nn::Sequential(nn::Linear(state_size_, hidden), nn::ReLU(), nn::Linear(hidden, 1)));
}

torch::Tensor MixerImpl::state(const torch::Tensor& joint_inputs) {
  if (joint_inputs.dim() < 3 || joint_inputs.size(1) != uavs_)
    throw std::invalid_argument("the mixer expects the stacked inputs [B, " + std::to_string(uavs_) + ", ...]");
  const std::int64_t batch = joint_inputs.size(0);
  if (!state_mlp_.is_empty()) return state_mlp_->forward(joint_inputs.reshape({batch, -1}));
  return encoder_->forward(joint_inputs.flatten(0, 1)).view({batch, -1});
}

std::pair<torch::Tensor, torch::Tensor> MixerImpl::weights(const torch::Tensor& state) {
  const std::int64_t batch = state.size(0);
  return {hyper_w1_->forward(state).abs().view({batch, uavs_, hidden_}),
          hyper_w2_->forward(state).abs().view({batch, hidden_, 1})};
}

torch::Tensor MixerImpl::mix(const torch::Tensor& utilities, const torch::Tensor& state) {
  const std::int64_t batch = utilities.size(0);
  const auto [w1, w2] = weights(state);
  const auto b1 = hyper_b1_->forward(state).view({batch, 1, hidden_});
  const auto hidden = torch::elu(torch::bmm(utilities.view({batch, 1, uavs_}), w1) + b1);
  return (torch::bmm(hidden, w2).view({batch}) + hyper_b2_->forward(state).view({batch}));
}

torch::Tensor td_targets(const torch::Tensor& rewards, const torch::Tensor& dones, const torch::Tensor& next_q_total,
                         double gamma) {
  return rewards + gamma * (1.0 - dones) * next_q_total;
}

torch::Tensor next_utilities(const torch::Tensor& online_next, const torch::Tensor& target_next, bool double_q) {
  const auto chosen = (double_q ? online_next : target_next).argmax(2, /*keepdim=*/true);
  return target_next.gather(2, chosen).squeeze(2);
}

double epsilon_at(const Hyperparameters& h, long long env_steps) {
  if (h.epsilon_steps <= 0 || env_steps >= h.epsilon_steps) return h.epsilon_end;
  const double progress = static_cast<double>(env_steps) / static_cast<double>(h.epsilon_steps);
  return h.epsilon_start + (h.epsilon_end - h.epsilon_start) * progress;
}

void copy_parameters(const nn::Module& from, nn::Module& to) {
  torch::NoGradGuard no_grad;
  const auto source = from.named_parameters();
  for (auto& item : to.named_parameters()) item.value().copy_(source[item.key()]);
  const auto source_buffers = from.named_buffers();
  for (auto& item : to.named_buffers()) item.value().copy_(source_buffers[item.key()]);
}

void check_replay_memory(long long capacity, int uavs, std::size_t input_floats) {
  const double bytes = TransitionReplay::estimate_bytes(capacity, uavs, input_floats);
  const double memory = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE));
  if (bytes > 0.5 * memory) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "--replay %lld steps would take %.1f GiB (%zu floats a UAV's input, %d UAVs), more than half of this "
                  "machine's %.1f GiB; give a smaller --replay",
                  capacity, bytes / (1 << 30), input_floats, uavs, memory / (1 << 30));
    throw std::invalid_argument(text);
  }
}

TransitionReplay::TransitionReplay(int capacity, int uavs, std::size_t input_floats)
    : capacity_(capacity), uavs_(uavs), input_floats_(input_floats) {
  if (capacity < 1) throw std::invalid_argument("the replay needs room for at least one step");
  const auto slots = static_cast<std::size_t>(capacity);
  inputs_.resize(slots * uavs * input_floats);
  actions_.resize(slots * uavs);
  rewards_.resize(slots);
  last_.resize(slots);
}

double TransitionReplay::estimate_bytes(long long capacity, int uavs, std::size_t input_floats) {
  return static_cast<double>(capacity) * (static_cast<double>(uavs) * (4.0 * static_cast<double>(input_floats) + 1.0) + 5.0);
}

std::size_t TransitionReplay::bytes() const {
  std::size_t total = sizeof(*this) + inputs_.capacity() * sizeof(float) + actions_.capacity() + rewards_.capacity() * 4 +
                      last_.capacity();
  for (const auto& e : episodes_) total += sizeof(e) + e.actions.capacity();
  return total;
}

void TransitionReplay::add(StoredEpisode episode, const float* inputs, const float* rewards) {
  const std::size_t k = static_cast<std::size_t>(uavs_);
  if (episode.actions.empty() || episode.actions.size() % k != 0)
    throw std::invalid_argument("a stored episode needs whole steps of " + std::to_string(uavs_) + " actions");
  const int length = static_cast<int>(episode.actions.size() / k);
  if (length > capacity_)
    throw std::invalid_argument("an episode of " + std::to_string(length) + " steps does not fit a replay of " +
                                std::to_string(capacity_) + " steps");
  const std::size_t per_step = k * input_floats_;
  for (int t = 0; t < length; ++t) {
    if (size_ == capacity_) evict_oldest();
    const auto at = static_cast<std::size_t>(slot(size_));
    std::copy(inputs + t * per_step, inputs + (t + 1) * per_step, inputs_.begin() + static_cast<std::ptrdiff_t>(at * per_step));
    std::copy(episode.actions.begin() + static_cast<std::ptrdiff_t>(t * k),
              episode.actions.begin() + static_cast<std::ptrdiff_t>((t + 1) * k),
              actions_.begin() + static_cast<std::ptrdiff_t>(at * k));
    rewards_[at] = rewards[t];
    last_[at] = t == length - 1 ? 1 : 0;
    ++size_;
  }
  episodes_.push_back(std::move(episode));
}

void TransitionReplay::evict_oldest() {
  head_ = (head_ + 1) % capacity_;
  --size_;
  ++evicted_of_oldest_;
  drop_evicted_episodes();
}

void TransitionReplay::drop_evicted_episodes() {
  while (!episodes_.empty() &&
         evicted_of_oldest_ >= static_cast<int>(episodes_.front().actions.size() / static_cast<std::size_t>(uavs_))) {
    evicted_of_oldest_ -= static_cast<int>(episodes_.front().actions.size() / static_cast<std::size_t>(uavs_));
    episodes_.pop_front();
  }
}

TransitionView TransitionReplay::at(int i) const {
  const auto s = static_cast<std::size_t>(slot(i));
  const std::size_t k = static_cast<std::size_t>(uavs_);
  return {inputs_.data() + s * k * input_floats_, actions_.data() + s * k, rewards_[s], last_[s] != 0};
}

std::vector<int> TransitionReplay::sample(int count, core::Rng& rng, bool by_episode) const {
  if (size_ == 0) throw std::logic_error("sampling an empty replay");
  std::vector<int> picks(static_cast<std::size_t>(count));
  if (!by_episode) {
    for (auto& i : picks) i = static_cast<int>(rng.next() % static_cast<std::uint64_t>(size_));
    return picks;
  }
  std::vector<int> first{0}, kept;  // each stored episode's first index and kept steps
  for (std::size_t e = 0; e < episodes_.size(); ++e) {
    const int length = static_cast<int>(episodes_[e].actions.size() / static_cast<std::size_t>(uavs_));
    kept.push_back(e == 0 ? length - evicted_of_oldest_ : length);
    first.push_back(first.back() + kept.back());
  }
  for (auto& i : picks) {
    const auto e = static_cast<std::size_t>(rng.next() % kept.size());
    i = first[e] + static_cast<int>(rng.next() % static_cast<std::uint64_t>(kept[e]));
  }
  return picks;
}

TransitionReplay::NStep TransitionReplay::n_step(int i, int n, double gamma) const {
  NStep piece{0.0, false, i};
  double discount = 1.0;
  for (int j = 0; j < n; ++j) {
    const auto s = static_cast<std::size_t>(slot(i + j));
    piece.reward += discount * rewards_[s];
    discount *= gamma;
    if (last_[s]) {
      piece.done = true;
      return piece;
    }
  }
  piece.next = i + n;  // stored: episodes go in whole, and a step is evicted only after all older ones
  return piece;
}

void TransitionReplay::save(torch::serialize::OutputArchive& archive) const {
  std::vector<std::int64_t> seeds, lengths;
  std::vector<std::uint8_t> actions;
  for (const auto& e : episodes_) {
    seeds.push_back(static_cast<std::int64_t>(e.seed));
    lengths.push_back(static_cast<std::int64_t>(e.actions.size()));
    actions.insert(actions.end(), e.actions.begin(), e.actions.end());
  }
  torch::serialize::OutputArchive replay;
  replay.write("seeds", torch::tensor(seeds, torch::kInt64));
  replay.write("lengths", torch::tensor(lengths, torch::kInt64));
  replay.write("actions", torch::from_blob(actions.data(), {static_cast<std::int64_t>(actions.size())}, torch::kUInt8).clone());
  replay.write("evicted_of_oldest", torch::tensor(std::vector<std::int64_t>{evicted_of_oldest_}, torch::kInt64));
  archive.write("transition_replay", replay);
}

void TransitionReplay::load(torch::serialize::InputArchive& archive, sim::Env& env, const InputSpec& spec,
                            double reward_scale) {
  torch::serialize::InputArchive replay;
  if (!archive.try_read("transition_replay", replay))
    throw std::invalid_argument("the checkpoint holds no transition replay (an older QMIX format); start a new run");
  torch::Tensor seeds, lengths, actions, evicted;
  replay.read("seeds", seeds);
  replay.read("lengths", lengths);
  replay.read("actions", actions);
  replay.read("evicted_of_oldest", evicted);
  head_ = size_ = 0;
  episodes_.clear();
  evicted_of_oldest_ = 0;
  const std::int64_t skip_first = evicted.numel() ? evicted[0].item<std::int64_t>() : 0;
  const auto* bytes = actions.data_ptr<std::uint8_t>();
  const std::size_t k = static_cast<std::size_t>(uavs_), per_step = k * spec.floats();
  std::int64_t at = 0;
  std::vector<int> joint(k);
  for (std::int64_t e = 0; e < seeds.numel(); ++e) {
    StoredEpisode episode{static_cast<std::uint64_t>(seeds[e].item<std::int64_t>()), {}};
    const auto n = lengths[e].item<std::int64_t>();
    episode.actions.assign(bytes + at, bytes + at + n);
    at += n;
    const int length = static_cast<int>(static_cast<std::size_t>(n) / k);
    std::vector<float> inputs(static_cast<std::size_t>(length) * per_step), rewards(static_cast<std::size_t>(length));
    env.reset(episode.seed);
    for (int t = 0; t < length; ++t) {
      write_uav_inputs(env, spec, inputs.data() + t * per_step);
      for (std::size_t u = 0; u < k; ++u) joint[u] = episode.actions[t * k + u];
      rewards[static_cast<std::size_t>(t)] = static_cast<float>(env.step(joint).reward * reward_scale);
    }
    add(std::move(episode), inputs.data(), rewards.data());
  }
  // The oldest episode's first steps had already gone: drop them again.
  while (evicted_of_oldest_ < skip_first && size_ > 0) evict_oldest();
}

namespace {

class QmixPolicy final : public Policy {
 public:
  QmixPolicy(Utility utility, int uav, std::string path, const InputSpec& input)
      : utility_(std::move(utility)), id_(torch::tensor({std::int64_t{uav}})), path_(std::move(path)), input_(input) {
    utility_->eval();
  }
  std::string name() const override { return "torch:" + path_; }
  void reset(std::uint64_t) override {}
  int act(const agents::ObservationView& observation) override {
    torch::NoGradGuard no_grad;
    const auto input = input_batch(observation, input_, buffer_, name());
    return static_cast<int>(utility_->forward(input, id_).argmax(1).item<std::int64_t>());
  }

 private:
  Utility utility_;
  torch::Tensor id_;
  std::string path_;
  InputSpec input_;
  std::vector<float> buffer_;
};

// The training batch gathered from the replay.
struct Batch {
  torch::Tensor inputs, next_inputs;  // [B, K, input...]
  torch::Tensor actions;              // [B, K] int64
  torch::Tensor rewards, dones;       // [B]: n-step discounted rewards, ended within n steps
};

class QmixLearner final : public Learner {
 public:
  explicit QmixLearner(const TrainOptions& options);
  bool iterate() override {
    if (!collect()) return false;
    learn();
    return true;
  }
  long long steps_per_iteration() const override { return static_cast<long long>(hyper_.rollout) * meta.envs; }
  void save(torch::serialize::OutputArchive& archive) override;
  std::string csv_header() const override { return "td_loss,q_total,epsilon,grad_norm,replay_steps,gradient_steps"; }
  std::string csv_values() const override;
  const VectorEnv& envs() const override { return *envs_; }
  double flops_per_env_step() const override;

 private:
  bool collect();
  void learn();
  void gather(const std::vector<int>& picks);
  void gradient_step();
  torch::Tensor all_ids(std::int64_t batch) const {
    return torch::arange(uavs_, torch::kInt64).repeat({batch});
  }
  // The networks a checkpoint holds, by their archive keys.
  std::vector<std::pair<const char*, nn::Module*>> networks() {
    return {{"utility", online_.get()}, {"mixer", mixer_.get()}, {"target_utility", target_.get()},
            {"target_mixer", target_mixer_.get()}};
  }
  void load_networks(torch::serialize::InputArchive& archive) {
    for (auto [name, module] : networks()) {
      torch::serialize::InputArchive sub;
      archive.read(name, sub);
      module->load(sub);
    }
  }
  void sync_targets() {
    copy_parameters(*online_, *target_);
    copy_parameters(*mixer_, *target_mixer_);
  }

  // Each environment's episode so far: its seed and actions, the inputs
  // before each step and the scaled rewards.
  struct Building {
    StoredEpisode episode;
    std::vector<float> inputs, rewards;
  };

  Hyperparameters hyper_;
  EncoderSpec spec_;
  InputSpec input_;
  int uavs_ = 0;
  Utility online_{nullptr}, target_{nullptr};
  Mixer mixer_{nullptr}, target_mixer_{nullptr};
  std::vector<torch::Tensor> parameters_;  // the online utilities' and mixer's: what the optimiser moves
  std::unique_ptr<torch::optim::Adam> optimizer_;
  std::unique_ptr<TransitionReplay> replay_;
  std::unique_ptr<VectorEnv> envs_;
  std::vector<Building> building_;
  Batch batch_;
  long long gradient_steps_ = 0;
  core::Rng rng_;
  double td_loss_ = 0, q_total_ = 0, grad_norm_ = 0;
};

QmixLearner::QmixLearner(const TrainOptions& options) {
  uavs_ = options.scenario.uav_count;
  torch::serialize::InputArchive archive;
  meta = start_or_resume(options, describe("qmix", options.encoder, options.scenario), archive);
  hyper_ = meta.hyper;
  spec_ = make_encoder_spec(meta.encoder, options.scenario, hyper_);
  input_ = spec_.input();
  if (hyper_.replay_capacity < options.scenario.horizon)
    throw std::invalid_argument("--replay " + std::to_string(hyper_.replay_capacity) +
                                " steps cannot hold one episode of the horizon (" +
                                std::to_string(options.scenario.horizon) + " steps)");
  check_replay_memory(hyper_.replay_capacity, uavs_, input_.floats());
  torch::manual_seed(meta.seed);
  online_ = Utility(spec_, uavs_, hyper_.dueling);
  target_ = Utility(spec_, uavs_, hyper_.dueling);
  mixer_ = Mixer(spec_, uavs_, hyper_.mixer_hidden);
  target_mixer_ = Mixer(spec_, uavs_, hyper_.mixer_hidden);
  parameters_ = online_->parameters();
  const auto mixing = mixer_->parameters();
  parameters_.insert(parameters_.end(), mixing.begin(), mixing.end());
  optimizer_ = std::make_unique<torch::optim::Adam>(parameters_, torch::optim::AdamOptions(hyper_.learning_rate).eps(1e-5));
  replay_ = std::make_unique<TransitionReplay>(hyper_.replay_capacity, uavs_, input_.floats());
  if (options.resume) {
    load_networks(archive);
    torch::serialize::InputArchive state;
    archive.read("optimizer", state);
    optimizer_->load(state);
    sim::Env rebuilder(options.scenario);
    replay_->load(archive, rebuilder, input_, hyper_.reward_scale);
    c10::IValue steps;
    archive.read("gradient_steps", steps);
    gradient_steps_ = steps.toInt();
  } else {
    torch::serialize::InputArchive initial;
    if (open_init(options, meta, initial)) load_networks(initial);  // a fresh optimiser, replay and counters
    sync_targets();
  }
  envs_ = std::make_unique<VectorEnv>(options.scenario, meta.envs, meta.seed, meta.started, meta.episodes);
  for (int e = 0; e < meta.envs; ++e) building_.push_back({{envs_->seed(e), {}}, {}, {}});
  const std::int64_t b = hyper_.batch;
  batch_.inputs = torch::zeros(batch_shape({b, uavs_}, input_));
  batch_.next_inputs = torch::zeros(batch_shape({b, uavs_}, input_));
  batch_.actions = torch::zeros({b, uavs_}, torch::kInt64);
  batch_.rewards = torch::zeros({b});
  batch_.dones = torch::zeros({b});
}

void QmixLearner::save(torch::serialize::OutputArchive& archive) {
  for (auto [name, module] : networks()) {
    torch::serialize::OutputArchive sub;
    module->save(sub);
    archive.write(name, sub);
  }
  torch::serialize::OutputArchive state;
  optimizer_->save(state);
  archive.write("optimizer", state);
  replay_->save(archive);
  archive.write("gradient_steps", c10::IValue(static_cast<std::int64_t>(gradient_steps_)));
}

std::string QmixLearner::csv_values() const {
  char line[256];
  std::snprintf(line, sizeof line, "%.6g,%.6g,%.4f,%.6g,%d,%lld", td_loss_, q_total_, epsilon_at(hyper_, meta.env_steps),
                grad_norm_, replay_->size(), gradient_steps_);
  return line;
}

// Linear layers' FLOPs (the compact networks are all linear). Per env step
// the utilities act on K inputs, and `epochs` transitions are learned from
// (epochs × rollout × envs / batch gradient steps of `batch` each): per
// transition the utilities and mixer forward and backward (≈ 3 forwards) on
// the step, and the online (double Q) and target utilities and the target
// mixer on the step n on.
double QmixLearner::flops_per_env_step() const {
  if (!input_.is_compact()) return 0.0;
  const double utility = linear_flops(*online_) * uavs_, mixer = linear_flops(*mixer_);
  const double per_transition = 3.0 * (utility + mixer) + (hyper_.double_q ? 2.0 : 1.0) * utility + mixer;
  return utility + hyper_.epochs * per_transition;
}

// ε-greedy steps of every environment; finished episodes go to the replay.
bool QmixLearner::collect() {
  torch::NoGradGuard no_grad;
  rng_.reseed(core::derive_seed(meta.seed, core::Stream::kPolicy, static_cast<std::uint64_t>(meta.updates)));
  const int agents = meta.envs * uavs_;
  const std::size_t per_step = static_cast<std::size_t>(uavs_) * input_.floats();
  auto current = torch::zeros(batch_shape({meta.envs, uavs_}, input_));
  const auto ids = all_ids(meta.envs);
  std::vector<int> joint(static_cast<std::size_t>(uavs_));
  for (int t = 0; t < hyper_.rollout; ++t) {
    {
      PhaseTimer timer(times.collect_env);
      envs_->write_inputs(input_, current.data_ptr<float>());
    }
    torch::Tensor greedy;
    {
      PhaseTimer timer(times.collect_inference);
      greedy = online_->forward(current.view(batch_shape({agents}, input_)), ids).argmax(1).contiguous();
    }
    PhaseTimer timer(times.collect_env);
    const auto* best = greedy.data_ptr<std::int64_t>();
    const float* inputs = current.data_ptr<float>();
    for (int e = 0; e < meta.envs; ++e) {
      const double epsilon = epsilon_at(hyper_, meta.env_steps + static_cast<long long>(t) * meta.envs + e);
      auto& building = building_[e];
      for (int k = 0; k < uavs_; ++k) {
        const bool explore = rng_.uniform() < epsilon;
        joint[k] = explore ? static_cast<int>(rng_.next() % core::kActionCount) : static_cast<int>(best[e * uavs_ + k]);
        building.episode.actions.push_back(static_cast<std::uint8_t>(joint[k]));
      }
      building.inputs.insert(building.inputs.end(), inputs + e * per_step, inputs + (e + 1) * per_step);
      const auto& step = envs_->step(e, joint);
      building.rewards.push_back(static_cast<float>(step.reward * hyper_.reward_scale));
      if (step.done) {
        replay_->add(std::move(building.episode), building.inputs.data(), building.rewards.data());
        building.episode = {envs_->seed(e), {}};
        building.inputs.clear();
        building.rewards.clear();
      }
    }
    if (stop_requested()) return false;
  }
  return true;
}

// Copies the picked transitions out of the replay: the inputs at t and at
// t + n (any stored step when the episode ended within n steps: masked), the
// joint action at t, the discounted reward of steps t..t+n-1 and whether the
// episode ended within them.
void QmixLearner::gather(const std::vector<int>& picks) {
  const std::size_t per_step = static_cast<std::size_t>(uavs_) * input_.floats();
  float* before = batch_.inputs.data_ptr<float>();
  float* after = batch_.next_inputs.data_ptr<float>();
  auto* actions = batch_.actions.data_ptr<std::int64_t>();
  float* rewards = batch_.rewards.data_ptr<float>();
  float* dones = batch_.dones.data_ptr<float>();
  for (std::size_t slot = 0; slot < picks.size(); ++slot) {
    const TransitionView now = replay_->at(picks[slot]);
    const auto piece = replay_->n_step(picks[slot], hyper_.n_step, hyper_.gamma);
    const TransitionView next = replay_->at(piece.next);
    std::copy(now.inputs, now.inputs + per_step, before + slot * per_step);
    std::copy(next.inputs, next.inputs + per_step, after + slot * per_step);
    for (int k = 0; k < uavs_; ++k) actions[slot * uavs_ + k] = now.actions[k];
    rewards[slot] = static_cast<float>(piece.reward);
    dones[slot] = piece.done ? 1.0f : 0.0f;
  }
}

void QmixLearner::gradient_step() {
  {
    PhaseTimer timer(times.replay);
    gather(replay_->sample(hyper_.batch, rng_, hyper_.replay_by_episode));
  }
  const std::int64_t b = hyper_.batch;
  std::optional<PhaseTimer> forward_timer(times.forward);
  const auto ids = all_ids(b);
  const auto flat = batch_.inputs.view(batch_shape({b * uavs_}, input_));
  const auto next_flat = batch_.next_inputs.view(batch_shape({b * uavs_}, input_));
  const auto chosen = online_->forward(flat, ids).view({b, uavs_, core::kActionCount}).gather(2, batch_.actions.unsqueeze(2)).squeeze(2);
  const auto q_total = mixer_->forward(chosen, batch_.inputs);
  torch::Tensor targets;
  {
    torch::NoGradGuard no_grad;
    const auto target_next = target_->forward(next_flat, ids).view({b, uavs_, core::kActionCount});
    const auto online_next = hyper_.double_q ? online_->forward(next_flat, ids).view({b, uavs_, core::kActionCount}) : target_next;
    const auto next_total = target_mixer_->forward(next_utilities(online_next, target_next, hyper_.double_q), batch_.next_inputs);
    targets = td_targets(batch_.rewards, batch_.dones, next_total, std::pow(hyper_.gamma, hyper_.n_step));
  }
  const auto loss = torch::mse_loss(q_total, targets);
  forward_timer.reset();
  {
    PhaseTimer timer(times.backward);
    optimizer_->zero_grad();
    loss.backward();
  }
  PhaseTimer timer(times.optimiser);
  grad_norm_ += clip_gradients(parameters_, hyper_.max_grad_norm);
  optimizer_->step();
  td_loss_ += loss.item<double>();
  q_total_ += q_total.mean().item<double>();
  if (++gradient_steps_ % hyper_.target_interval == 0) sync_targets();
}

void QmixLearner::learn() {
  td_loss_ = q_total_ = grad_norm_ = 0;
  if (replay_->size() == 0) return;  // no episode has ended yet
  anneal_learning_rate(*optimizer_, hyper_, meta.env_steps);
  // Each new transition is replayed `epochs` times on average.
  const long long steps = std::max(1LL, static_cast<long long>(hyper_.epochs) * steps_per_iteration() / hyper_.batch);
  for (long long s = 0; s < steps; ++s) gradient_step();
  td_loss_ /= static_cast<double>(steps);
  q_total_ /= static_cast<double>(steps);
  grad_norm_ /= static_cast<double>(steps);
}

}  // namespace

std::unique_ptr<Learner> make_qmix_learner(const TrainOptions& options) { return std::make_unique<QmixLearner>(options); }

Utility load_utility(torch::serialize::InputArchive& archive, const EncoderSpec& spec, int uavs, bool dueling,
                     const std::string& path) {
  Utility utility(spec, uavs, dueling);
  torch::serialize::InputArchive sub;
  if (!archive.try_read("utility", sub)) throw std::invalid_argument("checkpoint '" + path + "' lacks the QMIX utilities");
  load_checked(*utility, sub, "utility");
  return utility;
}

std::unique_ptr<Policy> make_qmix_policy(torch::serialize::InputArchive& archive, const EncoderSpec& spec, int uavs,
                                         bool dueling, int uav, const std::string& path) {
  return std::make_unique<QmixPolicy>(load_utility(archive, spec, uavs, dueling, path), uav, path, spec.input());
}

}  // namespace swarm::policies::learn
