#include "agents/compact_input.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarm::agents {

CompactLayout CompactLayout::make(const ObservationLayout& observation, int window_radius, int pooled, bool time_left) {
  if (window_radius < 0) throw std::invalid_argument("the compact window radius must be ≥ 0");
  if (pooled < 1) throw std::invalid_argument("the compact pooled map needs ≥ 1 block a side");
  CompactLayout layout;
  layout.size = observation.size;
  layout.window_radius = window_radius;
  layout.pooled = std::min(pooled, observation.size);
  layout.belief = observation.belief >= 0;
  if (layout.belief && observation.belief_channels == 1) layout.bayes_prior = observation.prior;
  layout.freshness = observation.freshness >= 0;
  layout.time_left = time_left;
  return layout;
}

namespace {

// A Bayesian p's share of its prior left, min(p / p0, 1).
float prior_left(float p, double prior) {
  return prior > 0.0 ? std::min(static_cast<float>(p / prior), 1.0f) : 1.0f;
}

void write_window(const ObservationView& view, const CompactLayout& layout, int row, int col, float* out) {
  const int side = layout.size, r = layout.window_radius, w = layout.window_side();
  const std::size_t cells = static_cast<std::size_t>(layout.window_cells());
  const ObservationLayout& planes = *view.layout;
  const float* blocked = view.channel(planes.blockage);
  const float* m_t = layout.belief ? view.channel(planes.belief) : nullptr;
  const bool bayes = layout.bayes_prior >= 0;
  const float* m_u = layout.belief && !bayes ? view.channel(planes.belief + 2) : nullptr;
  float* terrain = out + (layout.belief ? 2 * cells : 0);
  for (int dy = 0; dy < w; ++dy) {
    const int y = row - r + dy;
    for (int dx = 0; dx < w; ++dx) {
      const int x = col - r + dx;
      const std::size_t at = static_cast<std::size_t>(dy) * w + dx;
      const bool inside = y >= 0 && y < side && x >= 0 && x < side;
      const std::size_t cell = inside ? static_cast<std::size_t>(y) * side + x : 0;
      terrain[at] = inside ? blocked[cell] : -1.0f;
      if (!layout.belief) continue;
      out[at] = inside ? m_t[cell] : 0.0f;
      out[cells + at] = !inside ? 0.0f : bayes ? prior_left(m_t[cell], layout.bayes_prior) : m_u[cell];
    }
  }
}

// Block means of one plane over the P × P disjoint blocks. Runs on every
// observed step: the sums live in a per-thread buffer, and a cell's block is
// followed along the row and column instead of looked up.
void write_pooled(const float* plane, const CompactLayout& layout, float* out) {
  const int side = layout.size, p = layout.pooled;
  thread_local std::vector<double> sums;
  sums.assign(static_cast<std::size_t>(p) * p, 0.0);
  // Block i ends where block i + 1 begins, at ⌊(i+1)·L/P⌋.
  auto end_of = [side, p](int block) { return (block + 1) * side / p; };
  for (int y = 0, i = 0, row_end = end_of(0); y < side; ++y) {
    if (y == row_end) row_end = end_of(++i);
    double* row = sums.data() + static_cast<std::size_t>(i) * p;
    const float* values = plane + static_cast<std::size_t>(y) * side;
    for (int x = 0, j = 0, col_end = end_of(0); x < side; ++x) {
      if (x == col_end) col_end = end_of(++j);
      row[j] += values[x];
    }
  }
  for (int i = 0; i < p; ++i) {
    const int rows = (i + 1) * side / p - i * side / p;
    for (int j = 0; j < p; ++j) {
      const int cols = (j + 1) * side / p - j * side / p;
      out[static_cast<std::size_t>(i) * p + j] = static_cast<float>(sums[static_cast<std::size_t>(i) * p + j] / (rows * cols));
    }
  }
}

}  // namespace

void write_compact_input(const ObservationView& view, const CompactLayout& layout, float* out) {
  const ObservationLayout& planes = *view.layout;
  if (!view.data) throw std::invalid_argument("the compact input needs observations, but none are built");
  if (planes.size != layout.size || (planes.belief >= 0) != layout.belief || (planes.freshness >= 0) != layout.freshness)
    throw std::invalid_argument("the compact input's layout (L = " + std::to_string(layout.size) +
                                ") does not match the observation's (L = " + std::to_string(planes.size) + ")");
  const int cell = view.own_cell();
  const int row = cell / layout.size, col = cell % layout.size;
  write_window(view, layout, row, col, out + layout.window_offset());
  float* pooled = out + layout.pooled_offset();
  const std::size_t blocks = static_cast<std::size_t>(layout.pooled) * layout.pooled;
  if (layout.belief) {
    write_pooled(view.channel(planes.belief), layout, pooled);
    if (layout.bayes_prior >= 0) {
      thread_local std::vector<float> left;
      const float* p = view.channel(planes.belief);
      left.resize(planes.plane());
      for (std::size_t c = 0; c < left.size(); ++c) left[c] = prior_left(p[c], layout.bayes_prior);
      write_pooled(left.data(), layout, pooled + blocks);
    } else {
      write_pooled(view.channel(planes.belief + 2), layout, pooled + blocks);
    }
    pooled += 2 * blocks;
  }
  write_pooled(view.channel(planes.blockage), layout, pooled);
  float* scalars = out + layout.scalar_offset();
  const float scale = static_cast<float>(std::max(layout.size - 1, 1));
  scalars[0] = static_cast<float>(row) / scale;
  scalars[1] = static_cast<float>(col) / scale;
  scalars[2] = layout.time_left ? view.time_left : 1.0f;
  if (layout.freshness) scalars[3] = view.channel(planes.freshness)[0];
}

}  // namespace swarm::agents
