#include "policies/qmix.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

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

torch::Tensor UtilityImpl::forward(const torch::Tensor& observations, const torch::Tensor& ids) {
  const auto id = torch::one_hot(ids, uavs_).to(torch::kFloat32);
  const auto features = trunk_->forward(torch::cat({encoder_->forward(observations), id}, 1));
  const auto advantage = advantage_->forward(features);
  if (value_.is_empty()) return advantage;
  return value_->forward(features) + advantage - advantage.mean(1, /*keepdim=*/true);
}

MixerImpl::MixerImpl(const EncoderSpec& spec, int uavs, int hidden) : uavs_(uavs), hidden_(hidden) {
  encoder_ = register_module("encoder", Encoder(spec));
  state_size_ = uavs * encoder_->features();
  hyper_w1_ = register_module("hyper_w1", nn::Linear(state_size_, uavs * hidden));
  hyper_b1_ = register_module("hyper_b1", nn::Linear(state_size_, hidden));
  hyper_w2_ = register_module("hyper_w2", nn::Linear(state_size_, hidden));
  hyper_b2_ = register_module("hyper_b2", nn::Sequential(nn::Linear(state_size_, hidden), nn::ReLU(), nn::Linear(hidden, 1)));
}

torch::Tensor MixerImpl::state(const torch::Tensor& joint_observations) {
  if (joint_observations.dim() != 5 || joint_observations.size(1) != uavs_)
    throw std::invalid_argument("the mixer expects the stacked observations [B, " + std::to_string(uavs_) + ", C, L, L]");
  const std::int64_t batch = joint_observations.size(0);
  return encoder_->forward(joint_observations.flatten(0, 1)).view({batch, -1});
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

EpisodeReplay::EpisodeReplay(int capacity, int uavs) : capacity_(capacity), uavs_(uavs) {
  if (capacity < 1) throw std::invalid_argument("the replay needs room for at least one episode");
}

void EpisodeReplay::add(StoredEpisode episode) {
  if (episode.actions.empty() || episode.actions.size() % uavs_ != 0)
    throw std::invalid_argument("a stored episode needs whole steps of " + std::to_string(uavs_) + " actions");
  episodes_.push_back(std::move(episode));
  if (size() > capacity_) episodes_.pop_front();
}

std::size_t EpisodeReplay::bytes() const {
  std::size_t total = sizeof(*this);
  for (const auto& e : episodes_) total += sizeof(e) + e.actions.capacity();
  return total;
}

std::vector<std::pair<int, int>> EpisodeReplay::sample(int episodes, int count, core::Rng& rng) const {
  if (episodes_.empty()) throw std::logic_error("sampling an empty replay");
  std::vector<int> chosen;
  if (episodes >= size()) {
    for (int i = 0; i < size(); ++i) chosen.push_back(i);
  } else {
    // Floyd's algorithm: `episodes` distinct indices, uniformly.
    for (int j = size() - episodes; j < size(); ++j) {
      const int t = static_cast<int>(rng.next() % static_cast<std::uint64_t>(j + 1));
      chosen.push_back(std::find(chosen.begin(), chosen.end(), t) == chosen.end() ? t : j);
    }
  }
  std::vector<std::pair<int, int>> picks;
  picks.reserve(static_cast<std::size_t>(count));
  for (int n = 0; n < count; ++n) {
    const int i = chosen[rng.next() % chosen.size()];
    picks.emplace_back(i, static_cast<int>(rng.next() % static_cast<std::uint64_t>(length(i))));
  }
  std::sort(picks.begin(), picks.end());
  return picks;
}

void EpisodeReplay::save(torch::serialize::OutputArchive& archive) const {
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
  archive.write("replay", replay);
}

void EpisodeReplay::load(torch::serialize::InputArchive& archive) {
  torch::serialize::InputArchive replay;
  archive.read("replay", replay);
  torch::Tensor seeds, lengths, actions;
  replay.read("seeds", seeds);
  replay.read("lengths", lengths);
  replay.read("actions", actions);
  episodes_.clear();
  std::int64_t at = 0;
  const auto* bytes = actions.data_ptr<std::uint8_t>();
  for (std::int64_t i = 0; i < seeds.numel(); ++i) {
    StoredEpisode e;
    e.seed = static_cast<std::uint64_t>(seeds[i].item<std::int64_t>());
    const auto n = lengths[i].item<std::int64_t>();
    e.actions.assign(bytes + at, bytes + at + n);
    at += n;
    add(std::move(e));
  }
}

namespace {

class QmixPolicy final : public Policy {
 public:
  QmixPolicy(Utility utility, int uav, std::string path, const agents::ObservationLayout& layout)
      : utility_(std::move(utility)), id_(torch::tensor({std::int64_t{uav}})), path_(std::move(path)), layout_(layout) {
    utility_->eval();
  }
  std::string name() const override { return "torch:" + path_; }
  void reset(std::uint64_t) override {}
  int act(const agents::ObservationView& observation) override {
    torch::NoGradGuard no_grad;
    return static_cast<int>(utility_->forward(as_batch(observation, layout_, name()), id_).argmax(1).item<std::int64_t>());
  }

 private:
  Utility utility_;
  torch::Tensor id_;
  std::string path_;
  agents::ObservationLayout layout_;
};

// The training batch rebuilt from the replay.
struct Batch {
  torch::Tensor observations, next_observations;  // [B, K, C, L, L]
  torch::Tensor actions;                          // [B, K] int64
  torch::Tensor rewards, dones;                   // [B]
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
  std::string csv_header() const override { return "td_loss,q_total,epsilon,grad_norm,replay_episodes,gradient_steps"; }
  std::string csv_values() const override;
  const VectorEnv& envs() const override { return *envs_; }

 private:
  bool collect();
  void learn();
  void rebuild(const std::vector<std::pair<int, int>>& picks);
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

  Hyperparameters hyper_;
  EncoderSpec spec_;
  int uavs_ = 0;
  Utility online_{nullptr}, target_{nullptr};
  Mixer mixer_{nullptr}, target_mixer_{nullptr};
  std::vector<torch::Tensor> parameters_;  // the online utilities' and mixer's: what the optimiser moves
  std::unique_ptr<torch::optim::Adam> optimizer_;
  std::unique_ptr<EpisodeReplay> replay_;
  std::unique_ptr<VectorEnv> envs_;
  std::vector<StoredEpisode> building_;  // each environment's episode so far
  std::unique_ptr<sim::Env> rebuilder_;
  Batch batch_;
  long long gradient_steps_ = 0;
  core::Rng rng_;
  double td_loss_ = 0, q_total_ = 0, grad_norm_ = 0;
};

QmixLearner::QmixLearner(const TrainOptions& options) {
  spec_.kind = parse_encoder(options.encoder);
  spec_.layout = agents::ObservationLayout::make(options.scenario.grid_size, options.scenario.features);
  uavs_ = options.scenario.uav_count;
  torch::serialize::InputArchive archive;
  meta = start_or_resume(options, describe("qmix", options.encoder, options.scenario), archive);
  hyper_ = meta.hyper;
  torch::manual_seed(meta.seed);
  online_ = Utility(spec_, uavs_, hyper_.dueling);
  target_ = Utility(spec_, uavs_, hyper_.dueling);
  mixer_ = Mixer(spec_, uavs_, hyper_.mixer_hidden);
  target_mixer_ = Mixer(spec_, uavs_, hyper_.mixer_hidden);
  parameters_ = online_->parameters();
  const auto mixing = mixer_->parameters();
  parameters_.insert(parameters_.end(), mixing.begin(), mixing.end());
  optimizer_ = std::make_unique<torch::optim::Adam>(parameters_, torch::optim::AdamOptions(hyper_.learning_rate).eps(1e-5));
  replay_ = std::make_unique<EpisodeReplay>(hyper_.replay_capacity, uavs_);
  if (options.resume) {
    load_networks(archive);
    torch::serialize::InputArchive state;
    archive.read("optimizer", state);
    optimizer_->load(state);
    replay_->load(archive);
    c10::IValue steps;
    archive.read("gradient_steps", steps);
    gradient_steps_ = steps.toInt();
  } else {
    torch::serialize::InputArchive initial;
    if (open_init(options, meta, initial)) load_networks(initial);  // a fresh optimiser, replay and counters
    sync_targets();
  }
  envs_ = std::make_unique<VectorEnv>(options.scenario, meta.envs, meta.seed, meta.started, meta.episodes);
  for (int e = 0; e < meta.envs; ++e) building_.push_back({envs_->seed(e), {}});
  rebuilder_ = std::make_unique<sim::Env>(options.scenario);
  const std::int64_t c = spec_.layout.channels, l = spec_.layout.size, b = hyper_.batch;
  batch_.observations = torch::zeros({b, uavs_, c, l, l});
  batch_.next_observations = torch::zeros({b, uavs_, c, l, l});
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

// ε-greedy steps of every environment; finished episodes go to the replay.
bool QmixLearner::collect() {
  torch::NoGradGuard no_grad;
  rng_.reseed(core::derive_seed(meta.seed, core::Stream::kPolicy, static_cast<std::uint64_t>(meta.updates)));
  const std::int64_t c = spec_.layout.channels, l = spec_.layout.size;
  const int agents = meta.envs * uavs_;
  auto current = torch::zeros({meta.envs, uavs_, c, l, l});
  const auto ids = all_ids(meta.envs);
  std::vector<int> joint(static_cast<std::size_t>(uavs_));
  for (int t = 0; t < hyper_.rollout; ++t) {
    envs_->write_observations(current.data_ptr<float>());
    const auto greedy = online_->forward(current.view({agents, c, l, l}), ids).argmax(1).contiguous();
    const auto* best = greedy.data_ptr<std::int64_t>();
    for (int e = 0; e < meta.envs; ++e) {
      const double epsilon = epsilon_at(hyper_, meta.env_steps + static_cast<long long>(t) * meta.envs + e);
      for (int k = 0; k < uavs_; ++k) {
        const bool explore = rng_.uniform() < epsilon;
        joint[k] = explore ? static_cast<int>(rng_.next() % core::kActionCount) : static_cast<int>(best[e * uavs_ + k]);
        building_[e].actions.push_back(static_cast<std::uint8_t>(joint[k]));
      }
      if (envs_->step(e, joint).done) {
        replay_->add(std::move(building_[e]));
        building_[e] = {envs_->seed(e), {}};
      }
    }
    if (stop_requested()) return false;
  }
  return true;
}

// Replays the picked episodes in the environment and copies out, for each
// picked step t, the observations at t and at t + n (or at the episode's
// end), the joint action at t, the discounted reward of steps t..t+n-1 and
// whether the episode ended within them.
void QmixLearner::rebuild(const std::vector<std::pair<int, int>>& picks) {
  const std::size_t per_step = static_cast<std::size_t>(uavs_) * spec_.layout.floats();
  float* before = batch_.observations.data_ptr<float>();
  float* after = batch_.next_observations.data_ptr<float>();
  auto* actions = batch_.actions.data_ptr<std::int64_t>();
  float* rewards = batch_.rewards.data_ptr<float>();
  float* dones = batch_.dones.data_ptr<float>();
  std::vector<int> joint(static_cast<std::size_t>(uavs_));
  int episode = -1, t = 0;
  for (std::size_t slot = 0; slot < picks.size(); ++slot) {
    const auto [i, step] = picks[slot];
    const auto& stored = replay_->at(i);
    if (slot > 0 && picks[slot - 1] == picks[slot]) {  // the same transition twice
      std::copy(before + (slot - 1) * per_step, before + slot * per_step, before + slot * per_step);
      std::copy(after + (slot - 1) * per_step, after + slot * per_step, after + slot * per_step);
      for (int k = 0; k < uavs_; ++k) actions[slot * uavs_ + k] = actions[(slot - 1) * uavs_ + k];
      rewards[slot] = rewards[slot - 1];
      dones[slot] = dones[slot - 1];
      continue;
    }
    if (i != episode || t > step) {  // a new episode, or the last n steps ran past this one
      rebuilder_->reset(stored.seed);
      episode = i;
      t = 0;
    }
    auto advance = [&]() -> const sim::StepResult& {
      for (int k = 0; k < uavs_; ++k) joint[k] = stored.actions[static_cast<std::size_t>(t) * uavs_ + k];
      ++t;
      return rebuilder_->step(joint);
    };
    while (t < step) advance();
    write_uav_observations(*rebuilder_, before + slot * per_step);
    for (int k = 0; k < uavs_; ++k) actions[slot * uavs_ + k] = stored.actions[static_cast<std::size_t>(t) * uavs_ + k];
    double discounted = 0.0, discount = 1.0;
    bool done = false;
    for (int n = 0; n < hyper_.n_step && !done; ++n) {
      const auto& result = advance();
      discounted += discount * result.reward * hyper_.reward_scale;
      discount *= hyper_.gamma;
      done = result.done;
    }
    rewards[slot] = static_cast<float>(discounted);
    dones[slot] = done ? 1.0f : 0.0f;
    write_uav_observations(*rebuilder_, after + slot * per_step);
  }
}

void QmixLearner::gradient_step() {
  rebuild(replay_->sample(hyper_.replay_sample, hyper_.batch, rng_));
  const std::int64_t b = hyper_.batch, c = spec_.layout.channels, l = spec_.layout.size;
  const auto ids = all_ids(b);
  const auto flat = batch_.observations.view({b * uavs_, c, l, l});
  const auto next_flat = batch_.next_observations.view({b * uavs_, c, l, l});
  const auto chosen = online_->forward(flat, ids).view({b, uavs_, core::kActionCount}).gather(2, batch_.actions.unsqueeze(2)).squeeze(2);
  const auto q_total = mixer_->forward(chosen, batch_.observations);
  torch::Tensor targets;
  {
    torch::NoGradGuard no_grad;
    const auto target_next = target_->forward(next_flat, ids).view({b, uavs_, core::kActionCount});
    const auto online_next = hyper_.double_q ? online_->forward(next_flat, ids).view({b, uavs_, core::kActionCount}) : target_next;
    const auto next_total = target_mixer_->forward(next_utilities(online_next, target_next, hyper_.double_q), batch_.next_observations);
    targets = td_targets(batch_.rewards, batch_.dones, next_total, std::pow(hyper_.gamma, hyper_.n_step));
  }
  const auto loss = torch::mse_loss(q_total, targets);
  optimizer_->zero_grad();
  loss.backward();
  grad_norm_ += clip_gradients(parameters_, hyper_.max_grad_norm);
  optimizer_->step();
  td_loss_ += loss.item<double>();
  q_total_ += q_total.mean().item<double>();
  if (++gradient_steps_ % hyper_.target_interval == 0) sync_targets();
}

void QmixLearner::learn() {
  td_loss_ = q_total_ = grad_norm_ = 0;
  if (replay_->size() == 0) return;  // no episode has ended yet
  // Each new transition is replayed `epochs` times on average.
  const long long steps = std::max(1LL, static_cast<long long>(hyper_.epochs) * steps_per_iteration() / hyper_.batch);
  for (long long s = 0; s < steps; ++s) gradient_step();
  td_loss_ /= static_cast<double>(steps);
  q_total_ /= static_cast<double>(steps);
  grad_norm_ /= static_cast<double>(steps);
}

}  // namespace

std::unique_ptr<Learner> make_qmix_learner(const TrainOptions& options) { return std::make_unique<QmixLearner>(options); }

std::unique_ptr<Policy> make_qmix_policy(torch::serialize::InputArchive& archive, const EncoderSpec& spec, int uavs,
                                         bool dueling, int uav, const std::string& path) {
  Utility utility(spec, uavs, dueling);
  torch::serialize::InputArchive sub;
  if (!archive.try_read("utility", sub)) throw std::invalid_argument("checkpoint '" + path + "' lacks the QMIX utilities");
  utility->load(sub);
  return std::make_unique<QmixPolicy>(std::move(utility), uav, path, spec.layout);
}

}  // namespace swarm::policies::learn
