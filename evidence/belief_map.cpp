#include "evidence/belief_map.hpp"

#include "core/digest.hpp"

namespace swarm::evidence {

namespace {
// Below this the stored values would grow towards overflow; fold the scale in.
constexpr double kSmallestScale = 1e-200;
}  // namespace

BeliefMap::BeliefMap(int cells, BeliefModel model)
    : model_(model), t_(Eigen::ArrayXd::Zero(cells)), n_(Eigen::ArrayXd::Zero(cells)) {}

void BeliefMap::reset() {
  t_.setZero();
  n_.setZero();
  scale_ = inverse_scale_ = 1.0;
}

void BeliefMap::decay(double w) noexcept {
  scale_ *= w;
  if (scale_ < kSmallestScale) fold_scale();
  inverse_scale_ = 1.0 / scale_;
}

void BeliefMap::fold_scale() noexcept {
  t_ *= scale_;
  n_ *= scale_;
  scale_ = inverse_scale_ = 1.0;
}

void BeliefMap::copy_from(const BeliefMap& other) {
  model_ = other.model_;
  t_ = other.t_;
  n_ = other.n_;
  scale_ = other.scale_;
  inverse_scale_ = other.inverse_scale_;
}

bool BeliefMap::assign_stored(double scale, double inverse_scale, const double* t, const double* n, int cells) {
  if (cells != this->cells()) return false;
  scale_ = scale;
  inverse_scale_ = inverse_scale;
  t_ = Eigen::Map<const Eigen::ArrayXd>(t, cells);
  n_ = Eigen::Map<const Eigen::ArrayXd>(n, cells);
  return true;
}

void BeliefMap::write_planes(float* planes) const noexcept {
  const Eigen::Index count = t_.size();
  if (model_.bayes) {
    Eigen::Map<Eigen::ArrayXf>(planes, count) = (model_.prior + t_ * scale_).max(0.0).min(1.0).cast<float>();
    return;
  }
  float* t = planes;
  float* n = planes + count;
  float* u = planes + 2 * count;
  Eigen::Map<Eigen::ArrayXf> t_plane(t, count), n_plane(n, count), u_plane(u, count);
  t_plane = (t_ * scale_).cast<float>();
  n_plane = (n_ * scale_).cast<float>();
  u_plane = (1.0 - (t_ * scale_) - (n_ * scale_)).max(0.0).cast<float>();
}

std::uint64_t BeliefMap::digest() const noexcept {
  core::Digest digest;
  for (int cell = 0; cell < cells(); ++cell) {
    const Mass m = at(cell);
    digest.add(m.t);
    digest.add(m.n);
    digest.add(m.u);
  }
  return digest.value();
}

}  // namespace swarm::evidence
