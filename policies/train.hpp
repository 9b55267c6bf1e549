#pragma once
// `swarm train`: PPO, MAPPO and QMIX on vectorised in-process environments
// (docs/learning.md). No libtorch header here, so the command line and tests
// that only configure training stay cheap to compile.
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/scenario.hpp"

namespace swarm::policies {

// The largest compact-encoder sizes a run may take and a checkpoint may hold:
// `swarm train` refuses more, and loading a checkpoint refuses more.
constexpr int kMaxCompactWindow = 64, kMaxCompactPooled = 1024, kMaxHidden = 4096;

struct Hyperparameters {
  double learning_rate = 5e-4;
  double gamma = 0.99;
  double gae_lambda = 0.95;
  double clip = 0.2;           // PPO clipping ε
  double value_coef = 0.5;     // c_v
  double entropy_coef = 0.01;  // c_e
  double max_grad_norm = 0.5;
  double reward_scale = 0.01;  // rewards are learned as r · scale (returns of ~3000 otherwise)
  int rollout = 64;            // steps per environment between updates
  int epochs = 4;
  int batch = 64;              // transitions per minibatch (paper Table 3)
  long long imitation_steps = 0;  // PPO/MAPPO: the first N env steps follow coverage-greedy; the actor clones it
  long long lr_anneal_steps = 0;  // the learning rate falls linearly to 0 at N env steps (0: constant)
  long long entropy_anneal_steps = 0;  // PPO/MAPPO: entropy_coef falls linearly to 0 at N env steps (0: constant)
  // QMIX
  double epsilon_start = 1.0;     // ε-greedy exploration, linear in env steps
  double epsilon_end = 0.05;
  long long epsilon_steps = 200000;
  int replay_capacity = 100000;   // joint steps kept, as network inputs (the oldest go first)
  int target_interval = 200;      // gradient steps between target-network syncs
  bool double_q = true;           // next action chosen by the online utilities, valued by the target
  bool dueling = false;           // utilities as V + A − mean A
  int mixer_hidden = 32;
  int n_step = 5;                 // QMIX: the TD target bootstraps after n steps of reward
  // The compact encoder: input window radius and pooled side, MLP widths
  // (bounded by kMaxCompactWindow, kMaxCompactPooled and kMaxHidden).
  int compact_window = 5;
  int compact_pooled = 8;
  int hidden = 128;
  int hidden2 = 64;
  // The rules before the learning fixes, kept to measure what each fix buys
  // (docs/learning.md, "Ablations of the fixes"); all off by default.
  bool joint_clip = false;         // PPO/MAPPO: one gradient clip over actor and critic together
  bool no_time_left = false;       // the compact input's time-left scalar held at 1
  bool replay_by_episode = false;  // QMIX: draw an episode uniformly, then a step in it
};

// The defaults of each learner (docs/learning.md): PPO and MAPPO collect 128
// steps of each environment per update in minibatches of 256 with γ 0.9;
// QMIX collects 64 in minibatches of 256 with γ 0.95, gradient norm 10 and
// dueling utilities. Throws
// std::invalid_argument for an unknown algorithm.
Hyperparameters default_hyperparameters(const std::string& algorithm);

struct TrainOptions {
  std::string algorithm;        // ppo | mappo | qmix
  core::Scenario scenario;      // features already applied
  std::string encoder = "compact";
  long long steps = 0;          // environment steps in total (a resumed run counts on)
  int envs = 8;
  std::uint64_t seed = 0;
  std::string out;              // the run's folder
  bool resume = false;
  std::string init;             // a checkpoint (or run folder) whose networks a new run starts from
  int threads = 2;              // workers of the update (libtorch itself runs one thread each)
  long long checkpoint_every = 100000;  // environment steps between numbered checkpoints
  double time_limit = 0.0;              // seconds of this session; 0 for none. Stops after an update.
  Hyperparameters hyper;
  // The settings the command line gave: with --resume each must equal the
  // run's own, since a resumed run goes on with those. Pairs of the flag as
  // given and its hyperparameter key (or "envs", "seed", "encoder").
  std::vector<std::pair<std::string, std::string>> given_settings;
};

// What the progress bar shows after every update.
struct TrainProgress {
  long long env_steps = 0;
  long long total_steps = 0;
  long long episodes = 0;
  double steps_per_second = 0.0;  // of this session
  int recent = 0;                 // episodes in the window below
  double mean_return = 0.0;       // over the last (up to) 20 finished episodes
  double success_rate = 0.0;
  double mean_length = 0.0;
};
using ProgressCallback = std::function<void(const TrainProgress&)>;

// Where training time goes, in seconds (summed over threads where phases run
// side by side): stepping the environments and writing inputs, inference
// while collecting (and the critics' values), and the update's forward
// passes, backward passes, optimiser steps (clipping included) and replay
// gathering.
struct TrainTimes {
  double collect_env = 0, collect_inference = 0, forward = 0, backward = 0, optimiser = 0, replay = 0;
  void add(const TrainTimes& o) {
    collect_env += o.collect_env, collect_inference += o.collect_inference, forward += o.forward;
    backward += o.backward, optimiser += o.optimiser, replay += o.replay;
  }
};

struct TrainResult {
  long long env_steps = 0;
  long long updates = 0;
  bool interrupted = false;  // by request_stop()
  bool out_of_time = false;  // by time_limit
  std::string checkpoint;  // the last one written
  double seconds = 0.0;
  TrainTimes times;
  double flops_per_env_step = 0.0;  // estimated, compact networks only
};

// Trains, writing OUT/metrics.csv (a row per update), OUT/checkpoint.pt (the
// latest, replaced atomically), OUT/checkpoint-<steps>.pt at the interval and
// OUT/run.txt. Throws std::invalid_argument for bad options or a checkpoint
// that does not fit a resumed run.
TrainResult train(const TrainOptions& options, const ProgressCallback& progress);

// Async-signal-safe: the run stops after the current environment step and
// saves a checkpoint of the last update (the partial rollout is dropped).
void request_stop() noexcept;

// `swarm export`: writes to `out` what acting needs from a checkpoint (or run
// folder): its self-description, marked contents "policy", and the actors
// (PPO, MAPPO) or the online utilities (QMIX), without critics, mixers,
// optimiser state or replay. Throws std::invalid_argument for a file that is
// no swarm checkpoint.
struct ExportResult {
  std::string algorithm, encoder, source;
  long long bytes_before = 0, bytes_after = 0;
};
ExportResult export_policy(const std::string& checkpoint, const std::string& out);

extern const char* const kAlgorithms;  // "ppo, mappo, qmix"

}  // namespace swarm::policies
