#pragma once
// libtorch lives in one plugin, libswarm_torch.so beside the executables,
// loaded on first use: by a torch: policy, or by the commands that train or
// read checkpoints. Everything else (swarm --help, swarm keys, a greedy
// swarm-agent) starts without it: ~1 s and ~150 MB less a process
// (BENCHMARKS.md, "Start-up"). No libtorch header here.
#include <memory>
#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "policies/policy.hpp"

namespace swarm::policies {

// The plugin's functions. Exceptions thrown inside them reach the caller as
// they would from a linked library.
struct TorchPlugin {
  int version;  // kTorchPluginVersion of the build that made the plugin
  // load_torch_policy (torch_policy.hpp)
  std::unique_ptr<Policy> (*load_policy)(const std::string& path, const core::Scenario& scenario, int uav,
                                         bool argmax);
  // describe_torch_file and torch_file_report (torch_policy.hpp)
  std::string (*describe_file)(const std::string& path);
  std::string (*file_report)(const std::string& path);
  // The libtorch commands of `swarm`: train, export, info; -1 for another name.
  int (*command)(const std::string& name, const std::vector<std::string>& args);
  // `swarm bench --train`: end-to-end training throughput and its phases.
  int (*train_benchmark)(const std::string& algorithm, const core::Scenario& scenario,
                         const std::string& scenario_path, double seconds, int threads);
};
constexpr int kTorchPluginVersion = 1;

// The plugin, loaded once per process: $SWARM_TORCH_PLUGIN if set, otherwise
// libswarm_torch.so in the executable's directory. Throws
// std::invalid_argument naming `what_needs_it` and the file when it is
// missing (a build without libtorch), cannot load, or is of another version.
const TorchPlugin& torch_plugin(const std::string& what_needs_it);

// Whether the plugin has been loaded into this process (for tests and
// benchmarks of lean start-up).
bool torch_plugin_loaded();

}  // namespace swarm::policies
