#include "policies/networks.hpp"

#include <ATen/Parallel.h>
#include <dlfcn.h>
#include <malloc.h>
#include <stdlib.h>

#include <cmath>
#include <stdexcept>

#include "core/grid.hpp"

namespace swarm::policies::learn {

namespace nn = torch::nn;

EncoderSpec make_encoder_spec(const std::string& encoder, const core::Scenario& scenario, const Hyperparameters& hyper) {
  EncoderSpec spec;
  spec.kind = parse_encoder(encoder);
  spec.layout = agents::ObservationLayout::make(scenario);
  spec.compact_window = hyper.compact_window;
  spec.compact_pooled = hyper.compact_pooled;
  spec.hidden = hyper.hidden;
  spec.hidden2 = hyper.hidden2;
  spec.time_left = !hyper.no_time_left;
  return spec;
}

namespace {

nn::Conv2d conv(int in, int out, int kernel, int stride, int padding) {
  return nn::Conv2d(nn::Conv2dOptions(in, out, kernel).stride(stride).padding(padding));
}

// Output side of a convolution over `side` cells.
int conv_side(int side, int kernel, int stride, int padding) { return (side + 2 * padding - kernel) / stride + 1; }

}  // namespace

namespace {

void orthogonal_init_one(nn::Module& module, double gain) {
  auto* linear = dynamic_cast<nn::LinearImpl*>(&module);
  auto* convolution = dynamic_cast<nn::Conv2dImpl*>(&module);
  if (!linear && !convolution) return;
  torch::NoGradGuard no_grad;
  auto& weight = linear ? linear->weight : convolution->weight;
  auto& bias = linear ? linear->bias : convolution->bias;
  nn::init::orthogonal_(weight, gain);
  if (bias.defined()) bias.zero_();
}

// oneDNN reads DNNL_MAX_CPU_ISA once, at its first kernel choice. Every x86-64
// CPU the project targets has AVX2; overwrite = 0 keeps a value the user set.
void pin_convolution_kernels() { setenv("DNNL_MAX_CPU_ISA", "AVX2", 0); }

}  // namespace

void configure_cpu(int threads) {
  pin_convolution_kernels();
  at::set_num_threads(threads);
  using SetThreads = void (*)(int);
  if (auto* set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(threads);
}

void keep_freed_tensor_memory() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

double linear_flops(const nn::Module& module) {
  double flops = 0;
  for (const auto& p : module.named_parameters())
    if (p.value().dim() == 2) flops += 2.0 * static_cast<double>(p.value().numel());
  return flops;
}

// Children by modules(include_self=false): a module under construction is not
// yet held by a shared_ptr.
void orthogonal_init(nn::Module& module, double gain) {
  orthogonal_init_one(module, gain);
  for (auto& sub : module.modules(/*include_self=*/false)) orthogonal_init_one(*sub, gain);
}

std::vector<std::int64_t> batch_shape(std::initializer_list<std::int64_t> lead, const InputSpec& input) {
  std::vector<std::int64_t> shape(lead);
  const auto one = input.shape();
  shape.insert(shape.end(), one.begin(), one.end());
  return shape;
}

namespace {
nn::Sequential mlp(std::int64_t inputs, int hidden, int hidden2) {
  return nn::Sequential(nn::Linear(inputs, hidden), nn::ReLU(), nn::Linear(hidden, hidden2), nn::ReLU());
}
}  // namespace

EncoderImpl::EncoderImpl(const EncoderSpec& spec) : spec_(spec), input_(spec.input()) {
  const int c = spec.layout.channels;
  const int side = spec.layout.size;
  if (spec.kind == EncoderKind::kCompact) {
    trunk_ = register_module("mlp", mlp(static_cast<std::int64_t>(input_.floats()), spec.hidden, spec.hidden2));
    features_ = spec.hidden2;
  } else if (spec.kind == EncoderKind::kWindow) {
    const int w = 2 * spec.window_radius + 1;
    const int pooled = std::min(spec.pooled, side);
    spec_.pooled = pooled;
    local_ = register_module("window_cnn", nn::Sequential(conv(c + 1, 16, 3, 1, 1), nn::ReLU(), conv(16, 16, 3, 2, 0),
                                                     nn::ReLU(), nn::Flatten()));
    global_ = register_module("pooled_cnn", nn::Sequential(conv(c, 8, 3, 1, 1), nn::ReLU(), nn::Flatten()));
    const int local_side = conv_side(w, 3, 2, 0);
    const int inputs = 16 * local_side * local_side + 8 * pooled * pooled + 2;
    trunk_ = register_module("trunk", nn::Sequential(nn::Linear(inputs, 128), nn::ReLU()));
    features_ = 128;
  } else {
    global_ = register_module("cnn", nn::Sequential(conv(c, 16, 5, 2, 2), nn::ReLU(), conv(16, 32, 3, 2, 1), nn::ReLU(),
                                                    conv(32, 32, 3, 2, 1), nn::ReLU(), nn::Flatten()));
    const int s = conv_side(conv_side(conv_side(side, 5, 2, 2), 3, 2, 1), 3, 2, 1);
    trunk_ = register_module("trunk", nn::Sequential(nn::Linear(32 * s * s, 256), nn::ReLU()));
    features_ = 256;
  }
  orthogonal_init(*this, std::sqrt(2.0));
}

namespace {
std::string shape_text(const std::vector<std::int64_t>& shape) {
  std::string text = "[B";
  for (auto n : shape) text += ", " + std::to_string(n);
  return text + "]";
}

// Whether `inputs` is [B, shape...], from dimension `first` on.
bool has_shape(const torch::Tensor& inputs, const std::vector<std::int64_t>& shape, std::int64_t first) {
  if (inputs.dim() != first + static_cast<std::int64_t>(shape.size())) return false;
  for (std::size_t i = 0; i < shape.size(); ++i)
    if (inputs.size(first + static_cast<std::int64_t>(i)) != shape[i]) return false;
  return true;
}
}  // namespace

torch::Tensor EncoderImpl::forward(const torch::Tensor& inputs) {
  const auto shape = input_.shape();
  if (!has_shape(inputs, shape, 1))
    throw std::invalid_argument("the " + encoder_name(spec_.kind) + " encoder expects inputs " + shape_text(shape));
  switch (spec_.kind) {
    case EncoderKind::kCompact: return trunk_->forward(inputs);
    case EncoderKind::kWindow: return forward_window(inputs);
    case EncoderKind::kPaper: return forward_paper(inputs);
  }
  return {};
}

torch::Tensor EncoderImpl::window(const torch::Tensor& observations) const {
  const std::int64_t batch = observations.size(0);
  const std::int64_t side = spec_.layout.size;
  const std::int64_t r = spec_.window_radius;
  const std::int64_t padded_side = side + 2 * r;
  const std::int64_t w = 2 * r + 1;
  const std::int64_t planes = spec_.layout.channels + 1;
  const auto inside = torch::ones({batch, 1, side, side}, observations.options());
  const auto padded = torch::constant_pad_nd(torch::cat({observations, inside}, 1), {r, r, r, r}, 0).flatten(2);
  const auto cell = observations.select(1, spec_.layout.position).flatten(1).argmax(1);
  const auto row = cell.div(side, "floor");
  const auto col = cell.remainder(side);
  // The UAV's cell sits at (row + r, col + r) of the padded map, so the window
  // starts at (row, col) there.
  const auto offsets = torch::arange(w, cell.options());
  const auto rows = row.unsqueeze(1) + offsets;
  const auto cols = col.unsqueeze(1) + offsets;
  const auto index = (rows.unsqueeze(2) * padded_side + cols.unsqueeze(1)).view({batch, 1, w * w}).expand({batch, planes, w * w});
  return padded.gather(2, index).view({batch, planes, w, w});
}

torch::Tensor EncoderImpl::forward_window(const torch::Tensor& observations) {
  const std::int64_t side = spec_.layout.size;
  const auto cell = observations.select(1, spec_.layout.position).flatten(1).argmax(1);
  const auto scale = static_cast<double>(std::max<std::int64_t>(side - 1, 1));
  const auto where = torch::stack({cell.div(side, "floor"), cell.remainder(side)}, 1).to(torch::kFloat32) / scale;
  const auto local = local_->forward(window(observations));
  const auto global = global_->forward(torch::adaptive_avg_pool2d(observations, {spec_.pooled, spec_.pooled}));
  return trunk_->forward(torch::cat({local, global, where}, 1));
}

torch::Tensor EncoderImpl::forward_paper(const torch::Tensor& observations) {
  return trunk_->forward(global_->forward(observations));
}

ActorImpl::ActorImpl(const EncoderSpec& spec) {
  encoder_ = register_module("encoder", Encoder(spec));
  head_ = register_module("head", nn::Linear(encoder_->features(), core::kActionCount));
  orthogonal_init(*head_, 0.01);  // near-uniform first policy
}

torch::Tensor ActorImpl::forward(const torch::Tensor& observations) { return head_->forward(encoder_->forward(observations)); }

LocalCriticImpl::LocalCriticImpl(const EncoderSpec& spec) {
  encoder_ = register_module("encoder", Encoder(spec));
  head_ = register_module("head", nn::Linear(encoder_->features(), 1));
  orthogonal_init(*head_, 1.0);
}

torch::Tensor LocalCriticImpl::forward(const torch::Tensor& observations) {
  return head_->forward(encoder_->forward(observations)).squeeze(1);
}

CentralCriticImpl::CentralCriticImpl(const EncoderSpec& spec, int uavs) : uavs_(uavs), input_shape_(spec.input().shape()) {
  input_shape_.insert(input_shape_.begin(), uavs);
  if (spec.kind == EncoderKind::kCompact) {
    const auto state = static_cast<std::int64_t>(uavs * spec.input().floats());
    head_ = register_module("state_mlp", nn::Sequential(nn::Linear(state, spec.hidden), nn::ReLU(),
                                                        nn::Linear(spec.hidden, spec.hidden2), nn::ReLU(),
                                                        nn::Linear(spec.hidden2, 1)));
    orthogonal_init(*head_, std::sqrt(2.0));
    orthogonal_init(*head_[4], 1.0);
    return;
  }
  encoder_ = register_module("encoder", Encoder(spec));
  head_ = register_module("head", nn::Sequential(nn::Linear(uavs * encoder_->features(), 128), nn::ReLU(), nn::Linear(128, 1)));
  orthogonal_init(*head_, std::sqrt(2.0));
  orthogonal_init(*head_[2], 1.0);
}

torch::Tensor CentralCriticImpl::forward(const torch::Tensor& joint_inputs) {
  if (!has_shape(joint_inputs, input_shape_, 1))
    throw std::invalid_argument("the central critic expects the stacked inputs " + shape_text(input_shape_));
  const std::int64_t batch = joint_inputs.size(0);
  const auto state = per_uav_encoder() ? encoder_->forward(joint_inputs.flatten(0, 1)).view({batch, -1})
                                       : joint_inputs.reshape({batch, -1});
  return head_->forward(state).squeeze(1);
}

ActorCriticSet::ActorCriticSet(const std::string& algorithm, const EncoderSpec& spec, int uavs) {
  if (algorithm == "mappo") {
    actors.emplace_back(spec);
    central = CentralCritic(spec, uavs);
  } else if (algorithm == "ppo") {
    for (int k = 0; k < uavs; ++k) {
      actors.emplace_back(spec);
      critics.emplace_back(spec);
    }
  } else {
    throw std::invalid_argument("no actor-critic networks for algorithm '" + algorithm + "'; allowed: ppo, mappo");
  }
}

std::vector<torch::Tensor> ActorCriticSet::actor_parameters(int group) const { return actors[group]->parameters(); }

std::vector<torch::Tensor> ActorCriticSet::critic_parameters(int group) const {
  return shared() ? central->parameters() : critics[group]->parameters();
}

namespace {

// A network's name in an archive: one for all UAVs when they share it
// (MAPPO), else one per UAV.
std::string key(const char* what, bool shared, std::size_t k) {
  return shared ? std::string(what) : std::string(what) + "_" + std::to_string(k);
}

template <typename ModuleHolder>
void load_module(torch::serialize::InputArchive& archive, const std::string& name, ModuleHolder& module) {
  torch::serialize::InputArchive sub;
  if (!archive.try_read(name, sub)) throw std::invalid_argument("checkpoint lacks the network '" + name + "'");
  load_checked(*module, sub, name);
}

std::string sizes_text(c10::IntArrayRef sizes) {
  std::string text = "[";
  for (std::size_t i = 0; i < sizes.size(); ++i) text += (i ? ", " : "") + std::to_string(sizes[i]);
  return text + "]";
}

}  // namespace

void load_checked(nn::Module& module, torch::serialize::InputArchive& archive, const std::string& name) {
  struct Expected {
    std::string key;
    std::vector<std::int64_t> sizes;
    c10::ScalarType type;
  };
  std::vector<Expected> expected;
  for (const auto& p : module.named_parameters(/*recurse=*/true))
    expected.push_back({p.key(), p.value().sizes().vec(), p.value().scalar_type()});
  for (const auto& b : module.named_buffers(/*recurse=*/true))
    expected.push_back({b.key(), b.value().sizes().vec(), b.value().scalar_type()});
  module.load(archive);
  std::vector<torch::Tensor> loaded;
  for (const auto& p : module.named_parameters(/*recurse=*/true)) loaded.push_back(p.value());
  for (const auto& b : module.named_buffers(/*recurse=*/true)) loaded.push_back(b.value());
  if (loaded.size() != expected.size())
    throw std::invalid_argument("network '" + name + "' changed its tensors when loaded");
  for (std::size_t i = 0; i < loaded.size(); ++i) {
    const auto& t = loaded[i];
    const auto& e = expected[i];
    auto bad = [&](const std::string& what) {
      return std::invalid_argument("network '" + name + "': tensor '" + e.key + "' " + what);
    };
    if (!t.defined() || t.layout() != torch::kStrided || !t.device().is_cpu()) throw bad("is not a dense CPU tensor");
    if (t.scalar_type() != e.type)
      throw bad(std::string("is ") + c10::toString(t.scalar_type()) + ", not " + c10::toString(e.type));
    if (t.sizes().vec() != e.sizes) throw bad("has shape " + sizes_text(t.sizes()) + ", not " + sizes_text(e.sizes));
    if (!t.is_contiguous()) throw bad("is not contiguous");
    const auto elements = static_cast<std::uint64_t>(t.storage_offset()) + static_cast<std::uint64_t>(t.numel());
    if (t.numel() > 0 && (t.storage_offset() < 0 || !t.storage().data() ||
                          elements > t.storage().nbytes() / static_cast<std::uint64_t>(t.element_size())))
      throw bad("reaches past its storage");
  }
}

Actor load_actor(torch::serialize::InputArchive& archive, const std::string& algorithm, const EncoderSpec& spec,
                 int uav) {
  if (algorithm != "ppo" && algorithm != "mappo")
    throw std::invalid_argument("no actor-critic networks for algorithm '" + algorithm + "'; allowed: ppo, mappo");
  Actor actor(spec);
  load_module(archive, key("actor", /*shared=*/algorithm == "mappo", static_cast<std::size_t>(uav)), actor);
  return actor;
}

void ActorCriticSet::save(torch::serialize::OutputArchive& archive) const {
  for (std::size_t k = 0; k < actors.size(); ++k) {
    torch::serialize::OutputArchive actor, critic;
    actors[k]->save(actor);
    archive.write(key("actor", shared(), k), actor);
    if (shared()) central->save(critic); else critics[k]->save(critic);
    archive.write(key("critic", shared(), k), critic);
  }
}

void ActorCriticSet::save_actors(torch::serialize::OutputArchive& archive) const {
  for (std::size_t k = 0; k < actors.size(); ++k) {
    torch::serialize::OutputArchive actor;
    actors[k]->save(actor);
    archive.write(key("actor", shared(), k), actor);
  }
}

void ActorCriticSet::load_actors(torch::serialize::InputArchive& archive) {
  for (std::size_t k = 0; k < actors.size(); ++k) load_module(archive, key("actor", shared(), k), actors[k]);
}

void ActorCriticSet::load(torch::serialize::InputArchive& archive) {
  load_actors(archive);
  for (std::size_t k = 0; k < actors.size(); ++k) {
    if (shared()) load_module(archive, key("critic", shared(), k), central);
    else load_module(archive, key("critic", shared(), k), critics[k]);
  }
}

}  // namespace swarm::policies::learn
