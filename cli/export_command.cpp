// `swarm export`: a shipped policy file from a full checkpoint (docs/learning.md).
#include <cstdio>

#include "cli/args.hpp"
#include "cli/commands.hpp"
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

}  // namespace swarm::cli
