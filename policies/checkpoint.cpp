#include "policies/checkpoint.hpp"

#include <sstream>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace swarm::policies::learn {

namespace {

// Format 1: the `window` and `paper` encoders, full checkpoints only.
// Format 2: adds the compact encoder's sizes and `contents` (full | policy).
constexpr std::int64_t kFormat = 2;
constexpr std::int64_t kOldestFormat = 1;

// The bounds read_meta holds a checkpoint's sizes to: a scenario's grid and
// UAVs are 1..4096 (core/scenario.cpp); the compact encoder's sizes are those
// `swarm train` takes (policies/train.hpp).
constexpr long long kMaxGrid = 4096, kMaxUavs = 4096;

void put(torch::serialize::OutputArchive& a, const std::string& key, const std::string& value) { a.write(key, c10::IValue(value)); }
void put(torch::serialize::OutputArchive& a, const std::string& key, std::int64_t value) { a.write(key, c10::IValue(value)); }
void put(torch::serialize::OutputArchive& a, const std::string& key, double value) { a.write(key, c10::IValue(value)); }

c10::IValue get(torch::serialize::InputArchive& a, const std::string& key) {
  c10::IValue value;
  if (!a.try_read(key, value)) throw std::invalid_argument("checkpoint lacks '" + key + "'");
  return value;
}

// Every hyperparameter, by its key in the archive.
template <typename T>
struct Field {
  const char* key;
  T Hyperparameters::*member;
};
constexpr Field<double> kReals[] = {
    {"learning_rate", &Hyperparameters::learning_rate}, {"gamma", &Hyperparameters::gamma},
    {"gae_lambda", &Hyperparameters::gae_lambda},       {"clip", &Hyperparameters::clip},
    {"value_coef", &Hyperparameters::value_coef},       {"entropy_coef", &Hyperparameters::entropy_coef},
    {"max_grad_norm", &Hyperparameters::max_grad_norm}, {"reward_scale", &Hyperparameters::reward_scale},
    {"epsilon_start", &Hyperparameters::epsilon_start}, {"epsilon_end", &Hyperparameters::epsilon_end}};
constexpr Field<int> kInts[] = {
    {"rollout", &Hyperparameters::rollout},
    {"epochs", &Hyperparameters::epochs},
    {"batch", &Hyperparameters::batch},
    {"replay_capacity", &Hyperparameters::replay_capacity},
    {"target_interval", &Hyperparameters::target_interval},
    {"mixer_hidden", &Hyperparameters::mixer_hidden},
    {"n_step", &Hyperparameters::n_step},
    {"compact_window", &Hyperparameters::compact_window},
    {"compact_pooled", &Hyperparameters::compact_pooled},
    {"hidden", &Hyperparameters::hidden},
    {"hidden2", &Hyperparameters::hidden2}};
constexpr Field<long long> kLongs[] = {{"epsilon_steps", &Hyperparameters::epsilon_steps},
                                       {"imitation_steps", &Hyperparameters::imitation_steps},
                                       {"lr_anneal_steps", &Hyperparameters::lr_anneal_steps},
                                       {"entropy_anneal_steps", &Hyperparameters::entropy_anneal_steps}};
constexpr Field<bool> kFlags[] = {{"double_q", &Hyperparameters::double_q},
                                  {"dueling", &Hyperparameters::dueling},
                                  {"joint_clip", &Hyperparameters::joint_clip},
                                  {"no_time_left", &Hyperparameters::no_time_left},
                                  {"replay_by_episode", &Hyperparameters::replay_by_episode}};

// Hyperparameters only matter to a resumed run; ones an older checkpoint
// lacks (the QMIX settings came later) read as today's defaults.
double optional_real(torch::serialize::InputArchive& a, const std::string& key, double fallback) {
  c10::IValue value;
  return a.try_read(key, value) ? value.toDouble() : fallback;
}
std::int64_t optional_int(torch::serialize::InputArchive& a, const std::string& key, std::int64_t fallback) {
  c10::IValue value;
  return a.try_read(key, value) ? value.toInt() : fallback;
}
std::string optional_string(torch::serialize::InputArchive& a, const std::string& key) {
  c10::IValue value;
  return a.try_read(key, value) ? value.toStringRef() : std::string();
}

}  // namespace

std::vector<std::string> hyperparameter_keys() {
  std::vector<std::string> keys;
  for (const auto& f : kReals) keys.emplace_back(f.key);
  for (const auto& f : kInts) keys.emplace_back(f.key);
  for (const auto& f : kLongs) keys.emplace_back(f.key);
  for (const auto& f : kFlags) keys.emplace_back(f.key);
  return keys;
}

std::string hyperparameter_text(const Hyperparameters& hyper, const std::string& key) {
  for (const auto& f : kReals)
    if (key == f.key) {
      // The shortest text that reads back exactly: 0.9, not 0.90000000000000002.
      const double value = hyper.*f.member;
      char text[32];
      for (int precision = 1; precision <= 17; ++precision) {
        std::snprintf(text, sizeof text, "%.*g", precision, value);
        if (std::strtod(text, nullptr) == value) break;
      }
      return text;
    }
  for (const auto& f : kInts)
    if (key == f.key) return std::to_string(hyper.*f.member);
  for (const auto& f : kLongs)
    if (key == f.key) return std::to_string(hyper.*f.member);
  for (const auto& f : kFlags)
    if (key == f.key) return hyper.*f.member ? "true" : "false";
  throw std::invalid_argument("no hyperparameter '" + key + "'");
}

std::string channel_names(const agents::ObservationLayout& layout) {
  std::string names;
  auto add = [&](const char* name) { names += (names.empty() ? "" : ",") + std::string(name); };
  for (int c = 0; c < layout.channels; ++c) {
    if (layout.belief >= 0 && layout.belief_channels == 1 && c == layout.belief) add("p");
    if (layout.belief >= 0 && layout.belief_channels == 3 && c == layout.belief) add("m_T");
    if (layout.belief >= 0 && layout.belief_channels == 3 && c == layout.belief + 1) add("m_N");
    if (layout.belief >= 0 && layout.belief_channels == 3 && c == layout.belief + 2) add("m_U");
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

core::Features features_from_names(const std::string& names) {
  core::Features f;
  auto on = [&](const char* name) { return ("," + names + ",").find("," + std::string(name) + ",") != std::string::npos; };
  f.aoi_weighting = on("aoi_weighting");
  f.freshness_obs = on("freshness_obs");
  f.freshness_penalty = on("freshness_penalty");
  f.belief_obs = on("belief_obs");
  f.evidence_reward = on("evidence_reward");
  return f;
}

CheckpointMeta describe(const std::string& algorithm, const std::string& encoder, const core::Scenario& scenario) {
  CheckpointMeta meta;
  meta.algorithm = algorithm;
  meta.encoder = encoder;
  meta.channels = channel_names(agents::ObservationLayout::make(scenario));
  meta.features = feature_names(scenario.features);
  meta.grid_size = scenario.grid_size;
  meta.uavs = scenario.uav_count;
  meta.scenario = scenario.source;
  return meta;
}

void note_difference(std::string& differences, const char* what, const std::string& theirs, const std::string& ours,
                     const char* label) {
  if (theirs == ours) return;
  differences += (differences.empty() ? "" : "; ") + std::string(what) + ": checkpoint " + theirs + ", " + label + " " + ours;
}

std::string misfit(const CheckpointMeta& meta, const core::Scenario& scenario) {
  const CheckpointMeta here = describe(meta.algorithm, meta.encoder, scenario);
  std::string differences;
  auto compare = [&](const char* what, const std::string& theirs, const std::string& ours) {
    note_difference(differences, what, theirs, ours, "scenario");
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
  put(m, "init", meta.init);
  put(m, "contents", meta.contents);
  for (const auto& f : kReals) put(m, f.key, meta.hyper.*f.member);
  for (const auto& f : kInts) put(m, f.key, std::int64_t{meta.hyper.*f.member});
  for (const auto& f : kLongs) put(m, f.key, std::int64_t{meta.hyper.*f.member});
  for (const auto& f : kFlags) put(m, f.key, std::int64_t{meta.hyper.*f.member ? 1 : 0});
  archive.write("swarm", m);
}

bool read_meta(torch::serialize::InputArchive& archive, CheckpointMeta& meta) {
  torch::serialize::InputArchive m;
  if (!archive.try_read("swarm", m)) return false;
  const auto format = get(m, "format").toInt();
  if (format < kOldestFormat || format > kFormat)
    throw std::invalid_argument("checkpoint format " + std::to_string(format) + " is not one this build reads (" +
                                std::to_string(kOldestFormat) + " to " + std::to_string(kFormat) + ")");
  meta.format = static_cast<int>(format);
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
  meta.init = optional_string(m, "init");  // absent from checkpoints written before --init
  meta.contents = optional_string(m, "contents");  // absent from format 1: full checkpoints
  if (meta.contents.empty()) meta.contents = "full";
  const Hyperparameters defaults;
  for (const auto& f : kReals) meta.hyper.*f.member = optional_real(m, f.key, defaults.*f.member);
  for (const auto& f : kInts) meta.hyper.*f.member = static_cast<int>(optional_int(m, f.key, defaults.*f.member));
  for (const auto& f : kLongs) meta.hyper.*f.member = optional_int(m, f.key, defaults.*f.member);
  for (const auto& f : kFlags) meta.hyper.*f.member = optional_int(m, f.key, defaults.*f.member ? 1 : 0) != 0;
  // What sizes the networks, from a file that may be hostile: out of range,
  // they overflow the input's arithmetic or allocate without bound.
  auto within = [](const char* key, long long value, long long low, long long high) {
    if (value < low || value > high)
      throw std::invalid_argument("checkpoint's " + std::string(key) + " " + std::to_string(value) + " is outside " +
                                  std::to_string(low) + ".." + std::to_string(high));
  };
  within("grid_size", meta.grid_size, 1, kMaxGrid);
  within("uavs", meta.uavs, 1, kMaxUavs);
  within("compact_window", meta.hyper.compact_window, 0, kMaxCompactWindow);
  within("compact_pooled", meta.hyper.compact_pooled, 1, kMaxCompactPooled);
  within("hidden", meta.hyper.hidden, 1, kMaxHidden);
  within("hidden2", meta.hyper.hidden2, 1, kMaxHidden);
  return true;
}

std::string checkpoint_file(const std::string& path) {
  return std::filesystem::is_directory(path) ? (std::filesystem::path(path) / "checkpoint.pt").string() : path;
}

void save_atomically(torch::serialize::OutputArchive& archive, const std::string& path) {
  const std::string temporary = path + ".tmp";
  archive.save_to(temporary);
  if (std::rename(temporary.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot move " + temporary + " to " + path);
}

}  // namespace swarm::policies::learn
