#pragma once
#include <string>
#include <vector>

#include "core/scenario.hpp"

namespace swarm::cli {

// Each returns the process exit code; usage errors throw UsageError.
int episode_command(const std::vector<std::string>& args);
int bench_command(const std::vector<std::string>& args);
int keys_command(const std::vector<std::string>& args);
// swarm bench --startup (cli/startup_bench.cpp)
int startup_benchmark(const std::string& scenario, int uav_count, const std::vector<std::string>& policies, int rounds,
                      int domain);
int compare_command(const std::vector<std::string>& args);
int run_command(const std::vector<std::string>& args);
int policy_command(const std::vector<std::string>& args);
int pki_command(const std::vector<std::string>& args);
int view_command(const std::vector<std::string>& args);
int experiment_command(const std::vector<std::string>& args);

// In the libtorch plugin only (cli/torch_plugin_entry.cpp); `swarm` reaches
// them through policies::torch_plugin.
int train_command(const std::vector<std::string>& args);
int export_command(const std::vector<std::string>& args);
int info_command(const std::vector<std::string>& args);
int train_benchmark(const std::string& algorithm, const core::Scenario& scenario, const std::string& scenario_path,
                    double seconds, int threads);

}  // namespace swarm::cli
