// `swarm train`: PPO, MAPPO or QMIX on a scenario (docs/learning.md).
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/progress.hpp"
#include "core/scenario.hpp"
#include "policies/train.hpp"

namespace swarm::cli {

namespace {

struct TrainArgs {
  std::string algorithm, scenario_path, features, steps, envs, seed, out, encoder, threads = "2",
                                                         checkpoint_every = "100000";
  std::string time_limit, imitate, init, lr_anneal, entropy_anneal;
  std::string lr, rollout, epochs, batch, entropy, gamma, gae_lambda, grad_norm, hidden, window_radius, pooled;
  std::string replay, epsilon_steps, target_interval, n_step;
  bool single_q = false, plain_utilities = false, joint_clip = false, no_time_left = false, replay_by_episode = false;
  std::vector<std::string> overrides;
  bool resume = false, quiet = false;
};

extern "C" void on_interrupt(int) { policies::request_stop(); }

// Training runs whole updates: say so when --steps is not a multiple of one.
void note_rounding(const policies::TrainOptions& o) {
  const long long per_update = static_cast<long long>(o.hyper.rollout) * o.envs;
  if (o.resume || o.steps % per_update == 0) return;
  const long long rounded = (o.steps / per_update + 1) * per_update;
  std::fprintf(stderr, "note: --steps %lld is not a whole number of updates (%d steps × %d environments each): the run "
                       "stops at %lld\n", o.steps, o.hyper.rollout, o.envs, rounded);
}

struct GivenFlag {
  const char* flag;
  bool given;
};

// A learner's own flags are refused with the other learners, which would
// ignore them. (Settings changed under --resume are refused by the trainer,
// against the run's own: TrainOptions::given_settings.)
void refuse_ignored_flags(const TrainArgs& a) {
  const std::vector<GivenFlag> qmix_only = {
      {"--replay", !a.replay.empty()},           {"--epsilon-steps", !a.epsilon_steps.empty()},
      {"--target-interval", !a.target_interval.empty()}, {"--n-step", !a.n_step.empty()},
      {"--no-dueling", a.plain_utilities},         {"--no-double-q", a.single_q},
      {"--replay-by-episode", a.replay_by_episode}};
  const std::vector<GivenFlag> ppo_only = {{"--imitate", !a.imitate.empty()},
                                           {"--gae-lambda", !a.gae_lambda.empty()},
                                           {"--entropy-coef", !a.entropy.empty()},
                                           {"--entropy-anneal", !a.entropy_anneal.empty()},
                                           {"--joint-clip", a.joint_clip}};
  const bool qmix = a.algorithm == "qmix";
  for (const auto& f : qmix ? ppo_only : qmix_only)
    if (f.given)
      throw UsageError(std::string(f.flag) + (qmix ? " is for PPO and MAPPO; QMIX has no use for it"
                                                   : " is for QMIX; " + a.algorithm + " has no use for it"));
}

// The compact input's window and pooled map, which the other encoders do not read.
void set_compact_input(const TrainArgs& a, int grid_size, policies::Hyperparameters& h) {
  if (a.window_radius.empty() && a.pooled.empty()) return;
  if (!a.encoder.empty() && a.encoder != "compact")
    throw UsageError("--window-radius and --pooled shape the compact encoder's input; --encoder " + a.encoder +
                     " has no use for them");
  const int largest_radius = std::min(grid_size, policies::kMaxCompactWindow);
  const int largest_pooled = std::min(grid_size, policies::kMaxCompactPooled);
  if (!a.window_radius.empty())
    h.compact_window = static_cast<int>(to_unsigned("--window-radius", a.window_radius, 0, largest_radius));
  if (!a.pooled.empty()) h.compact_pooled = static_cast<int>(to_unsigned("--pooled", a.pooled, 1, largest_pooled));
}

std::string describe(const policies::TrainProgress& p) {
  char note[160];
  if (p.recent == 0) return "no episode finished yet";
  std::snprintf(note, sizeof note, "return %.1f  success %.2f  length %.1f (last %d of %lld episodes)", p.mean_return,
                p.success_rate, p.mean_length, p.recent, p.episodes);
  return note;
}

}  // namespace

int train_command(const std::vector<std::string>& args) {
  TrainArgs a;
  ArgParser parser("swarm train --algo ppo|mappo|qmix --scenario FILE --steps N --out DIR [options]",
                   "Trains a policy on vectorised in-process environments. Writes DIR/metrics.csv (a row per update),\n"
                   "DIR/checkpoint.pt (the latest; Ctrl-C saves it too) and DIR/checkpoint-<steps>.pt at the interval.\n"
                   "Run the result with --policy torch:DIR/checkpoint.pt in swarm episode, swarm run or swarm policy.");
  parser.option("--algo", "NAME", std::string("the learner: ") + policies::kAlgorithms, &a.algorithm);
  parser.option("--scenario", "FILE", "the scenario to train on", &a.scenario_path);
  parser.option("--features", "PRESET", std::string("ablation preset, overriding the scenario's: ") + core::kFeaturePresets,
                &a.features);
  parser.option("--steps", "N", "environment steps in total (a resumed run counts on to N)", &a.steps);
  parser.option("--envs", "E", "environments stepped side by side (default 8)", &a.envs);
  parser.option("--seed", "S", "seed of the networks, the episodes and the sampling (default 0)", &a.seed);
  parser.option("--out", "DIR", "the run's folder", &a.out);
  parser.flag("--resume", "continue the run in --out from its checkpoint.pt, with its own settings", &a.resume);
  parser.option("--init", "PATH",
                "start a new run from the networks of this checkpoint (or run folder), trained with the same algorithm, "
                "encoder, features, grid and UAVs; the optimiser, counters and settings are this run's",
                &a.init);
  parser.option("--encoder", "NAME", "compact (default: an MLP over a window, a pooled map and scalars built in C++), window (a CNN over a window and a pooled map) or paper (a CNN over the map)",
                &a.encoder);
  parser.option("--threads", "N", "update workers, each on one libtorch thread (default 2; results are the same for any N)", &a.threads);
  parser.option("--checkpoint-every", "N", "environment steps between numbered checkpoints (default 100000)",
                &a.checkpoint_every);
  parser.option("--time-limit", "MIN", "stop (with a checkpoint) after the first update past MIN minutes", &a.time_limit);
  parser.option("--imitate", "N", "PPO/MAPPO: for the first N env steps act as coverage-greedy and clone it (default 0)",
                &a.imitate);
  parser.option("--lr", "X", "Adam learning rate (default 5e-4)", &a.lr);
  parser.option("--lr-anneal", "N", "the learning rate falls linearly to 0 at N env steps (default: constant)",
                &a.lr_anneal);
  parser.option("--rollout", "T", "steps per environment between updates (default 128; QMIX 64)", &a.rollout);
  parser.option("--epochs", "N", "passes over each rollout (default 4)", &a.epochs);
  parser.option("--batch", "N", "transitions per minibatch (default 256; joint steps for MAPPO and QMIX)", &a.batch);
  parser.option("--entropy-coef", "X", "entropy bonus coefficient (default 0.01)", &a.entropy);
  parser.option("--entropy-anneal", "N", "PPO/MAPPO: the entropy coefficient falls linearly to 0 at N env steps (default: constant)",
                &a.entropy_anneal);
  parser.option("--gamma", "X", "discount factor (default 0.9; QMIX 0.95)", &a.gamma);
  parser.option("--gae-lambda", "X", "PPO/MAPPO: λ of the advantage estimate (default 0.95)", &a.gae_lambda);
  parser.option("--hidden", "N,M", "the compact encoder's two layer widths (default 128,64)", &a.hidden);
  parser.option("--window-radius", "R", "the compact input's egocentric window: (2R+1)² cells (default 5)",
                &a.window_radius);
  parser.option("--pooled", "P", "the compact input's pooled map: P × P blocks, P at most the grid side (default 8)",
                &a.pooled);
  parser.option("--max-grad-norm", "X", "gradient clipping norm (default 0.5; QMIX 10)", &a.grad_norm);
  parser.option("--replay", "N", "QMIX: joint steps the replay keeps as network inputs (default 100000)", &a.replay);
  parser.option("--epsilon-steps", "N", "QMIX: env steps over which ε falls from 1 to 0.05 (default 200000)",
                &a.epsilon_steps);
  parser.option("--target-interval", "N", "QMIX: gradient steps between target syncs (default 200)", &a.target_interval);
  parser.option("--n-step", "N", "QMIX: steps of reward before the TD target bootstraps (default 5)", &a.n_step);
  parser.flag("--no-dueling", "QMIX: utilities from one head, not from a value and an advantage head",
              &a.plain_utilities);
  parser.flag("--joint-clip", "ablation: one gradient clip over actor and critic together (the rule before the fix)",
              &a.joint_clip);
  parser.flag("--no-time-left", "ablation: hold the compact input's time-left scalar at 1", &a.no_time_left);
  parser.flag("--replay-by-episode", "ablation, QMIX: draw an episode uniformly, then a step (the rule before the fix)",
              &a.replay_by_episode);
  parser.flag("--no-double-q", "QMIX: choose the next action with the target utilities, not the online ones",
              &a.single_q);
  parser.repeated("--set", "KEY=VALUE", "override a scenario key (repeatable)", &a.overrides);
  parser.flag("--quiet", "print no progress", &a.quiet);
  if (!parser.parse(args)) return 0;
  if (a.algorithm.empty()) throw UsageError(std::string("--algo is required; allowed: ") + policies::kAlgorithms);
  if (a.scenario_path.empty()) throw UsageError("--scenario FILE is required");
  if (a.steps.empty()) throw UsageError("--steps N is required");
  if (a.out.empty()) throw UsageError("--out DIR is required");
  refuse_ignored_flags(a);

  policies::TrainOptions o;
  o.algorithm = a.algorithm;
  o.scenario = core::load_scenario_file(a.scenario_path, a.overrides);
  if (!a.features.empty()) o.scenario.features = core::features_preset(a.features);
  o.encoder = a.encoder.empty() ? "compact" : a.encoder;
  o.steps = static_cast<long long>(to_unsigned("--steps", a.steps, 1, 1'000'000'000'000ULL));
  o.envs = a.envs.empty() ? 8 : static_cast<int>(to_unsigned("--envs", a.envs, 1, 1024));
  o.seed = a.seed.empty() ? 0 : to_unsigned("--seed", a.seed, 0, INT64_MAX);
  o.out = a.out;
  o.resume = a.resume;
  o.init = a.init;
  o.threads = static_cast<int>(to_unsigned("--threads", a.threads, 1, 256));
  o.checkpoint_every = static_cast<long long>(to_unsigned("--checkpoint-every", a.checkpoint_every, 1, 1'000'000'000'000ULL));
  if (!a.time_limit.empty()) o.time_limit = 60.0 * to_real("--time-limit", a.time_limit, 0.01, 1e6);
  auto& h = o.hyper;
  h = policies::default_hyperparameters(o.algorithm);
  if (!a.lr.empty()) h.learning_rate = to_real("--lr", a.lr, 1e-8, 1.0);
  if (!a.lr_anneal.empty())
    h.lr_anneal_steps = static_cast<long long>(to_unsigned("--lr-anneal", a.lr_anneal, 1, 1'000'000'000'000ULL));
  if (!a.rollout.empty()) h.rollout = static_cast<int>(to_unsigned("--rollout", a.rollout, 1, 100000));
  if (!a.epochs.empty()) h.epochs = static_cast<int>(to_unsigned("--epochs", a.epochs, 1, 1000));
  if (!a.batch.empty()) h.batch = static_cast<int>(to_unsigned("--batch", a.batch, 1, 1000000));
  if (!a.entropy.empty()) h.entropy_coef = to_real("--entropy-coef", a.entropy, 0.0, 10.0);
  if (!a.entropy_anneal.empty())
    h.entropy_anneal_steps =
        static_cast<long long>(to_unsigned("--entropy-anneal", a.entropy_anneal, 1, 1'000'000'000'000ULL));
  if (!a.gamma.empty()) h.gamma = to_real("--gamma", a.gamma, 0.0, 1.0);
  if (!a.gae_lambda.empty()) h.gae_lambda = to_real("--gae-lambda", a.gae_lambda, 0.0, 1.0);
  if (!a.hidden.empty()) {
    const auto widths = to_int_list("--hidden", a.hidden, 1, policies::kMaxHidden);
    if (widths.size() != 2) throw UsageError("--hidden takes two widths, e.g. 128,64; got '" + a.hidden + "'");
    h.hidden = widths[0];
    h.hidden2 = widths[1];
  }
  set_compact_input(a, o.scenario.grid_size, h);
  if (!a.grad_norm.empty()) h.max_grad_norm = to_real("--max-grad-norm", a.grad_norm, 1e-6, 1e6);
  if (!a.replay.empty()) h.replay_capacity = static_cast<int>(to_unsigned("--replay", a.replay, 1, 10'000'000));
  if (!a.epsilon_steps.empty())
    h.epsilon_steps = static_cast<long long>(to_unsigned("--epsilon-steps", a.epsilon_steps, 0, 1'000'000'000'000ULL));
  if (!a.target_interval.empty())
    h.target_interval = static_cast<int>(to_unsigned("--target-interval", a.target_interval, 1, 100'000'000));
  if (!a.n_step.empty()) h.n_step = static_cast<int>(to_unsigned("--n-step", a.n_step, 1, 10000));
  if (!a.imitate.empty())
    h.imitation_steps = static_cast<long long>(to_unsigned("--imitate", a.imitate, 0, 1'000'000'000'000ULL));
  h.double_q = !a.single_q;
  h.joint_clip = a.joint_clip;
  h.no_time_left = a.no_time_left;
  h.replay_by_episode = a.replay_by_episode;
  if (a.plain_utilities) h.dueling = false;

  const std::vector<std::pair<std::string, std::pair<std::string, bool>>> settings = {
      {"--envs", {"envs", !a.envs.empty()}},
      {"--seed", {"seed", !a.seed.empty()}},
      {"--encoder", {"encoder", !a.encoder.empty()}},
      {"--lr", {"learning_rate", !a.lr.empty()}},
      {"--lr-anneal", {"lr_anneal_steps", !a.lr_anneal.empty()}},
      {"--rollout", {"rollout", !a.rollout.empty()}},
      {"--epochs", {"epochs", !a.epochs.empty()}},
      {"--batch", {"batch", !a.batch.empty()}},
      {"--entropy-coef", {"entropy_coef", !a.entropy.empty()}},
      {"--entropy-anneal", {"entropy_anneal_steps", !a.entropy_anneal.empty()}},
      {"--gamma", {"gamma", !a.gamma.empty()}},
      {"--gae-lambda", {"gae_lambda", !a.gae_lambda.empty()}},
      {"--hidden", {"hidden", !a.hidden.empty()}},
      {"--hidden", {"hidden2", !a.hidden.empty()}},
      {"--window-radius", {"compact_window", !a.window_radius.empty()}},
      {"--pooled", {"compact_pooled", !a.pooled.empty()}},
      {"--max-grad-norm", {"max_grad_norm", !a.grad_norm.empty()}},
      {"--replay", {"replay_capacity", !a.replay.empty()}},
      {"--epsilon-steps", {"epsilon_steps", !a.epsilon_steps.empty()}},
      {"--target-interval", {"target_interval", !a.target_interval.empty()}},
      {"--n-step", {"n_step", !a.n_step.empty()}},
      {"--imitate", {"imitation_steps", !a.imitate.empty()}},
      {"--no-dueling", {"dueling", a.plain_utilities}},
      {"--no-double-q", {"double_q", a.single_q}},
      {"--joint-clip", {"joint_clip", a.joint_clip}},
      {"--no-time-left", {"no_time_left", a.no_time_left}},
      {"--replay-by-episode", {"replay_by_episode", a.replay_by_episode}}};
  for (const auto& [flag, setting] : settings)
    if (setting.second) o.given_settings.emplace_back(flag, setting.first);
  note_rounding(o);

  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  std::unique_ptr<ProgressBar> bar;
  // Without a terminal (logs, CI), a status line every 30 s instead of the bar.
  const bool terminal = isatty(STDERR_FILENO);
  auto last_line = std::chrono::steady_clock::now();
  const auto result = policies::train(o, [&](const policies::TrainProgress& p) {
    if (a.quiet) return;
    if (!bar) bar = std::make_unique<ProgressBar>("env steps", p.total_steps, true, p.env_steps);
    char rate[64];
    std::snprintf(rate, sizeof rate, "%.0f steps/s  ", p.steps_per_second);
    if (terminal) {
      bar->update(p.env_steps, describe(p));
    } else if (std::chrono::steady_clock::now() - last_line > std::chrono::seconds(30) || p.env_steps >= p.total_steps) {
      last_line = std::chrono::steady_clock::now();
      std::fprintf(stderr, "%lld/%lld env steps  %s%s\n", p.env_steps, p.total_steps, rate, describe(p).c_str());
    }
  });
  bar.reset();
  std::printf("%s %lld env steps (%lld updates) in %.0f s this session; checkpoint %s\n",
              result.interrupted ? "interrupted at" : result.out_of_time ? "out of time at" : "trained", result.env_steps, result.updates, result.seconds,
              result.checkpoint.c_str());
  if (result.interrupted) std::printf("continue with: swarm train ... --out %s --resume\n", o.out.c_str());
  return result.interrupted ? 130 : 0;
}

}  // namespace swarm::cli
