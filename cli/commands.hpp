#pragma once
#include <string>
#include <vector>

namespace swarm::cli {

// Each returns the process exit code; usage errors throw UsageError.
int episode_command(const std::vector<std::string>& args);
int bench_command(const std::vector<std::string>& args);
int keys_command(const std::vector<std::string>& args);
int compare_command(const std::vector<std::string>& args);
int run_command(const std::vector<std::string>& args);
int policy_command(const std::vector<std::string>& args);
int train_command(const std::vector<std::string>& args);   // built with libtorch only
int export_command(const std::vector<std::string>& args);  // built with libtorch only
int info_command(const std::vector<std::string>& args);    // built with libtorch only

}  // namespace swarm::cli
