#include "policies/torch_policy.hpp"

#include <ATen/Parallel.h>
#include <torch/script.h>

#include <sstream>
#include <stdexcept>

#include <filesystem>

#include "core/grid.hpp"
#include "core/rng.hpp"
#include "policies/checkpoint.hpp"
#include "policies/actor_policy.hpp"
#include "policies/networks.hpp"
#include "policies/qmix.hpp"
#include "policies/torch_archive.hpp"
#include "policies/train.hpp"

namespace swarm::policies {

namespace {

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

// What went wrong, in one line: a c10::Error without its backtrace. libtorch
// throws more than c10::Error on a bad file (the TorchScript compiler's
// ErrorReport, "Argument passed to at() was not in the map.", ...), so
// callers catch std::exception.
std::string reason(const std::exception& e) {
  if (const auto* c10 = dynamic_cast<const c10::Error*>(&e)) return first_line(c10->what_without_backtrace());
  return first_line(e.what());
}

std::string describe(const c10::IValue& value) {
  if (!value.isTensor()) return "a " + value.tagKind();
  std::ostringstream out;
  out << "a " << value.toTensor().scalar_type() << " tensor of shape " << value.toTensor().sizes();
  return out.str();
}

class TorchScriptPolicy final : public Policy {
 public:
  TorchScriptPolicy(torch::jit::Module module, std::string path, const agents::ObservationLayout& layout, bool argmax)
      : module_(std::move(module)), path_(std::move(path)), layout_(layout), argmax_(argmax) {}

  std::string name() const override { return (argmax_ ? "torch-argmax:" : "torch:") + path_; }
  void reset(std::uint64_t seed) override { rng_.reseed(seed); }

  int act(const agents::ObservationView& observation) override {
    torch::NoGradGuard no_grad;
    const auto logits = module_.forward({as_batch(observation, layout_, name(), scratch_)}).toTensor();
    return argmax_ ? argmax_action(logits) : sample_action(logits, rng_);
  }

 private:
  torch::jit::Module module_;
  std::string path_;
  agents::ObservationLayout layout_;
  bool argmax_;
  std::vector<float> scratch_;
  core::Rng rng_;
};

// Loads `path` as a libtorch archive with a swarm record; false when it is
// none (e.g. a TorchScript module). A record of a format this build does not
// read throws, naming it.
bool read_swarm_file(const std::string& path, torch::serialize::InputArchive& archive, learn::CheckpointMeta& meta) {
  try {
    archive.load_from(path);
  } catch (const std::exception&) {
    return false;
  }
  try {
    return learn::read_meta(archive, meta);
  } catch (const std::exception& e) {
    throw std::invalid_argument("'" + path + "' has a malformed swarm record (" + reason(e) + ")");
  }
}

std::unique_ptr<Policy> load_checkpoint_policy(torch::serialize::InputArchive& archive, const learn::CheckpointMeta& meta,
                                               const std::string& path, const core::Scenario& scenario, int uav,
                                               bool argmax) {
  const std::string differences = learn::misfit(meta, scenario);
  if (!differences.empty())
    throw std::invalid_argument("checkpoint '" + path + "' (" + meta.algorithm + ", trained on " + meta.scenario +
                                ") does not fit " + scenario.source + ": " + differences);
  if (meta.algorithm != "ppo" && meta.algorithm != "mappo" && meta.algorithm != "qmix")
    throw std::invalid_argument("checkpoint '" + path + "' holds algorithm '" + meta.algorithm +
                                "', which this build cannot run as a policy");
  const learn::EncoderSpec spec = learn::make_encoder_spec(meta.encoder, scenario, meta.hyper);
  // The compact encoder's widths come from the file: its weights must be in
  // the file too, so a file too small for them lies (and would have us build
  // networks of any size before loading refuses them).
  if (spec.kind == learn::EncoderKind::kCompact) {
    const double weights = static_cast<double>(spec.input().floats()) * spec.hidden +
                           static_cast<double>(spec.hidden) * spec.hidden2;
    const auto bytes = static_cast<double>(std::filesystem::file_size(path));
    if (4.0 * weights > bytes)
      throw std::invalid_argument("checkpoint '" + path + "' claims networks of " +
                                  std::to_string(static_cast<long long>(weights)) + " weights (hidden " +
                                  std::to_string(spec.hidden) + "," + std::to_string(spec.hidden2) +
                                  ") but holds only " + std::to_string(static_cast<long long>(bytes)) + " bytes");
  }
  if (meta.algorithm == "qmix") return learn::make_qmix_policy(archive, spec, meta.uavs, meta.hyper.dueling, uav, path);
  return std::make_unique<ActorPolicy>(learn::load_actor(archive, meta.algorithm, spec, uav), path, spec.input(),
                                       argmax);
}

// A file that is not one of our archives, loaded as TorchScript, or refused.
torch::jit::Module load_torchscript(const std::string& path) {
  try {
    return torch::jit::load(path);
  } catch (const std::exception& e) {
    throw std::invalid_argument("'" + path + "' is neither a swarm checkpoint nor a TorchScript module (" + reason(e) +
                                ")");
  }
}

}  // namespace

std::unique_ptr<Policy> load_torch_policy(const std::string& given, const core::Scenario& scenario, int uav,
                                          bool argmax) {
  learn::configure_cpu(1);  // inference in agents and episodes runs on one thread
  const std::string path = learn::checkpoint_file(given);
  if (!std::filesystem::exists(path)) throw std::invalid_argument("no policy file '" + path + "'");
  learn::check_torch_archive(path);  // before libtorch reads a byte of it
  const auto layout = agents::ObservationLayout::make(scenario);
  {
    torch::serialize::InputArchive archive;
    learn::CheckpointMeta meta;
    if (read_swarm_file(path, archive, meta)) {
      // A hostile file fails anywhere in here (a network it lacks, an encoder
      // it names wrong, libtorch refusing a tensor): say which file, always.
      try {
        return load_checkpoint_policy(archive, meta, path, scenario, uav, argmax);
      } catch (const std::exception& e) {
        const bool names_it = dynamic_cast<const std::invalid_argument*>(&e) &&
                              std::string(e.what()).find(path) != std::string::npos;
        if (names_it) throw;
        throw std::invalid_argument("checkpoint '" + path + "' cannot act: " + reason(e));
      }
    }
  }  // not an archive of ours: try it as TorchScript below
  torch::jit::Module module = load_torchscript(path);
  module.eval();
  // The contract, checked once: a batch of two observations gives [2, 5] logits.
  std::ostringstream expected;
  expected << "forward(float32 [2, " << layout.channels << ", " << layout.size << ", " << layout.size << "])";
  c10::IValue out;
  try {
    torch::NoGradGuard no_grad;
    out = module.forward({torch::zeros({2, layout.channels, layout.size, layout.size})});
  } catch (const std::exception& e) {
    throw std::invalid_argument("TorchScript module '" + path + "' does not fit this scenario: " + expected.str() +
                                " failed: " + first_line(e.what()) + "; the contract is [B, C, L, L] -> [B, 5] logits");
  }
  const bool fits = out.isTensor() && out.toTensor().dim() == 2 && out.toTensor().size(0) == 2 &&
                    out.toTensor().size(1) == core::kActionCount && out.toTensor().is_floating_point();
  if (!fits)
    throw std::invalid_argument("TorchScript module '" + path + "' does not fit: " + expected.str() + " returned " +
                                describe(out) + "; the contract is [B, C, L, L] -> [B, 5] logits");
  return std::make_unique<TorchScriptPolicy>(std::move(module), path, layout, argmax);
}

ExportResult export_policy(const std::string& given, const std::string& out) {
  namespace fs = std::filesystem;
  const std::string path = learn::checkpoint_file(given);
  if (!fs::exists(path)) throw std::invalid_argument("no checkpoint '" + path + "'");
  if (const std::string why = learn::torch_archive_problem(path); !why.empty())
    throw std::invalid_argument("'" + path + "' is not a swarm checkpoint (" + why + ")");
  torch::serialize::InputArchive archive;
  learn::CheckpointMeta meta;
  if (!read_swarm_file(path, archive, meta)) throw std::invalid_argument("'" + path + "' is not a swarm checkpoint");
  // The networks are rebuilt on the grid and features they were trained on.
  core::Scenario scenario;
  scenario.grid_size = meta.grid_size;
  scenario.uav_count = meta.uavs;
  scenario.features = learn::features_from_names(meta.features);
  const learn::EncoderSpec spec = learn::make_encoder_spec(meta.encoder, scenario, meta.hyper);
  torch::serialize::OutputArchive policy;
  meta.contents = "policy";
  learn::write_meta(policy, meta);
  if (meta.algorithm == "qmix") {
    const learn::Utility utility = learn::load_utility(archive, spec, meta.uavs, meta.hyper.dueling, path);
    torch::serialize::OutputArchive saved;
    utility->save(saved);
    policy.write("utility", saved);
  } else {
    learn::ActorCriticSet nets(meta.algorithm, spec, meta.uavs);
    nets.load_actors(archive);
    nets.save_actors(policy);
  }
  fs::create_directories(fs::absolute(out).parent_path());
  learn::save_atomically(policy, out);
  return {meta.algorithm, meta.encoder, path, static_cast<long long>(fs::file_size(path)),
          static_cast<long long>(fs::file_size(out))};
}

std::string describe_torch_file(const std::string& given) {
  const std::string path = learn::checkpoint_file(given);
  if (!std::filesystem::exists(path)) throw std::invalid_argument("no policy file '" + path + "'");
  learn::check_torch_archive(path);
  torch::serialize::InputArchive archive;
  learn::CheckpointMeta meta;
  if (read_swarm_file(path, archive, meta)) {
    std::ostringstream out;
    out.setf(std::ios::fixed);
    out.precision(1);
    out << meta.algorithm << " " << (meta.contents == "policy" ? "policy file" : "full checkpoint") << ", format "
        << meta.format << ", encoder " << meta.encoder << ", features " << meta.features << ", grid " << meta.grid_size
        << ", " << meta.uavs << (meta.uavs == 1 ? " UAV" : " UAVs") << "; trained " << meta.env_steps << " env steps in "
        << meta.seconds / 60.0 << " min, seed " << meta.seed << ", on " << meta.scenario
        << (meta.init.empty() ? "" : ", from " + meta.init);
    return out.str();
  }
  load_torchscript(path);
  return "TorchScript module (forward: [B, C, L, L] observation planes -> [B, 5] logits)";
}

std::string torch_file_report(const std::string& given) {
  const std::string path = learn::checkpoint_file(given);
  std::string report = path + "\n  " + describe_torch_file(path) + "\n";
  torch::serialize::InputArchive archive;
  learn::CheckpointMeta meta;
  if (!read_swarm_file(path, archive, meta)) return report;
  std::ostringstream out;
  out << "training:\n  env_steps = " << meta.env_steps << "\n  updates = " << meta.updates << "\n  episodes = "
      << meta.episodes << "\n  seconds = " << meta.seconds << "\n  envs = " << meta.envs << "\n  seed = " << meta.seed
      << "\n  scenario = " << meta.scenario << "\n  channels = " << meta.channels
      << (meta.init.empty() ? "" : "\n  init = " + meta.init) << "\nhyperparameters:\n";
  for (const auto& key : learn::hyperparameter_keys()) out << "  " << key << " = " << learn::hyperparameter_text(meta.hyper, key) << "\n";
  return report + out.str();
}

}  // namespace swarm::policies
