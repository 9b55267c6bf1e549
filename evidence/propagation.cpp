#include "evidence/propagation.hpp"

#include <stdexcept>

namespace swarm::evidence {

// Inactive unless aoi.rule is propagate with freshness weighting on
// (features.aoi_weighting off fuses every record as read, as it does ψ).
Propagation Propagation::of(const core::Scenario& s) {
  if (s.aoi_rule != core::FreshnessRule::kPropagate || !s.features.aoi_weighting) return {};
  const MotionKernel k = motion_kernel(s.target_motion);  // static targets: P_a is 1 at the cell itself
  return Propagation(k.walk, k.drift_x, k.drift_y);
}

Propagation::Propagation(double walk, AxisStep drift_x, AxisStep drift_y)
    : active_(true), walk_(walk), drift_x_(drift_x), drift_y_(drift_y) {
  by_age_.push_back({0, {1.0}});
}

const Stencil& Propagation::after(int age) {
  if (age < 0) throw std::invalid_argument("a record's age cannot be negative");
  while (static_cast<int>(by_age_.size()) <= age) by_age_.push_back(step(by_age_.back()));
  return by_age_[static_cast<std::size_t>(age)];
}

// One step of the kernel on an unbounded grid: the current along x, along y,
// then the walk; the window grows by what a step can reach.
Stencil Propagation::step(const Stencil& from) const {
  const int grow = (drift_x_.moves() || drift_y_.moves() ? 1 : 0) + (walk_ > 0.0 ? 1 : 0);
  Stencil out{from.radius + grow, {}};
  const int R = out.radius, side = 2 * R + 1;
  std::vector<double> a(static_cast<std::size_t>(side) * side, 0.0), b(a.size(), 0.0);
  const auto at = [&](const std::vector<double>& v, int dx, int dy) {
    return dx < -R || dx > R || dy < -R || dy > R ? 0.0 : v[static_cast<std::size_t>((dy + R) * side + (dx + R))];
  };
  const auto cell = [&](std::vector<double>& v, int dx, int dy) -> double& {
    return v[static_cast<std::size_t>((dy + R) * side + (dx + R))];
  };
  for (int dy = -R; dy <= R; ++dy)
    for (int dx = -R; dx <= R; ++dx) cell(a, dx, dy) = from.at(dx, dy);
  const auto axis = [&](AxisStep s, bool along_x) {
    if (!s.moves()) return;
    for (int dy = -R; dy <= R; ++dy)
      for (int dx = -R; dx <= R; ++dx) {
        const int px = along_x ? 1 : 0, py = along_x ? 0 : 1;
        cell(b, dx, dy) = (1.0 - s.plus - s.minus) * at(a, dx, dy) + s.plus * at(a, dx - px, dy - py) +
                          s.minus * at(a, dx + px, dy + py);
      }
    a.swap(b);
  };
  axis(drift_x_, true);
  axis(drift_y_, false);
  if (walk_ > 0.0) {
    const double quarter = walk_ / 4.0;
    for (int dy = -R; dy <= R; ++dy)
      for (int dx = -R; dx <= R; ++dx)
        cell(b, dx, dy) = (1.0 - walk_) * at(a, dx, dy) +
                          quarter * (((at(a, dx, dy - 1) + at(a, dx, dy + 1)) + at(a, dx - 1, dy)) + at(a, dx + 1, dy));
    a.swap(b);
  }
  out.p = std::move(a);
  return out;
}

}  // namespace swarm::evidence
