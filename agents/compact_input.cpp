#include "agents/compact_input.hpp"

#include <algorithm>
#include <cstdint>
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
// observed step, so it is written for speed without changing a bit: every
// block's sum takes its cells in the same order as a plain row-by-row loop
// (row by row, left to right), but each row's run of cells in a block is
// summed in a register (cell by cell through memory waited on a store and a
// load per cell), and the bands of blocks of the plane's top and bottom
// halves are summed side by side, two independent chains in one loop.
void add_row(const float* values, const int* ends, int p, double* row) {
  for (int j = 0, x = 0; j < p; ++j) {
    double sum = row[j];
    for (const int end = ends[j]; x < end; ++x) sum += values[x];
    row[j] = sum;
  }
}

void add_rows(const float* top, const float* bottom, const int* ends, int p, double* top_row, double* bottom_row) {
  for (int j = 0, x = 0; j < p; ++j) {
    double a = top_row[j], b = bottom_row[j];
    for (const int end = ends[j]; x < end; ++x) {
      a += top[x];
      b += bottom[x];
    }
    top_row[j] = a;
    bottom_row[j] = b;
  }
}

void write_pooled(const float* plane, const CompactLayout& layout, float* out) {
  const int side = layout.size, p = layout.pooled;
  thread_local std::vector<double> sums;
  thread_local std::vector<int> ends;
  sums.assign(static_cast<std::size_t>(p) * p, 0.0);
  // Block i ends where block i + 1 begins, at ⌊(i+1)·L/P⌋ (rows and columns alike).
  ends.resize(static_cast<std::size_t>(p));
  for (int block = 0; block < p; ++block) ends[static_cast<std::size_t>(block)] = (block + 1) * side / p;
  auto first_row = [&](int band) { return band == 0 ? 0 : ends[static_cast<std::size_t>(band - 1)]; };
  auto row_of = [&](int y) { return plane + static_cast<std::size_t>(y) * side; };
  auto sums_of = [&](int band) { return sums.data() + static_cast<std::size_t>(band) * p; };
  const int half = p / 2;  // bands 0 .. half−1 beside bands half .. 2·half−1; an odd P's last alone
  for (int band = 0; band < half; ++band) {
    const int other = band + half;
    const int top = first_row(band), top_end = ends[static_cast<std::size_t>(band)];
    const int bottom = first_row(other), bottom_end = ends[static_cast<std::size_t>(other)];
    int r = 0;
    for (; top + r < top_end && bottom + r < bottom_end; ++r)
      add_rows(row_of(top + r), row_of(bottom + r), ends.data(), p, sums_of(band), sums_of(other));
    for (int y = top + r; y < top_end; ++y) add_row(row_of(y), ends.data(), p, sums_of(band));
    for (int y = bottom + r; y < bottom_end; ++y) add_row(row_of(y), ends.data(), p, sums_of(other));
  }
  if (p % 2 == 1)
    for (int y = first_row(p - 1); y < side; ++y) add_row(row_of(y), ends.data(), p, sums_of(p - 1));
  for (int i = 0; i < p; ++i) {
    const int rows = (i + 1) * side / p - i * side / p;
    for (int j = 0; j < p; ++j) {
      const int cols = (j + 1) * side / p - j * side / p;
      out[static_cast<std::size_t>(i) * p + j] = static_cast<float>(sums[static_cast<std::size_t>(i) * p + j] / (rows * cols));
    }
  }
}

}  // namespace

namespace {

void check_layout(const ObservationView& view, const CompactLayout& layout) {
  const ObservationLayout& planes = *view.layout;
  if (!view.data) throw std::invalid_argument("the compact input needs observations, but none are built");
  if (planes.size != layout.size || (planes.belief >= 0) != layout.belief || (planes.freshness >= 0) != layout.freshness)
    throw std::invalid_argument("the compact input's layout (L = " + std::to_string(layout.size) +
                                ") does not match the observation's (L = " + std::to_string(planes.size) + ")");
}

// The pooled m_T (or p) and m_U (or what is left of the prior) blocks.
void write_pooled_belief(const ObservationView& view, const CompactLayout& layout, float* pooled) {
  const ObservationLayout& planes = *view.layout;
  const std::size_t blocks = static_cast<std::size_t>(layout.pooled) * layout.pooled;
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
}

// The window and the scalars: what is the UAV's own.
void write_own_parts(const ObservationView& view, const CompactLayout& layout, float* out) {
  const ObservationLayout& planes = *view.layout;
  const int cell = view.own_cell();
  const int row = cell / layout.size, col = cell % layout.size;
  write_window(view, layout, row, col, out + layout.window_offset());
  float* scalars = out + layout.scalar_offset();
  const float scale = static_cast<float>(std::max(layout.size - 1, 1));
  scalars[0] = static_cast<float>(row) / scale;
  scalars[1] = static_cast<float>(col) / scale;
  scalars[2] = layout.time_left ? view.time_left : 1.0f;
  if (layout.freshness) scalars[3] = view.channel(planes.freshness)[0];
}

}  // namespace

void write_compact_input(const ObservationView& view, const CompactLayout& layout, float* out) {
  write_compact_inputs(&view, nullptr, 1, layout, out);
}

void write_compact_inputs(const ObservationView* views, const std::uint8_t* shares_belief, std::size_t count,
                          const CompactLayout& layout, float* out, const float* pooled_blockage) {
  const std::size_t blocks = static_cast<std::size_t>(layout.pooled) * layout.pooled;
  const std::size_t belief_offset = layout.pooled_offset();
  const std::size_t blockage_offset = belief_offset + (layout.belief ? 2 * blocks : 0);
  const float* shared = nullptr;  // the first sharing UAV's pooled belief
  for (std::size_t k = 0; k < count; ++k) {
    const ObservationView& view = views[k];
    check_layout(view, layout);
    float* mine = out + k * layout.floats();
    write_own_parts(view, layout, mine);
    if (layout.belief) {
      const bool sharing = shares_belief && shares_belief[k];
      if (sharing && shared) {
        std::copy_n(shared, 2 * blocks, mine + belief_offset);
      } else {
        write_pooled_belief(view, layout, mine + belief_offset);
        if (sharing) shared = mine + belief_offset;
      }
    }
    // Every UAV's blockage plane is the world's.
    if (k == 0 && !pooled_blockage) write_pooled(view.channel(view.layout->blockage), layout, mine + blockage_offset);
    else std::copy_n(k == 0 ? pooled_blockage : out + blockage_offset, blocks, mine + blockage_offset);
  }
}

}  // namespace swarm::agents
