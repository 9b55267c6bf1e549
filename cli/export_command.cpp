// `swarm export`: a shipped policy file from a full checkpoint (docs/learning.md).
#include <cstdio>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "policies/torch_policy.hpp"
#include "policies/train.hpp"

namespace swarm::cli {

int export_command(const std::vector<std::string>& args) {
  std::string out, checkpoint;
  ArgParser parser("swarm export CHECKPOINT --out FILE",
                   "Writes what acting needs from a checkpoint of swarm train (or a run's folder): its self-description\n"
                   "and the actors (PPO, MAPPO) or utilities (QMIX), without critics, mixer, optimiser state or replay.\n"
                   "The file runs as --policy torch:FILE like the checkpoint; --resume and --init need the full one.");
  parser.option("--out", "FILE", "the policy file to write", &out);
  parser.positional("CHECKPOINT", "a checkpoint of swarm train, or a run's folder", &checkpoint);
  if (!parser.parse(args)) return 0;
  if (out.empty()) throw UsageError("--out FILE is required");
  const auto result = policies::export_policy(checkpoint, out);
  std::printf("exported the %s %s policy of %s to %s: %lld bytes (checkpoint %lld bytes)\n", result.algorithm.c_str(),
              result.encoder.c_str(), result.source.c_str(), out.c_str(), result.bytes_after, result.bytes_before);
  return 0;
}

int info_command(const std::vector<std::string>& args) {
  std::string file;
  ArgParser parser("swarm info FILE",
                   "Prints what a checkpoint, a policy file of swarm export, a run's folder or a TorchScript module\n"
                   "holds: its algorithm, contents, encoder, features and training, and every hyperparameter.");
  parser.positional("FILE", "a checkpoint, policy file or run folder of swarm train, or a TorchScript module", &file);
  if (!parser.parse(args)) return 0;
  if (file.empty()) throw UsageError("name the FILE to describe");
  std::fputs(policies::torch_file_report(file).c_str(), stdout);
  return 0;
}

}  // namespace swarm::cli
