// The one exported symbol of libswarm_torch.so: the table of what needs
// libtorch (policies/torch_plugin.hpp).
#include "cli/commands.hpp"
#include "policies/torch_plugin.hpp"
#include "policies/torch_policy.hpp"

namespace {

using swarm::policies::TorchPlugin;

int command(const std::string& name, const std::vector<std::string>& args) {
  if (name == "train") return swarm::cli::train_command(args);
  if (name == "export") return swarm::cli::export_command(args);
  if (name == "info") return swarm::cli::info_command(args);
  return -1;
}

const TorchPlugin kPlugin{swarm::policies::kTorchPluginVersion,
                          swarm::policies::load_torch_policy,
                          swarm::policies::describe_torch_file,
                          swarm::policies::torch_file_report,
                          command,
                          swarm::cli::train_benchmark};

}  // namespace

extern "C" __attribute__((visibility("default"))) const TorchPlugin* swarm_torch_plugin() { return &kPlugin; }
