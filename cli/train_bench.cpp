// `swarm bench --train`: end-to-end training throughput, in the libtorch
// plugin (policies/torch_plugin.hpp).
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "cli/commands.hpp"
#include "cli/summary.hpp"
#include "policies/train.hpp"

namespace swarm::cli {

// End-to-end training throughput of one learner at its default settings, in
// a scratch folder removed afterwards, and where the time went.
int train_benchmark(const std::string& algorithm, const core::Scenario& scenario, const std::string& scenario_path,
                    double seconds, int threads) {
  namespace fs = std::filesystem;
  const fs::path scratch = fs::temp_directory_path() / ("swarm-bench-train-" + std::to_string(::getpid()));
  fs::remove_all(scratch);
  policies::TrainOptions options;
  options.algorithm = algorithm;
  options.scenario = scenario;
  options.hyper = policies::default_hyperparameters(algorithm);
  options.steps = 1LL << 40;
  options.out = scratch.string();
  options.threads = threads;
  options.time_limit = seconds;
  options.checkpoint_every = 1LL << 40;
  policies::TrainResult result;
  try {
    result = policies::train(options, nullptr);
  } catch (...) {
    fs::remove_all(scratch);
    throw;
  }
  fs::remove_all(scratch);
  const double steps_per_second = static_cast<double>(result.env_steps) / result.seconds;
  std::printf("training %s on %s (L=%d, K=%d), encoder %s, %s, default settings\n\n", algorithm.c_str(),
              scenario_path.c_str(), scenario.grid_size, scenario.uav_count, options.encoder.c_str(),
              counted(threads, "update worker").c_str());
  std::printf("%-44s %14lld\n", "env steps", result.env_steps);
  std::printf("%-44s %14.1f\n", "wall seconds (collection and learning)", result.seconds);
  std::printf("%-44s %14.0f\n", "env steps per second, end to end", steps_per_second);
  if (result.flops_per_env_step > 0)
    std::printf("%-44s %14.2f\n", "network MFLOP per env step (estimate)", result.flops_per_env_step / 1e6);
  const auto& t = result.times;
  const double total = t.collect_env + t.collect_inference + t.forward + t.backward + t.optimiser + t.replay;
  std::printf("\n%-44s %10s %10s\n", "where the time went (thread-seconds)", "seconds", "share");
  const std::pair<const char*, double> phases[] = {{"collection: env steps and inputs", t.collect_env},
                                                   {"collection: inference (and critic values)", t.collect_inference},
                                                   {"update: forward", t.forward},
                                                   {"update: backward", t.backward},
                                                   {"update: optimiser (and clipping)", t.optimiser},
                                                   {"update: replay gathering", t.replay}};
  for (const auto& [name, value] : phases)
    std::printf("%-44s %10.2f %9.1f%%\n", name, value, total > 0 ? 100.0 * value / total : 0.0);
  return 0;
}

}  // namespace swarm::cli
