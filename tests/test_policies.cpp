#include <catch2/catch.hpp>
#include <algorithm>
#include <set>

#include "agents/observation.hpp"
#include "core/grid.hpp"
#include "policies/coverage_greedy_policy.hpp"
#include "policies/lawnmower_policy.hpp"
#include "policies/least_visited_policy.hpp"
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

// The first `count` actions a policy takes on one observation after reset(seed).
std::vector<int> actions_from(swarm::policies::Policy& policy, std::uint64_t seed, const HandObservation& o, int count) {
  policy.reset(seed);
  std::vector<int> actions;
  for (int i = 0; i < count; ++i) actions.push_back(policy.act(o.view()));
  return actions;
}

}  // namespace

TEST_CASE("Coverage greedy moves towards the most undetermined mass", "[policy][coverage-greedy]") {
  HandObservation o;
  for (int y = 0; y < 9; ++y) o.at(o.layout.belief + 2, 6, y) = 1.0f;  // m_U = 1 only in column x = 6
  swarm::policies::CoverageGreedyPolicy greedy(1);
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

TEST_CASE("Coverage greedy never scores a move off the grid", "[policy][coverage-greedy]") {
  HandObservation o;
  o.set_position(0, 0);
  for (int i = 0; i < 81; ++i) o.data[o.layout.plane() * (o.layout.belief + 2) + i] = 1.0f;
  swarm::policies::CoverageGreedyPolicy greedy(4);
  std::set<int> chosen;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    greedy.reset(seed);
    chosen.insert(greedy.act(o.view()));
  }
  // From the corner, south and east see the most cells; north and west are off the grid.
  CHECK(chosen == std::set<int>{swarm::core::kSouth, swarm::core::kEast});
}

TEST_CASE("Coverage greedy leaves a blocked zone by a shortest path", "[policy][coverage-greedy]") {
  HandObservation o;
  // Blocked: every cell with x <= 6; the UAV at (4,4) is 3 steps from x = 7.
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x <= 6; ++x) o.at(o.layout.blockage, x, y) = 1.0f;
  for (int i = 0; i < 81; ++i) o.data[o.layout.plane() * (o.layout.belief + 2) + i] = 1.0f;
  swarm::policies::CoverageGreedyPolicy greedy(1);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    greedy.reset(seed);
    CHECK(greedy.act(o.view()) == swarm::core::kEast);
  }
}

TEST_CASE("Coverage greedy is reproducible from its seed", "[policy][coverage-greedy][determinism]") {
  HandObservation o;  // at the centre with radius 1 every action sees 5 cells: a five-way tie
  for (int i = 0; i < 81; ++i) o.data[o.layout.plane() * (o.layout.belief + 2) + i] = 1.0f;
  swarm::policies::CoverageGreedyPolicy a(1), b(1), c(1);
  const auto from_a = actions_from(a, 9, o, 50);
  CHECK(actions_from(b, 9, o, 50) == from_a);
  CHECK(actions_from(c, 10, o, 50) != from_a);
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
  CHECK(swarm::policies::make_policy("least-visited", s)->name() == "least-visited");
  CHECK(swarm::policies::make_policy("coverage-greedy", s)->name() == "coverage-greedy");
  CHECK(swarm::policies::make_policy("greedy", s)->name() == "coverage-greedy");  // the alias
  CHECK_THROWS_WITH(swarm::policies::make_policy("ppo", s),
                    Catch::Contains("unknown policy 'ppo'; allowed: least-visited (the paper's Least-Visited Greedy)"));
  CHECK_THAT(swarm::policies::describe_policy("greedy"), Catch::StartsWith("greedy, an alias of coverage-greedy"));
  CHECK_THAT(swarm::policies::describe_policy("least-visited"), Catch::StartsWith("Least-Visited Greedy (the paper's)"));
  s.features.belief_obs = false;
  CHECK_THROWS_WITH(swarm::policies::make_policy("greedy", s), Catch::Contains("features.belief_obs is off"));
  CHECK(swarm::policies::make_policy("least-visited", s)->name() == "least-visited");  // it reads no belief
  s.features.belief_obs = true;
  s.observed_belief = swarm::core::ObservedBelief::kBayes;
  CHECK_THROWS_WITH(swarm::policies::make_policy("coverage-greedy", s), Catch::Contains("does not have; allowed there: least-visited"));
}

namespace {

// Least-visited on a hand observation: each act first counts the coverage
// zone around the cell the observation puts the UAV on.
int visit(swarm::policies::LeastVisitedPolicy& policy, HandObservation& o, int x, int y) {
  o.set_position(x, y);
  return policy.act(o.view());
}

std::uint32_t visits_at(const swarm::policies::LeastVisitedPolicy& policy, int x, int y) {
  return policy.visits().at(static_cast<std::size_t>(y * 9 + x));
}

}  // namespace

TEST_CASE("Least-visited counts its own coverage zone and takes the least-visited cell", "[policy][least-visited]") {
  using namespace swarm::core;
  HandObservation o;
  swarm::policies::LeastVisitedPolicy policy(1);
  SECTION("at the start every candidate has been seen once: a five-way tie") {
    std::set<int> chosen;
    for (std::uint64_t seed = 0; seed < 60; ++seed) {
      policy.reset(seed);
      chosen.insert(visit(policy, o, 4, 4));
      CHECK(visits_at(policy, 4, 4) == 1);
      CHECK(visits_at(policy, 5, 4) == 1);
      CHECK(visits_at(policy, 6, 4) == 0);  // outside radius 1
    }
    CHECK(chosen.size() == 5);
  }
  SECTION("after a step east it never turns back or stays") {
    // (4,4) then (5,4): (4,4) and (5,4) are in both zones (2 each); (5,3), (5,5)
    // and (6,4) only in the second (1 each). From (5,4): stay 2, W 2, N/S/E 1.
    std::set<int> chosen;
    for (std::uint64_t seed = 0; seed < 60; ++seed) {
      policy.reset(seed);
      visit(policy, o, 4, 4);
      chosen.insert(visit(policy, o, 5, 4));
      CHECK(visits_at(policy, 4, 4) == 2);
      CHECK(visits_at(policy, 5, 4) == 2);
      CHECK(visits_at(policy, 6, 4) == 1);
    }
    CHECK(chosen == std::set<int>{kNorth, kSouth, kEast});
  }
  SECTION("in a corner the one least-visited neighbour wins, whatever the seed") {
    // (1,0) then (0,0): counts (0,0) 2, (1,0) 2, (0,1) 1, (2,0) 1, (1,1) 1.
    // From (0,0), north and west are off the grid: stay 2, east 2, south 1.
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      policy.reset(seed);
      visit(policy, o, 1, 0);
      CHECK(visit(policy, o, 0, 0) == kSouth);
    }
  }
}

TEST_CASE("Least-visited keeps its counts through a blockage and forgets them at reset", "[policy][least-visited]") {
  using namespace swarm::core;
  HandObservation o;
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x <= 6; ++x) o.at(o.layout.blockage, x, y) = 1.0f;  // blocked: x <= 6
  swarm::policies::LeastVisitedPolicy policy(1);
  policy.reset(3);
  // Blocked at (6,4): the way out is east whatever the counts say, and the
  // zone it sensed there is counted.
  CHECK(visit(policy, o, 6, 4) == kEast);
  CHECK(visits_at(policy, 6, 4) == 1);
  CHECK(visits_at(policy, 7, 4) == 1);
  // Out at (7,4): (6,4) and (7,4) were seen twice, (7,3), (7,5), (8,4) once.
  std::set<int> chosen;
  for (int i = 0; i < 40; ++i) {
    policy.reset(static_cast<std::uint64_t>(i));
    visit(policy, o, 6, 4);
    chosen.insert(visit(policy, o, 7, 4));
    CHECK(visits_at(policy, 6, 4) == 2);
  }
  CHECK(chosen == std::set<int>{kNorth, kSouth, kEast});
  policy.reset(3);
  CHECK(policy.visits().empty());
  visit(policy, o, 8, 8);
  CHECK(visits_at(policy, 6, 4) == 0);
  CHECK(visits_at(policy, 8, 8) == 1);
}

TEST_CASE("Least-visited reads neither the belief nor the freshness planes", "[policy][least-visited]") {
  HandObservation full, other;
  for (int i = 0; i < 81; ++i) other.data[other.layout.plane() * (other.layout.belief + 2) + i] = float(i % 7) / 7;
  swarm::agents::ObservationLayout vanilla =
      swarm::agents::ObservationLayout::make(9, swarm::core::features_preset("vanilla"));
  std::vector<float> bare(vanilla.floats(), 0.0f);
  swarm::policies::LeastVisitedPolicy a(2), b(2), c(2);
  a.reset(5);
  b.reset(5);
  c.reset(5);
  const int path[][2] = {{4, 4}, {4, 5}, {5, 5}, {5, 6}, {6, 6}, {6, 7}, {5, 7}, {4, 7}};
  for (const auto& at : path) {
    full.set_position(at[0], at[1]);
    other.set_position(at[0], at[1]);
    std::fill(bare.begin() + long(vanilla.plane() * vanilla.position), bare.begin() + long(vanilla.plane() * (vanilla.position + 1)), 0.0f);
    bare[vanilla.plane() * vanilla.position + at[1] * 9 + at[0]] = 1.0f;
    const int chosen = a.act(full.view());
    CHECK(b.act(other.view()) == chosen);
    CHECK(c.act({bare.data(), &vanilla}) == chosen);
  }
}

TEST_CASE("Least-visited is reproducible from its seed", "[policy][least-visited][determinism]") {
  HandObservation o;
  swarm::policies::LeastVisitedPolicy a(1), b(1), c(1);
  // The same observation every time: the counts grow alike, the ties are drawn.
  const auto from_a = actions_from(a, 9, o, 50);
  CHECK(actions_from(b, 9, o, 50) == from_a);
  CHECK(actions_from(c, 10, o, 50) != from_a);
}

namespace {

// An L × L observation with only the planes a position-only policy reads.
struct PositionObservation {
  swarm::agents::ObservationLayout layout;
  std::vector<float> data;
  explicit PositionObservation(int size)
      : layout(swarm::agents::ObservationLayout::make(size, swarm::core::features_preset("vanilla"))),
        data(layout.floats(), 0.0f) {}
  swarm::agents::ObservationView at(int x, int y) {
    std::fill(data.begin(), data.end(), 0.0f);
    data[layout.plane() * layout.position + y * layout.size + x] = 1.0f;
    return {data.data(), &layout};
  }
};

}  // namespace

TEST_CASE("Lawnmower: lanes 2r + 1 apart in a closed loop, by hand", "[policy][lawnmower]") {
  using namespace swarm::core;
  swarm::policies::LawnmowerPolicy mower(1);
  // 12 × 12, r = 1: four lanes (an even number), the first and last r rows in.
  CHECK(mower.lanes(12) == std::vector<int>{1, 4, 7, 10});
  // 50 × 50, r = 4: six lanes, no gap over 9 rows.
  CHECK(swarm::policies::LawnmowerPolicy(4).lanes(50) == std::vector<int>{4, 12, 20, 29, 37, 45});
  CHECK(mower.lanes(2).empty());
  PositionObservation o(12);
  const struct {
    int x, y, action;
    const char* why;
  } moves[] = {
      {5, 1, kEast, "lane 0 runs east"},
      {11, 1, kSouth, "lane 0's end: down to lane 1"},
      {11, 2, kSouth, "under lane 0's end, on the way down"},
      {11, 4, kWest, "lane 1 runs west"},
      {1, 4, kSouth, "lane 1's end is column 1"},
      {1, 5, kSouth, "under lane 1's end"},
      {1, 7, kEast, "lane 2 runs east"},
      {4, 10, kWest, "the last lane runs west"},
      {1, 10, kWest, "the last lane's end: into the return column"},
      {0, 10, kNorth, "the return column, back to lane 0"},
      {0, 1, kEast, "the return column meets lane 0"},
      {0, 0, kSouth, "above lane 0 in the return column"},
      {5, 0, kSouth, "above the first lane"},
      {5, 11, kNorth, "below the last lane"},
      {5, 2, kNorth, "between lanes 0 and 1, nearer lane 0"},
      {5, 3, kSouth, "between lanes 0 and 1, nearer lane 1"},
  };
  for (const auto& m : moves) {
    INFO(m.why);
    CHECK(mower.act(o.at(m.x, m.y)) == m.action);
  }
}

TEST_CASE("Lawnmower: from any cell it joins the loop, and one lap covers the whole grid", "[policy][lawnmower][property]") {
  const int size = 50, radius = 4;
  swarm::policies::LawnmowerPolicy mower(radius);
  PositionObservation o(size);
  const swarm::core::Grid grid(size);
  for (const swarm::core::Cell start : {swarm::core::Cell{0, 0}, {49, 49}, {25, 25}, {7, 33}, {0, 48}, {49, 16}}) {
    swarm::core::Cell here = start;
    std::vector<std::uint8_t> covered(static_cast<std::size_t>(grid.cells()), 0);
    // 60 steps to reach the loop at most, then a lap of 6 × 48 + 41 + 41 + 2 < 400.
    for (int step = 0; step < 460; ++step) {
      swarm::core::for_each_in_ball(grid, here, radius, [&](int cell, int) { covered[static_cast<std::size_t>(cell)] = 1; });
      here = grid.moved(here, mower.act(o.at(here.x, here.y)));
    }
    INFO("start " << start.x << "," << start.y);
    CHECK(std::count(covered.begin(), covered.end(), 1) == grid.cells());
  }
}
