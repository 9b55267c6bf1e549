#pragma once
// What every learning algorithm gives the training loop of `swarm train`
// (trainer.cpp): an iteration of collection and update, its state for a
// checkpoint, and its own metrics columns. Internal to policies/.
#include <torch/torch.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "policies/checkpoint.hpp"
#include "policies/train.hpp"
#include "policies/vector_env.hpp"

namespace swarm::policies::learn {

// Seconds spent in a phase, added to a TrainTimes field when it ends.
class PhaseTimer {
 public:
  explicit PhaseTimer(double& total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~PhaseTimer() { total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;

 private:
  double& total_;
  std::chrono::steady_clock::time_point start_;
};

class Learner {
 public:
  virtual ~Learner() = default;
  // Collects and learns once; false when a stop was requested mid-collection
  // (the networks are then those of the last whole iteration).
  virtual bool iterate() = 0;
  virtual long long steps_per_iteration() const = 0;
  // Networks, optimisers and whatever else resumption needs (not the meta).
  virtual void save(torch::serialize::OutputArchive& archive) = 0;
  virtual std::string csv_header() const = 0;  // the algorithm's columns, comma-separated
  virtual std::string csv_values() const = 0;  // this iteration's, in that order
  virtual const VectorEnv& envs() const = 0;
  // Estimated FLOPs of the networks per environment step (0 when not counted).
  virtual double flops_per_env_step() const { return 0.0; }

  CheckpointMeta meta;  // counters are kept by the loop
  TrainTimes times;     // where this session's time went
};

// For --resume: loads OUT/checkpoint.pt into `archive` and returns its meta,
// after checking it describes the same kind of run as `wanted`. For a fresh
// run: refuses an OUT that already holds one and returns `wanted` with the
// options' seed, environments and hyperparameters.
CheckpointMeta start_or_resume(const TrainOptions& options, const CheckpointMeta& wanted,
                               torch::serialize::InputArchive& archive);

// For --init: loads that checkpoint into `archive`, after checking it was
// trained as `wanted` will be (algorithm, encoder, features, grid, UAVs);
// false when the run has no --init.
bool open_init(const TrainOptions& options, const CheckpointMeta& wanted, torch::serialize::InputArchive& archive);

// A permutation of 0..n-1 from our own stream, so that runs reproduce.
std::vector<std::int64_t> shuffled(std::int64_t n, core::Rng& rng);

// The learners, constructed fresh or from the archive start_or_resume loaded.
std::unique_ptr<Learner> make_ppo_learner(const TrainOptions& options);
std::unique_ptr<Learner> make_qmix_learner(const TrainOptions& options);

}  // namespace swarm::policies::learn
