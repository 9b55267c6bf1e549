#include <catch2/catch.hpp>
#include <set>

#include "agents/observation.hpp"
#include "policies/greedy_policy.hpp"
#include "policies/policy.hpp"
#include "policies/random_policy.hpp"

namespace {

// A 9×9 observation with full features, the UAV at (4,4).
struct HandObservation {
  swarm::agents::ObservationLayout layout = swarm::agents::ObservationLayout::make(9, swarm::core::Features{});
  std::vector<float> data = std::vector<float>(layout.floats(), 0.0f);
  HandObservation() { set_position(4, 4); }
  float& at(int channel, int x, int y) { return data[layout.plane() * channel + y * 9 + x]; }
  void set_position(int x, int y) {
    std::fill(data.begin() + long(layout.plane() * layout.position),
              data.begin() + long(layout.plane() * (layout.position + 1)), 0.0f);
    at(layout.position, x, y) = 1.0f;
  }
  swarm::agents::ObservationView view() const { return {data.data(), &layout}; }
};

}  // namespace

TEST_CASE("Greedy moves towards the most undetermined mass", "[policy][greedy]") {
  HandObservation o;
  for (int y = 0; y < 9; ++y) o.at(o.layout.belief + 2, 6, y) = 1.0f;  // m_U = 1 only in column x = 6
  swarm::policies::GreedyPolicy greedy(1);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    greedy.reset(seed);
    CHECK(greedy.act(o.view()) == swarm::core::kEast);
  }
  // Column x = 2 is equally close on the west side: a tie, broken at random.
  for (int y = 0; y < 9; ++y) o.at(o.layout.belief + 2, 2, y) = 1.0f;
  std::set<int> chosen;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    greedy.reset(seed);
    chosen.insert(greedy.act(o.view()));
  }
  CHECK(chosen == std::set<int>{swarm::core::kWest, swarm::core::kEast});
}

TEST_CASE("Greedy never scores a move off the grid", "[policy][greedy]") {
  HandObservation o;
  o.set_position(0, 0);
  for (int i = 0; i < 81; ++i) o.data[o.layout.plane() * (o.layout.belief + 2) + i] = 1.0f;
  swarm::policies::GreedyPolicy greedy(4);
  std::set<int> chosen;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    greedy.reset(seed);
    chosen.insert(greedy.act(o.view()));
  }
  // From the corner, south and east see the most cells; north and west are off the grid.
  CHECK(chosen == std::set<int>{swarm::core::kSouth, swarm::core::kEast});
}

TEST_CASE("Greedy leaves a blocked zone by a shortest path", "[policy][greedy]") {
  HandObservation o;
  // Blocked: every cell with x <= 6; the UAV at (4,4) is 3 steps from x = 7.
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x <= 6; ++x) o.at(o.layout.blockage, x, y) = 1.0f;
  for (int i = 0; i < 81; ++i) o.data[o.layout.plane() * (o.layout.belief + 2) + i] = 1.0f;
  swarm::policies::GreedyPolicy greedy(1);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    greedy.reset(seed);
    CHECK(greedy.act(o.view()) == swarm::core::kEast);
  }
}

TEST_CASE("Greedy is reproducible from its seed", "[policy][greedy][determinism]") {
  HandObservation o;  // at the centre with radius 1 every action sees 5 cells: a five-way tie
  for (int i = 0; i < 81; ++i) o.data[o.layout.plane() * (o.layout.belief + 2) + i] = 1.0f;
  swarm::policies::GreedyPolicy a(1), b(1), c(1);
  a.reset(9);
  b.reset(9);
  c.reset(10);
  std::vector<int> from_a, from_b, from_c;
  for (int i = 0; i < 50; ++i) {
    from_a.push_back(a.act(o.view()));
    from_b.push_back(b.act(o.view()));
    from_c.push_back(c.act(o.view()));
  }
  CHECK(from_a == from_b);
  CHECK(from_a != from_c);
  CHECK(std::set<int>(from_a.begin(), from_a.end()).size() == 5);
}

TEST_CASE("Random draws every action about equally", "[policy][random]") {
  swarm::policies::RandomPolicy policy;
  policy.reset(3);
  HandObservation o;
  int counts[5] = {};
  for (int i = 0; i < 50000; ++i) ++counts[policy.act(o.view())];
  for (int c : counts) CHECK(std::abs(c - 10000) < 500);  // ~5.6 standard deviations
}

TEST_CASE("Policies are made by name and refuse what they cannot use", "[policy][errors]") {
  swarm::core::Scenario s;
  CHECK(swarm::policies::make_policy("random", s)->name() == "random");
  CHECK(swarm::policies::make_policy("greedy", s)->name() == "greedy");
  CHECK_THROWS_WITH(swarm::policies::make_policy("ppo", s), Catch::Contains("unknown policy 'ppo'; allowed: random, greedy, torch:PATH"));
  s.features.belief_obs = false;
  CHECK_THROWS_WITH(swarm::policies::make_policy("greedy", s), Catch::Contains("features.belief_obs is off"));
}
