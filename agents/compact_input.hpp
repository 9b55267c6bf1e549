#pragma once
// The compact network input of one UAV (docs/learning.md, "compact"): a short
// float vector summarising its observation planes, built here in C++ so that
// no network reads [B, C, L, L]. In order:
//   1. the egocentric window: the (2r+1)² cells centred on the UAV, row by
//      row (y − r … y + r, then x − r … x + r), one block per channel:
//      m_T, m_U (feature belief_obs; 0 beyond the grid) and the terrain
//      (0 open, 1 blocked, −1 beyond the grid);
//   2. the pooled map: the grid cut into P × P disjoint blocks, block (i, j)
//      covering rows ⌊i·L/P⌋ … ⌊(i+1)·L/P⌋ − 1 and likewise columns, each the
//      mean of its cells, one block per channel: m_T, m_U (belief_obs), B;
//   3. scalars: the UAV's row / (L − 1), column / (L − 1), the time left
//      (T_max − t) / T_max and the freshness min(Δ/Δmax, 1) (freshness_obs).
// m_N is left out: it is 1 − m_T − m_U in every cell. On a Bayesian map
// (MARL-DSC) the two belief blocks are p and min(p / p0, 1), what is left of
// the prior p0 (1 where no reading has lowered it): the search signal m_U
// gives a Dempster–Shafer learner, from the one plane p.
#include <cstddef>
#include <cstdint>

#include "agents/observation.hpp"

namespace swarm::agents {

struct CompactLayout {
  int size = 0;            // L
  int window_radius = 5;   // r: the window side is 2r + 1
  int pooled = 8;          // P (at most L)
  bool belief = true;      // m_T and m_U blocks
  double bayes_prior = -1; // ≥ 0: the belief plane is a Bayesian p with this prior
  bool freshness = true;   // the freshness scalar
  bool time_left = true;   // off: the time-left scalar is held at 1 (an ablation)

  static CompactLayout make(const ObservationLayout& observation, int window_radius, int pooled,
                            bool time_left = true);
  int window_side() const { return 2 * window_radius + 1; }
  int window_cells() const { return window_side() * window_side(); }
  int window_channels() const { return belief ? 3 : 1; }
  int pooled_channels() const { return belief ? 3 : 1; }
  int scalars() const { return freshness ? 4 : 3; }
  std::size_t window_offset() const { return 0; }
  std::size_t pooled_offset() const { return static_cast<std::size_t>(window_channels()) * window_cells(); }
  std::size_t scalar_offset() const {
    return pooled_offset() + static_cast<std::size_t>(pooled_channels()) * pooled * pooled;
  }
  std::size_t floats() const { return scalar_offset() + static_cast<std::size_t>(scalars()); }
};

// Writes layout.floats() values to `out`. The view's planes must be those of
// an ObservationLayout of the same L and features.
void write_compact_input(const ObservationView& view, const CompactLayout& layout, float* out);

// The compact inputs of the `count` UAVs of one environment, [count,
// layout.floats()]: bit for bit what write_compact_input writes for each, with
// what they share pooled once: the blockage (the world's, every UAV's), and
// the belief of the UAVs with shares_belief[k] set, whose belief planes are
// the same planes (the global map they all hold). shares_belief may be null.
// `pooled_blockage`, when given, is the blockage's P × P block means already
// pooled (the blockage is fixed for an episode), copied instead of pooled.
void write_compact_inputs(const ObservationView* views, const std::uint8_t* shares_belief, std::size_t count,
                          const CompactLayout& layout, float* out, const float* pooled_blockage = nullptr);

}  // namespace swarm::agents
