// swarm: the command-line front end. Every error ends here as one line on
// stderr and a non-zero exit code: 2 for bad usage or input, 1 for failures.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "core/scenario.hpp"
#include "policies/torch_plugin.hpp"

namespace {

constexpr const char* kUsage =
    "usage: swarm <command> [options]\n"
    "\n"
    "UAV swarm search under signal-blocked zones (docs/model.md), in process or as processes over DDS.\n"
    "\n"
    "commands:\n"
    "  episode   run episodes of a scenario under a policy and summarise them\n"
    "  compare   play policies on the same seeds: 95% intervals and paired differences\n"
    "  experiment  run, plan or report an experiment manifest (trainings and evaluations)\n"
    "  run       run a scenario as separate processes over Cyclone DDS\n"
    "  train     train a PPO, MAPPO or QMIX policy on a scenario\n"
    "  export    write the small policy file of a training checkpoint\n"
    "  info      print what a checkpoint or policy file holds: its self-description and settings\n"
    "  policy    hot-swap the policy of a UAV in a running `swarm run`\n"
    "  view      a live web page of a run (or a recording's replay): scene, belief map, links, events\n"
    "  bench     measure env steps/s, Dempster fusions/s, decisions and training throughput\n"
    "  keys      list every scenario key, what it allows and its default\n"
    "\n"
    "Run 'swarm <command> --help' for a command's options.\n";

using Command = int (*)(const std::vector<std::string>&);

// The commands that need libtorch run in its plugin, loaded only for them.
int in_torch_plugin(const char* name, const std::vector<std::string>& args) {
  return swarm::policies::torch_plugin(std::string("swarm ") + name).command(name, args);
}
int train(const std::vector<std::string>& args) { return in_torch_plugin("train", args); }
int export_file(const std::vector<std::string>& args) { return in_torch_plugin("export", args); }
int info(const std::vector<std::string>& args) { return in_torch_plugin("info", args); }

struct NamedCommand {
  const char* name;
  Command run;
};
const NamedCommand kCommands[] = {
    {"episode", swarm::cli::episode_command}, {"compare", swarm::cli::compare_command},
    {"experiment", swarm::cli::experiment_command},
    {"run", swarm::cli::run_command},         {"train", train},
    {"export", export_file},                  {"info", info},
    {"policy", swarm::cli::policy_command},   {"bench", swarm::cli::bench_command},
    {"view", swarm::cli::view_command},       {"keys", swarm::cli::keys_command},
    {"pki", swarm::cli::pki_command}};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  try {
    for (const auto& c : kCommands) {
      if (command == c.name) return c.run(args);
    }
    std::string allowed;
    for (const auto& c : kCommands) allowed += (allowed.empty() ? "" : ", ") + std::string(c.name);
    std::fprintf(stderr, "swarm: unknown command '%s'; allowed: %s (see swarm --help)\n", command.c_str(), allowed.c_str());
    return 2;
  } catch (const swarm::cli::UsageError& e) {
    std::fprintf(stderr, "swarm %s: %s\n", command.c_str(), e.what());
    return 2;
  } catch (const swarm::core::ScenarioError& e) {
    std::fprintf(stderr, "swarm %s: bad scenario: %s\n", command.c_str(), e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "swarm %s: %s\n", command.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarm %s: error: %s\n", command.c_str(), e.what());
    return 1;
  }
}
