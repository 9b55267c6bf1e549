#include "policies/torch_policy.hpp"

#include <ATen/Parallel.h>
#include <torch/script.h>

#include <sstream>
#include <stdexcept>

#include "core/grid.hpp"
#include "core/rng.hpp"

namespace swarm::policies {

namespace {

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

std::string describe(const c10::IValue& value) {
  if (!value.isTensor()) return "a " + value.tagKind();
  std::ostringstream out;
  out << "a " << value.toTensor().scalar_type() << " tensor of shape " << value.toTensor().sizes();
  return out.str();
}

class TorchScriptPolicy final : public Policy {
 public:
  TorchScriptPolicy(torch::jit::Module module, std::string path, const agents::ObservationLayout& layout)
      : module_(std::move(module)), path_(std::move(path)), layout_(layout) {}

  std::string name() const override { return "torch:" + path_; }
  void reset(std::uint64_t seed) override { rng_.reseed(seed); }

  int act(const agents::ObservationView& observation) override {
    if (!observation.data) throw std::invalid_argument("policy " + name() + " needs observations, but none are built");
    torch::NoGradGuard no_grad;
    const auto input = torch::from_blob(const_cast<float*>(observation.data),
                                        {1, layout_.channels, layout_.size, layout_.size}, torch::kFloat32);
    const auto logits = module_.forward({input}).toTensor().to(torch::kFloat64).reshape({core::kActionCount});
    const auto probabilities = torch::softmax(logits, 0);
    const double* p = probabilities.data_ptr<double>();
    // Inverse-CDF draw from the policy's own stream.
    const double u = rng_.uniform();
    double cumulative = 0.0;
    for (int a = 0; a < core::kActionCount - 1; ++a) {
      cumulative += p[a];
      if (u < cumulative) return a;
    }
    return core::kActionCount - 1;
  }

 private:
  torch::jit::Module module_;
  std::string path_;
  agents::ObservationLayout layout_;
  core::Rng rng_;
};

}  // namespace

std::unique_ptr<Policy> load_torchscript_policy(const std::string& path, const agents::ObservationLayout& layout) {
  at::set_num_threads(1);  // inference in agents and episodes runs on one thread
  torch::jit::Module module;
  try {
    module = torch::jit::load(path);
  } catch (const c10::Error& e) {
    throw std::invalid_argument("cannot load TorchScript module '" + path + "': " + first_line(e.what_without_backtrace()));
  }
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
  return std::make_unique<TorchScriptPolicy>(std::move(module), path, layout);
}

}  // namespace swarm::policies
