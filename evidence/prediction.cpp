#include "evidence/prediction.hpp"

#include <cmath>
#include <stdexcept>

namespace swarm::evidence {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The weights of a pass along one axis at position i of 0 .. side − 1: the
// chances that what is at i after the step came from i itself (a target that
// stays, or whose step would leave the grid), from i − 1 (its +1 step) or from
// i + 1 (its −1 step). They sum to 1 except at the edges of an asymmetric
// current: upstream less (nothing comes from beyond the grid; the rest, the
// deficit, is the certainty that no target came, mixed in as (0, 1, 0)),
// downstream more (the current gathers targets there): normalised to 1, so
// that a cell's mixture stays a mass function.
struct AxisWeights {
  double self, previous, next, deficit;
};

AxisWeights axis_weights(AxisStep step, int i, int side) {
  constexpr double kExact = 1e-12;  // a sum this close to 1 is 1 (the symmetric steps' rounding)
  const double self = 1.0 - step.plus - step.minus + (i == side - 1 ? step.plus : 0.0) + (i == 0 ? step.minus : 0.0);
  const double previous = i >= 1 ? step.plus : 0.0;
  const double next = i <= side - 2 ? step.minus : 0.0;
  const double total = self + previous + next;
  if (total > 1.0 + kExact) return {self / total, previous / total, next / total, 0.0};
  return {self, previous, next, total < 1.0 - kExact ? 1.0 - total : 0.0};
}

}  // namespace

MotionKernel motion_kernel(const core::TargetMotionConfig& m) {
  MotionKernel kernel;
  if (!m.moves()) return kernel;
  kernel.walk = m.speed;  // the walk (random_walk, drift's walk), and evasive's flight taken as one
  if (m.model != core::TargetMotion::kDrift) return kernel;
  if (m.drift_direction < 0) {
    // A direction drawn per episode is not known to the map: its mean over
    // θ, a ±1 step along each axis with probability u·E[max(cos θ, 0)] = u/π
    // (the axes taken apart: the kernel keeps each axis's marginal, not
    // their correlation).
    kernel.drift_x = kernel.drift_y = {m.drift_speed / kPi, m.drift_speed / kPi};
    return kernel;
  }
  const double theta = m.drift_direction * kPi / 180.0;
  const double ux = m.drift_speed * std::cos(theta), uy = -m.drift_speed * std::sin(theta);  // north is −y
  kernel.drift_x = {ux > 0 ? ux : 0.0, ux < 0 ? -ux : 0.0};
  kernel.drift_y = {uy > 0 ? uy : 0.0, uy < 0 ? -uy : 0.0};
  return kernel;
}

Prediction Prediction::of(const core::Scenario& s) {
  if (s.belief_prediction != core::BeliefPrediction::kMotion || !s.target_motion.moves()) return {};
  const MotionKernel k = motion_kernel(s.target_motion);
  return Prediction(s.grid_size, k.walk, k.drift_x, k.drift_y);
}

Prediction::Prediction(int side, double walk, AxisStep drift_x, AxisStep drift_y)
    : side_(side), walk_(walk), drift_x_(drift_x), drift_y_(drift_y),
      scratch_(Eigen::ArrayXd::Zero(static_cast<Eigen::Index>(side) * side)) {
  if (side < 1) throw std::invalid_argument("a prediction needs a grid of at least one cell");
  for (double p : {walk, drift_x.plus, drift_x.minus, drift_y.plus, drift_y.minus})
    if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("a prediction's move probabilities must be in [0, 1]");
  if (drift_x.plus + drift_x.minus > 1.0 || drift_y.plus + drift_y.minus > 1.0)
    throw std::invalid_argument("a prediction's steps along an axis must have probabilities summing to at most 1");
}

void Prediction::apply(Eigen::ArrayXd& plane, double empty) const {
  if (!active()) return;
  if (plane.size() != scratch_.size()) throw std::invalid_argument("a prediction's plane has the wrong size");
  const auto pass = [&](auto&& one) {
    one(plane, scratch_);
    plane.swap(scratch_);  // the buffers change hands, nothing is allocated
  };
  if (drift_x_.moves())
    pass([&](const Eigen::ArrayXd& from, Eigen::ArrayXd& to) { axis_pass(from, to, drift_x_, true, empty); });
  if (drift_y_.moves())
    pass([&](const Eigen::ArrayXd& from, Eigen::ArrayXd& to) { axis_pass(from, to, drift_y_, false, empty); });
  if (walk_ > 0.0) pass([&](const Eigen::ArrayXd& from, Eigen::ArrayXd& to) { walk_pass(from, to); });
}

void Prediction::axis_pass(const Eigen::ArrayXd& from, Eigen::ArrayXd& to, AxisStep step, bool along_x,
                           double empty) const {
  const int L = side_;
  const Eigen::Index stride = along_x ? 1 : L;  // between neighbours along the axis
  for (int i = 0; i < L; ++i) {
    const AxisWeights w = axis_weights(step, i, L);
    for (int j = 0; j < L; ++j) {
      const Eigen::Index c = along_x ? static_cast<Eigen::Index>(j) * L + i : static_cast<Eigen::Index>(i) * L + j;
      double value = w.self * from[c];
      if (i >= 1) value += w.previous * from[c - stride];
      if (i <= L - 2) value += w.next * from[c + stride];
      if (w.deficit > 0.0) value += w.deficit * empty;
      to[c] = value;
    }
  }
}

namespace {

// One row's interior, x = 1 .. L − 2, of the walk's step: wider vectors where
// the CPU has them (the same operations in the same order on every lane and
// -ffp-contract=off: the same bits on every path, as entropy.cpp's sums).
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void walk_row(const double* row, double* out, int L,
                                                                                double stay, double quarter) noexcept {
  for (int x = 1; x < L - 1; ++x)
    out[x] = stay * row[x] + quarter * (((row[x - L] + row[x + L]) + row[x - 1]) + row[x + 1]);
}

}  // namespace

// The walk: a 4-neighbour move with probability v, a quarter to each side; a
// move off the grid is not made. Every column of this kernel sums to 1.
void Prediction::walk_pass(const Eigen::ArrayXd& from, Eigen::ArrayXd& to) const {
  const int L = side_;
  const double quarter = walk_ / 4.0;
  double stay[5];  // by the number of the cell's sides on the grid's edge
  for (int off = 0; off <= 4; ++off) stay[off] = 1.0 - walk_ + quarter * off;
  // A cell on the grid's edge, its missing neighbours read as 0.
  const auto edge_cell = [&](int x, int y) {
    const Eigen::Index c = static_cast<Eigen::Index>(y) * L + x;
    const double north = y > 0 ? from[c - L] : 0.0, south = y < L - 1 ? from[c + L] : 0.0;
    const double west = x > 0 ? from[c - 1] : 0.0, east = x < L - 1 ? from[c + 1] : 0.0;
    const int off = (y == 0) + (y == L - 1) + (x == 0) + (x == L - 1);
    to[c] = stay[off] * from[c] + quarter * (north + south + west + east);
  };
  for (int y = 0; y < L; ++y) {
    if (y == 0 || y == L - 1) {
      for (int x = 0; x < L; ++x) edge_cell(x, y);
      continue;
    }
    edge_cell(0, y);
    // The interior of a row without a branch (the same operations, in the
    // same order, as edge_cell's: the same bits).
    walk_row(from.data() + static_cast<Eigen::Index>(y) * L, to.data() + static_cast<Eigen::Index>(y) * L, L, stay[0],
             quarter);
    if (L > 1) edge_cell(L - 1, y);
  }
}

}  // namespace swarm::evidence
