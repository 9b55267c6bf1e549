#include "policies/checkpoint.hpp"

#include <cstdio>
#include <stdexcept>

namespace swarm::policies::learn {

namespace {

constexpr std::int64_t kFormat = 1;

void put(torch::serialize::OutputArchive& a, const std::string& key, const std::string& value) { a.write(key, c10::IValue(value)); }
void put(torch::serialize::OutputArchive& a, const std::string& key, std::int64_t value) { a.write(key, c10::IValue(value)); }
void put(torch::serialize::OutputArchive& a, const std::string& key, double value) { a.write(key, c10::IValue(value)); }

c10::IValue get(torch::serialize::InputArchive& a, const std::string& key) {
  c10::IValue value;
  if (!a.try_read(key, value)) throw std::invalid_argument("checkpoint lacks '" + key + "'");
  return value;
}

}  // namespace

std::string channel_names(const agents::ObservationLayout& layout) {
  std::string names;
  auto add = [&](const char* name) { names += (names.empty() ? "" : ",") + std::string(name); };
  for (int c = 0; c < layout.channels; ++c) {
    if (layout.belief >= 0 && c == layout.belief) add("m_T");
    if (layout.belief >= 0 && c == layout.belief + 1) add("m_N");
    if (layout.belief >= 0 && c == layout.belief + 2) add("m_U");
    if (c == layout.blockage) add("B");
    if (c == layout.position) add("position");
    if (c == layout.freshness) add("freshness");
  }
  return names;
}

std::string feature_names(const core::Features& f) {
  std::string names;
  auto add = [&](bool on, const char* name) {
    if (on) names += (names.empty() ? "" : ",") + std::string(name);
  };
  add(f.aoi_weighting, "aoi_weighting");
  add(f.freshness_obs, "freshness_obs");
  add(f.freshness_penalty, "freshness_penalty");
  add(f.belief_obs, "belief_obs");
  add(f.evidence_reward, "evidence_reward");
  return names.empty() ? "none" : names;
}

CheckpointMeta describe(const std::string& algorithm, const std::string& encoder, const core::Scenario& scenario) {
  CheckpointMeta meta;
  meta.algorithm = algorithm;
  meta.encoder = encoder;
  meta.channels = channel_names(agents::ObservationLayout::make(scenario.grid_size, scenario.features));
  meta.features = feature_names(scenario.features);
  meta.grid_size = scenario.grid_size;
  meta.uavs = scenario.uav_count;
  meta.scenario = scenario.source;
  return meta;
}

std::string misfit(const CheckpointMeta& meta, const core::Scenario& scenario) {
  const CheckpointMeta here = describe(meta.algorithm, meta.encoder, scenario);
  std::string differences;
  auto compare = [&](const char* what, const std::string& theirs, const std::string& ours) {
    if (theirs == ours) return;
    differences += (differences.empty() ? "" : "; ") + std::string(what) + ": checkpoint " + theirs + ", scenario " + ours;
  };
  compare("grid size", std::to_string(meta.grid_size), std::to_string(here.grid_size));
  compare("observation channels", meta.channels, here.channels);
  // Independent PPO has one actor per UAV; QMIX's utilities take the UAV's
  // id as input; MAPPO's shared actor fits any number.
  if (meta.algorithm == "ppo") compare("UAVs (one PPO actor each)", std::to_string(meta.uavs), std::to_string(here.uavs));
  if (meta.algorithm == "qmix") compare("UAVs (ids QMIX was trained on)", std::to_string(meta.uavs), std::to_string(here.uavs));
  return differences;
}

void write_meta(torch::serialize::OutputArchive& archive, const CheckpointMeta& meta) {
  torch::serialize::OutputArchive m;
  put(m, "format", kFormat);
  put(m, "algorithm", meta.algorithm);
  put(m, "encoder", meta.encoder);
  put(m, "channels", meta.channels);
  put(m, "features", meta.features);
  put(m, "grid_size", std::int64_t{meta.grid_size});
  put(m, "uavs", std::int64_t{meta.uavs});
  put(m, "env_steps", std::int64_t{meta.env_steps});
  put(m, "updates", std::int64_t{meta.updates});
  put(m, "episodes", std::int64_t{meta.episodes});
  put(m, "started", std::int64_t{meta.started});
  put(m, "seconds", meta.seconds);
  put(m, "seed", static_cast<std::int64_t>(meta.seed));
  put(m, "envs", std::int64_t{meta.envs});
  put(m, "scenario", meta.scenario);
  const auto& h = meta.hyper;
  put(m, "learning_rate", h.learning_rate);
  put(m, "gamma", h.gamma);
  put(m, "gae_lambda", h.gae_lambda);
  put(m, "clip", h.clip);
  put(m, "value_coef", h.value_coef);
  put(m, "entropy_coef", h.entropy_coef);
  put(m, "max_grad_norm", h.max_grad_norm);
  put(m, "reward_scale", h.reward_scale);
  put(m, "rollout", std::int64_t{h.rollout});
  put(m, "epochs", std::int64_t{h.epochs});
  put(m, "batch", std::int64_t{h.batch});
  put(m, "epsilon_start", h.epsilon_start);
  put(m, "epsilon_end", h.epsilon_end);
  put(m, "epsilon_steps", std::int64_t{h.epsilon_steps});
  put(m, "replay_capacity", std::int64_t{h.replay_capacity});
  put(m, "replay_sample", std::int64_t{h.replay_sample});
  put(m, "target_interval", std::int64_t{h.target_interval});
  put(m, "double_q", std::int64_t{h.double_q ? 1 : 0});
  put(m, "mixer_hidden", std::int64_t{h.mixer_hidden});
  put(m, "n_step", std::int64_t{h.n_step});
  archive.write("swarm", m);
}

bool read_meta(torch::serialize::InputArchive& archive, CheckpointMeta& meta) {
  torch::serialize::InputArchive m;
  if (!archive.try_read("swarm", m)) return false;
  const auto format = get(m, "format").toInt();
  if (format != kFormat)
    throw std::invalid_argument("checkpoint format " + std::to_string(format) + " is not the one this build reads (" +
                                std::to_string(kFormat) + ")");
  meta.algorithm = get(m, "algorithm").toStringRef();
  meta.encoder = get(m, "encoder").toStringRef();
  meta.channels = get(m, "channels").toStringRef();
  meta.features = get(m, "features").toStringRef();
  meta.grid_size = static_cast<int>(get(m, "grid_size").toInt());
  meta.uavs = static_cast<int>(get(m, "uavs").toInt());
  meta.env_steps = get(m, "env_steps").toInt();
  meta.updates = get(m, "updates").toInt();
  meta.episodes = get(m, "episodes").toInt();
  meta.started = get(m, "started").toInt();
  meta.seconds = get(m, "seconds").toDouble();
  meta.seed = static_cast<std::uint64_t>(get(m, "seed").toInt());
  meta.envs = static_cast<int>(get(m, "envs").toInt());
  meta.scenario = get(m, "scenario").toStringRef();
  auto& h = meta.hyper;
  h.learning_rate = get(m, "learning_rate").toDouble();
  h.gamma = get(m, "gamma").toDouble();
  h.gae_lambda = get(m, "gae_lambda").toDouble();
  h.clip = get(m, "clip").toDouble();
  h.value_coef = get(m, "value_coef").toDouble();
  h.entropy_coef = get(m, "entropy_coef").toDouble();
  h.max_grad_norm = get(m, "max_grad_norm").toDouble();
  h.reward_scale = get(m, "reward_scale").toDouble();
  h.rollout = static_cast<int>(get(m, "rollout").toInt());
  h.epochs = static_cast<int>(get(m, "epochs").toInt());
  h.batch = static_cast<int>(get(m, "batch").toInt());
  h.epsilon_start = get(m, "epsilon_start").toDouble();
  h.epsilon_end = get(m, "epsilon_end").toDouble();
  h.epsilon_steps = get(m, "epsilon_steps").toInt();
  h.replay_capacity = static_cast<int>(get(m, "replay_capacity").toInt());
  h.replay_sample = static_cast<int>(get(m, "replay_sample").toInt());
  h.target_interval = static_cast<int>(get(m, "target_interval").toInt());
  h.double_q = get(m, "double_q").toInt() != 0;
  h.mixer_hidden = static_cast<int>(get(m, "mixer_hidden").toInt());
  h.n_step = static_cast<int>(get(m, "n_step").toInt());
  return true;
}

void save_atomically(torch::serialize::OutputArchive& archive, const std::string& path) {
  const std::string temporary = path + ".tmp";
  archive.save_to(temporary);
  if (std::rename(temporary.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot move " + temporary + " to " + path);
}

}  // namespace swarm::policies::learn
