#pragma once
// Checkpoints that describe themselves (docs/learning.md): a libtorch archive
// holding a "swarm" record of what was trained on what, the networks, and the
// optimiser state for resumption.
#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

#include "agents/observation.hpp"
#include "core/scenario.hpp"
#include "policies/train.hpp"

namespace swarm::policies::learn {

struct CheckpointMeta {
  std::string algorithm;  // ppo | mappo | qmix
  std::string encoder;    // window | paper
  std::string channels;   // e.g. "m_T,m_N,m_U,B,position,freshness"
  std::string features;   // the feature flags that were on, e.g. "aoi_weighting,freshness_obs,…"
  int grid_size = 0;
  int uavs = 0;
  long long env_steps = 0;
  long long updates = 0;
  long long episodes = 0;  // finished
  long long started = 0;   // begun (seeds the next episode's world)
  double seconds = 0.0;    // training wall time over every session
  std::uint64_t seed = 0;
  int envs = 0;
  std::string scenario;  // where the training scenario came from
  std::string init;      // the checkpoint the networks started from (--init), or empty
  // "full": networks, optimisers (and QMIX's replay), for --resume and --init;
  // "policy": what acting needs alone (`swarm export`).
  std::string contents = "full";
  int format = 0;  // as read; written files carry the newest
  Hyperparameters hyper;
};

std::string channel_names(const agents::ObservationLayout& layout);
std::string feature_names(const core::Features& features);
// The inverse of feature_names ("none" for every flag off).
core::Features features_from_names(const std::string& names);

// A meta describing training on `scenario` (counters zero).
CheckpointMeta describe(const std::string& algorithm, const std::string& encoder, const core::Scenario& scenario);

// Appends "<what>: checkpoint <theirs>, <label> <ours>" to `differences`
// ("; "-separated) when the two differ.
void note_difference(std::string& differences, const char* what, const std::string& theirs, const std::string& ours,
                     const char* label);

// Empty when a checkpoint with `meta` can act in `scenario`; else what differs,
// each difference as "<what>: checkpoint <a>, scenario <b>".
std::string misfit(const CheckpointMeta& meta, const core::Scenario& scenario);

// A hyperparameter as text, by its checkpoint key ("rollout", "gamma", …).
// Throws std::invalid_argument for a key that names none.
std::string hyperparameter_text(const Hyperparameters& hyper, const std::string& key);
// Every hyperparameter's key, in the order a checkpoint stores them.
std::vector<std::string> hyperparameter_keys();

void write_meta(torch::serialize::OutputArchive& archive, const CheckpointMeta& meta);
// False when the archive has no swarm record (e.g. a TorchScript module).
bool read_meta(torch::serialize::InputArchive& archive, CheckpointMeta& meta);

// A run's folder stands for its latest checkpoint, FOLDER/checkpoint.pt; any
// other path is itself.
std::string checkpoint_file(const std::string& path);

// Writes to PATH.tmp and renames, so a reader never sees half a file.
void save_atomically(torch::serialize::OutputArchive& archive, const std::string& path);

}  // namespace swarm::policies::learn
