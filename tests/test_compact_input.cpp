// The compact network input (agents/compact_input.hpp): every element checked
// against the observation planes it summarises, and hand-worked values.
#include "agents/compact_input.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/rng.hpp"
#include "core/scenario.hpp"
#include "sim/env.hpp"

namespace agents = swarm::agents;

namespace {

// An L = 6 observation with every feature on: plane c of cell (y, x) holds
// c + (6y + x)/100, the own cell is (row, col), freshness 0.25, time left 0.4.
struct Planes {
  agents::ObservationLayout layout = agents::ObservationLayout::make(6, swarm::core::Features{});
  std::vector<float> data = std::vector<float>(layout.floats());
  Planes(int row, int col) {
    for (int c = 0; c < layout.channels; ++c)
      for (int cell = 0; cell < 36; ++cell) data[layout.plane() * c + cell] = static_cast<float>(c) + static_cast<float>(cell) / 100.0f;
    for (int cell = 0; cell < 36; ++cell) {
      data[layout.plane() * layout.position + cell] = cell == 6 * row + col ? 1.0f : 0.0f;
      data[layout.plane() * layout.blockage + cell] = (cell % 5 == 0) ? 1.0f : 0.0f;
      data[layout.plane() * layout.freshness + cell] = 0.25f;
    }
  }
  float at(int plane, int y, int x) const { return data[layout.plane() * plane + 6 * y + x]; }
  agents::ObservationView view() const { return {data.data(), &layout, 0.4f}; }
};

}  // namespace

TEST_CASE("The compact input's window, pooled map and scalars match the planes element by element",
          "[compact][networks]") {
  const Planes planes(1, 4);  // row 1, column 4: the window reaches past the top and the right
  const auto layout = agents::CompactLayout::make(planes.layout, /*window_radius=*/2, /*pooled=*/4);
  REQUIRE(layout.floats() == 3u * 25 + 3u * 16 + 4);
  std::vector<float> out(layout.floats(), -9.0f);
  agents::write_compact_input(planes.view(), layout, out.data());
  const auto& l = planes.layout;
  // The window, channel by channel, row by row.
  for (int dy = 0; dy < 5; ++dy)
    for (int dx = 0; dx < 5; ++dx) {
      const int y = 1 - 2 + dy, x = 4 - 2 + dx, at = 5 * dy + dx;
      const bool inside = y >= 0 && y < 6 && x >= 0 && x < 6;
      CHECK(out[at] == (inside ? planes.at(l.belief, y, x) : 0.0f));           // m_T
      CHECK(out[25 + at] == (inside ? planes.at(l.belief + 2, y, x) : 0.0f));  // m_U
      CHECK(out[50 + at] == (inside ? planes.at(l.blockage, y, x) : -1.0f));   // terrain
    }
  // Pooled: L = 6 in 4 blocks a side cuts at 0, 1, 3, 4, 6.
  const int cuts[] = {0, 1, 3, 4, 6};
  const int pooled_planes[] = {l.belief, l.belief + 2, l.blockage};
  for (int p = 0; p < 3; ++p)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        double sum = 0;
        int cells = 0;
        for (int y = cuts[i]; y < cuts[i + 1]; ++y)
          for (int x = cuts[j]; x < cuts[j + 1]; ++x) sum += planes.at(pooled_planes[p], y, x), ++cells;
        CHECK(out[75 + 16 * p + 4 * i + j] == Approx(sum / cells).epsilon(1e-6));
      }
  // Scalars: row and column over L − 1, the time left, the freshness.
  CHECK(out[123] == Approx(1.0 / 5));
  CHECK(out[124] == Approx(4.0 / 5));
  CHECK(out[125] == 0.4f);
  CHECK(out[126] == 0.25f);
  // The ablation without the clock holds the time left at 1.
  const auto no_clock = agents::CompactLayout::make(planes.layout, 2, 4, /*time_left=*/false);
  agents::write_compact_input(planes.view(), no_clock, out.data());
  CHECK(out[125] == 1.0f);
}

TEST_CASE("Hand-worked compact values: the UAV's own cell, a corner block and the edge of the grid", "[compact]") {
  const Planes planes(1, 4);
  const auto layout = agents::CompactLayout::make(planes.layout, 2, 4);
  std::vector<float> out(layout.floats());
  agents::write_compact_input(planes.view(), layout, out.data());
  CHECK(out[12] == Approx(0.10f));         // window centre, m_T (plane 0) of cell 6·1 + 4 = 10
  CHECK(out[25 + 12] == Approx(2.10f));    // m_U (plane 2) of the same cell
  CHECK(out[50 + 12] == 1.0f);             // cell 10 is blocked (10 % 5 == 0)
  CHECK(out[0] == 0.0f);                   // (−1, 2): above the grid
  CHECK(out[50 + 4] == -1.0f);             // (−1, 6): beyond the corner
  CHECK(out[50 + 5 * 1 + 4] == -1.0f);     // (0, 6): right of the grid
  CHECK(out[75] == Approx(0.0f));          // block (0, 0) is cell 0 alone: m_T 0.00
  CHECK(out[75 + 15] == Approx(0.315f));   // block (3, 3): cells 28, 29, 34, 35, m_T 0.28 … 0.35
  CHECK(out[75 + 32 + 3] == Approx(0.5f));  // B of block (0, 3): cells 4 (open) and 5 (blocked)

}

TEST_CASE("The compact input drops what the features turn off and refuses another grid", "[compact]") {
  auto features = swarm::core::features_preset("vanilla");  // no belief, no freshness
  const auto planes = agents::ObservationLayout::make(6, features);
  const auto layout = agents::CompactLayout::make(planes, 2, 4);
  CHECK_FALSE(layout.belief);
  CHECK_FALSE(layout.freshness);
  CHECK(layout.floats() == 25u + 16u + 3u);  // terrain window, pooled B, row, column, time left
  std::vector<float> data(planes.floats(), 0.0f);
  data[planes.plane() * planes.position + 7] = 1.0f;  // (1, 1)
  std::vector<float> out(layout.floats());
  agents::write_compact_input({data.data(), &planes, 1.0f}, layout, out.data());
  CHECK(out[0] == -1.0f);  // (−1, −1)
  CHECK(out[12] == 0.0f);  // the own cell, open
  CHECK(out[43] == 1.0f);  // nothing of the episode has passed
  const auto other = agents::ObservationLayout::make(8, features);
  std::vector<float> bigger(other.floats(), 0.0f);
  CHECK_THROWS_WITH(agents::write_compact_input({bigger.data(), &other, 1.0f}, layout, out.data()),
                    Catch::Contains("does not match"));
  CHECK_THROWS_WITH(agents::CompactLayout::make(planes, -1, 4), Catch::Contains("radius"));
}

namespace {

// The pooled map as first written: every cell added to its block's double sum
// in row-major order, one cell at a time. write_pooled's faster loops must
// give these bits exactly.
std::vector<float> reference_pooled(const std::vector<float>& plane, int side, int p) {
  std::vector<double> sums(static_cast<std::size_t>(p) * p, 0.0);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      int i = 0, j = 0;
      while ((i + 1) * side / p <= y) ++i;
      while ((j + 1) * side / p <= x) ++j;
      sums[static_cast<std::size_t>(i) * p + j] += plane[static_cast<std::size_t>(y) * side + x];
    }
  std::vector<float> out;
  for (int i = 0; i < p; ++i)
    for (int j = 0; j < p; ++j) {
      const int cells = ((i + 1) * side / p - i * side / p) * ((j + 1) * side / p - j * side / p);
      out.push_back(static_cast<float>(sums[static_cast<std::size_t>(i) * p + j] / cells));
    }
  return out;
}

}  // namespace

TEST_CASE("The pooled map is bit for bit the plain row-major sum, for even, odd and extreme block counts",
          "[compact]") {
  swarm::core::Rng rng(99);
  for (const int side : {6, 12, 37, 50}) {
    for (const int p : {1, 2, 3, 5, 8, side}) {
      if (p > side) continue;
      const auto planes = agents::ObservationLayout::make(side, swarm::core::Features{});
      std::vector<float> data(planes.floats(), 0.0f);
      // Values of very different magnitudes, so that any change in the order of additions shows.
      for (auto& v : data) v = static_cast<float>(rng.uniform() * std::pow(10.0, -6.0 * rng.uniform()));
      for (std::size_t c = 0; c < planes.plane(); ++c) data[planes.plane() * planes.position + c] = c == 3 ? 1.0f : 0.0f;
      const auto layout = agents::CompactLayout::make(planes, 1, p);
      std::vector<float> out(layout.floats());
      agents::write_compact_input({data.data(), &planes, 1.0f}, layout, out.data());
      const std::size_t blocks = static_cast<std::size_t>(p) * p;
      for (int channel : {planes.belief, planes.belief + 2, planes.blockage}) {
        const std::vector<float> plane(data.begin() + static_cast<std::ptrdiff_t>(planes.plane() * channel),
                                       data.begin() + static_cast<std::ptrdiff_t>(planes.plane() * (channel + 1)));
        const std::size_t block_index = channel == planes.belief ? 0 : channel == planes.blockage ? 2 : 1;
        const float* got = out.data() + layout.pooled_offset() + block_index * blocks;
        const std::vector<float> expected = reference_pooled(plane, side, p);
        INFO("L = " << side << ", P = " << p << ", channel " << channel);
        CHECK(std::memcmp(got, expected.data(), blocks * sizeof(float)) == 0);
      }
    }
  }
}

TEST_CASE("An environment's compact inputs written together are each UAV's own, bit for bit, across episodes",
          "[compact]") {
  // Gated downlink with burst loss: some steps have UAVs on their own copies, others share the global map.
  swarm::sim::Env env(swarm::core::load_scenario_file(SWARM_SOURCE_DIR "/scenarios/default.yaml",
                                                      {"link.burst.enter=0.1", "link.burst.leave=0.3"}));
  const auto layout = agents::CompactLayout::make(env.observation_layout(), 5, 8);
  swarm::sim::CompactInputs cached(layout);
  std::vector<float> together(layout.floats() * 3), cache_out(together.size()), alone(together.size());
  swarm::core::Rng rng(5);
  int own_copy_steps = 0;
  for (std::uint64_t seed : {1u, 2u}) {
    env.reset(seed);
    for (int t = 0; t < 120; ++t) {
      swarm::sim::write_compact_inputs(env, layout, together.data());
      cached.write(env, cache_out.data());
      for (int k = 0; k < 3; ++k) agents::write_compact_input(env.observation(k), layout, alone.data() + k * layout.floats());
      REQUIRE(std::memcmp(together.data(), alone.data(), together.size() * sizeof(float)) == 0);
      REQUIRE(std::memcmp(cache_out.data(), alone.data(), together.size() * sizeof(float)) == 0);
      for (int k = 0; k < 3; ++k) own_copy_steps += env.onboard(k).belief_is_global ? 0 : 1;
      env.step({static_cast<int>(rng.below(5)), static_cast<int>(rng.below(5)), static_cast<int>(rng.below(5))});
    }
  }
  CHECK(own_copy_steps > 0);  // the test saw UAVs holding their own copies
}
