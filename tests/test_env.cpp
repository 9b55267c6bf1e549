#include <catch2/catch.hpp>
#include <cmath>

#include "env_fixtures.hpp"
#include "policies/rollout.hpp"

using swarm::evidence::deng_entropy;
using swarm::evidence::Mass;
using Catch::Matchers::WithinAbs;
namespace test = swarm::test;

namespace {

int cell_of(const swarm::sim::Env& env, int x, int y) { return env.world().grid.flat({x, y}); }

void require_mass(const Mass& m, double t, double n, double u) {
  REQUIRE_THAT(m.t, WithinAbs(t, 1e-12));
  REQUIRE_THAT(m.n, WithinAbs(n, 1e-12));
  REQUIRE_THAT(m.u, WithinAbs(u, 1e-12));
}

// Entropy of the miss evidence (0, a, 1 − a) after fusing into ignorance.
double entropy_after_miss(double a) { return deng_entropy({0, a, 1 - a}); }

}  // namespace

TEST_CASE("Buffer on entering a zone, psi-weighted sync on leaving it (hand-worked)", "[env][aoi]") {
  const auto s = test::corridor_scenario();
  swarm::sim::Env env(s);
  env.reset(1, test::corridor_world(s));
  const double decay = 0.995, eta = 0.05;

  // t = 1, 2, 3: east through the zone (4,5), (5,5), (6,5): no link.
  for (int t = 1; t <= 3; ++t) {
    const auto& r = env.step({test::kEast});
    REQUIRE_FALSE(env.linked(0));
    REQUIRE(env.onboard(0).freshness == t);
    REQUIRE(env.onboard(0).buffer.size() == std::size_t(t));
    REQUIRE(r.evidence_gain == 0.0);              // nothing reached the map
    REQUIRE_THAT(r.staleness, WithinAbs(t / 20.0, 1e-15));
    REQUIRE_THAT(r.reward, WithinAbs(-t / 20.0 - 1.0, 1e-12));  // freshness and step terms
  }
  REQUIRE(env.belief().at(cell_of(env, 4, 5)).u == 1.0);  // the ground station knows nothing yet
  REQUIRE(env.onboard(0).buffer[0].t_obs == 1);
  REQUIRE(env.onboard(0).buffer[2].cell == cell_of(env, 6, 5));

  // t = 4: out at (7,5). The records of t = 1, 2, 3 are 3, 2, 1 steps old.
  const auto& r = env.step({test::kEast});
  REQUIRE(env.linked(0));
  REQUIRE(env.onboard(0).freshness == 0);
  REQUIRE(env.onboard(0).buffer.empty());
  double gain = 0;
  const int xs[] = {4, 5, 6};
  for (int i = 0; i < 3; ++i) {
    const double psi = std::exp(-eta * (3 - i));
    const double committed = 0.9 * psi;
    require_mass(env.belief().at(cell_of(env, xs[i], 5)), 0, committed * decay, 1 - committed * decay);
    gain += std::log(3.0) - entropy_after_miss(committed);
  }
  require_mass(env.belief().at(cell_of(env, 7, 5)), 0, 0.9 * decay, 1 - 0.9 * decay);
  gain += std::log(3.0) - entropy_after_miss(0.9);
  REQUIRE_THAT(r.evidence_gain, WithinAbs(gain, 1e-12));
  REQUIRE_THAT(r.reward, WithinAbs(0.25 * gain - 1.0, 1e-12));
  const auto& m = env.metrics();
  CHECK(m.records_buffered == 3);
  CHECK(m.records_synced == 3);
  CHECK(m.records_dropped == 0);
  CHECK(m.blocked_steps == 3);
  CHECK(m.peak_freshness == 3);
  CHECK_THAT(m.mean_freshness, WithinAbs((1 + 2 + 3 + 0) / 4.0, 1e-15));
  CHECK_THAT(m.episode_return, WithinAbs(-1.05 - 1.1 - 1.15 + 0.25 * gain - 1.0, 1e-12));
}

TEST_CASE("A full buffer drops its oldest record and counts it", "[env][aoi]") {
  auto s = test::corridor_scenario();
  s.buffer_limit = 2;
  swarm::sim::Env env(s);
  env.reset(1, test::corridor_world(s));
  for (int t = 0; t < 4; ++t) env.step({test::kEast});
  CHECK(env.metrics().records_dropped == 1);
  CHECK(env.metrics().records_synced == 2);
  // The record of t = 1 at (4,5) was dropped: the ground station never heard of it.
  CHECK(env.belief().at(cell_of(env, 4, 5)).u == 1.0);
  CHECK(env.belief().at(cell_of(env, 5, 5)).n > 0.0);
}

TEST_CASE("Gated vs ideal downlink: what a blocked UAV holds", "[env][downlink]") {
  auto s = test::corridor_scenario();
  for (const auto mode : {swarm::core::Downlink::kGated, swarm::core::Downlink::kIdeal}) {
    s.downlink = mode;
    swarm::sim::Env env(s);
    env.reset(1, test::corridor_world(s));
    env.step({test::kStay});  // t = 1 at (3,5): linked, its own cell fused
    env.step({test::kEast});  // t = 2 at (4,5): blocked
    const auto obs = env.observation(0);
    const std::size_t plane = env.observation_layout().plane();
    const int home = cell_of(env, 3, 5), here = cell_of(env, 4, 5);
    // Both hold what the ground station had for (3,5): 0.9 after two decays.
    CHECK(obs.channel(1)[home] == Approx(float(0.9 * 0.995 * 0.995)));
    if (mode == swarm::core::Downlink::kGated) {
      // The UAV fused its own reading of (4,5) into its copy and decayed it.
      CHECK(obs.channel(1)[here] == Approx(float(0.9 * 0.995)));
      CHECK(obs.channel(2)[here] == Approx(float(1 - 0.9 * 0.995)));
      CHECK(&env.held_belief(0) != &env.belief());
    } else {
      // Ideal downlink shows the global map, which has not heard of (4,5).
      CHECK(obs.channel(1)[here] == 0.0f);
      CHECK(obs.channel(2)[here] == 1.0f);
      CHECK(&env.held_belief(0) == &env.belief());
    }
    CHECK(obs.data[plane * 2 + here] == obs.channel(2)[here]);
    // Back with a link, both hold the global map again.
    env.step({test::kEast});
    env.step({test::kEast});
    env.step({test::kEast});
    CHECK(env.linked(0));
    CHECK(&env.held_belief(0) == &env.belief());
    CHECK(env.observation(0).channel(1)[here] == Approx(float(env.belief().at(here).n)));
  }
}

TEST_CASE("Verification: a claimed target is verified and its cell reset", "[env][verify]") {
  auto s = test::corridor_scenario();
  s.sensor.p_hit = 1.0;
  s.sensor.p_false = 0.1;
  s.sensor.falloff = 0.0;
  s.target_count = 2;
  s.mission = 2;
  swarm::sim::Env env(s);
  // A hit carries (1 − 0.1, 0, 0.1): one hit from ignorance qualifies
  // (m_T = 0.9 ≥ 0.8, m_U = 0.1 ≤ 0.1).
  env.reset(3, swarm::sim::make_world(s, {}, {{3, 5}, {11, 11}}, {{3, 5}}));
  const auto& r = env.step({test::kStay});
  CHECK(r.verified == 1);
  CHECK(r.false_claims == 0);
  CHECK(env.world().target_active[0] == 0);
  CHECK(env.world().target_active[1] == 1);
  // Reset to (0, 1, 0), then decayed.
  require_mass(env.belief().at(cell_of(env, 3, 5)), 0, 0.995, 0.005);
  const double gain = std::log(3.0) - deng_entropy({0.9, 0, 0.1});
  CHECK_THAT(r.evidence_gain, WithinAbs(gain, 1e-12));
  CHECK_THAT(r.reward, WithinAbs(200.0 + 0.25 * gain - 1.0, 1e-12));
  CHECK_FALSE(r.done);
  CHECK(env.metrics().verified == 1);
}

TEST_CASE("Verification: a claim on an empty cell is a false claim", "[env][verify]") {
  auto s = test::corridor_scenario();
  s.sensor.p_hit = 1.0;
  s.sensor.p_false = 0.1;
  s.sensor.falloff = 0.0;
  swarm::sim::Env env(s);
  const auto world = swarm::sim::make_world(s, {}, {{11, 11}}, {{3, 5}});
  int false_claims = 0, quiet = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    env.reset(seed, world);
    const auto& r = env.step({test::kStay});
    CHECK(r.verified == 0);
    // A miss on an empty cell is (0, 1, 0); a false alarm (0.9, 0, 0.1) is
    // claimed and reset to (0, 1, 0). Either way the cell ends the same.
    require_mass(env.belief().at(cell_of(env, 3, 5)), 0, 0.995, 0.005);
    if (r.false_claims == 1) {
      ++false_claims;
      CHECK_THAT(r.evidence_gain, WithinAbs(std::log(3.0) - deng_entropy({0.9, 0, 0.1}), 1e-12));
    } else {
      ++quiet;
      CHECK_THAT(r.evidence_gain, WithinAbs(std::log(3.0), 1e-12));
    }
    CHECK(env.metrics().false_claims == r.false_claims);
  }
  // About 10% of first readings are false alarms.
  CHECK(false_claims > 5);
  CHECK(quiet > 150);
}

TEST_CASE("A blocked UAV claims nothing", "[env][verify]") {
  auto s = test::corridor_scenario();
  s.sensor.p_hit = 1.0;
  s.sensor.p_false = 0.1;
  s.sensor.falloff = 0.0;
  swarm::sim::Env env(s);
  env.reset(3, swarm::sim::make_world(s, {{5, 5}}, {{4, 5}}, {{3, 5}}));
  env.step({test::kEast});  // onto the target, inside the zone
  CHECK(env.metrics().verified == 0);
  env.step({3});            // west, back out: the buffered hit reaches the map
  // ψ = e^{-0.05}: the hit (0.9, 0, 0.1) arrives as (0.856, 0, 0.144): m_U > 0.1, not claimed.
  CHECK(env.metrics().verified == 0);
  CHECK_THAT(env.belief().at(cell_of(env, 4, 5)).t, WithinAbs(0.9 * std::exp(-0.05) * 0.995, 1e-12));
}

TEST_CASE("Episodes end on success or at the horizon", "[env]") {
  auto s = test::corridor_scenario();
  s.sensor.p_hit = 1.0;
  s.sensor.falloff = 0.0;
  s.horizon = 5;
  swarm::sim::Env env(s);
  env.reset(0, swarm::sim::make_world(s, {}, {{3, 5}}, {{3, 5}}));
  const auto& r = env.step({test::kStay});
  CHECK(r.done);
  CHECK(r.success);
  CHECK(env.metrics().length == 1);
  CHECK_THROWS_WITH(env.step({test::kStay}), Catch::Contains("episode is over"));

  env.reset(0, test::corridor_world(s));
  for (int t = 1; t <= 5; ++t) CHECK(env.step({test::kStay}).done == (t == 5));
  CHECK_FALSE(env.metrics().success);
  CHECK(env.metrics().length == 5);
}

TEST_CASE("Moves follow the action table and stop at the edge", "[env]") {
  const auto s = test::corridor_scenario();
  swarm::sim::Env env(s);
  env.reset(0, swarm::sim::make_world(s, {}, {{11, 11}}, {{0, 0}}));
  env.step({1});  // north: off the grid, stays
  CHECK(env.position(0) == swarm::core::Cell{0, 0});
  env.step({2});  // south
  CHECK(env.position(0) == swarm::core::Cell{0, 1});
  env.step({4});  // east
  CHECK(env.position(0) == swarm::core::Cell{1, 1});
  env.step({3});  // west
  CHECK(env.position(0) == swarm::core::Cell{0, 1});
  CHECK_THROWS_WITH(env.step({5}), Catch::Contains("action 5 of UAV 0 is not one of 0 stay"));
  CHECK_THROWS_WITH(env.step({0, 0}), Catch::Contains("2 actions for 1 UAVs"));
}

TEST_CASE("Observation channels are laid out as docs/model.md §6", "[env][observation]") {
  const auto s = test::corridor_scenario();
  swarm::sim::Env env(s);
  env.reset(0, test::corridor_world(s));
  const auto& layout = env.observation_layout();
  REQUIRE(layout.channels == 6);
  const auto obs = env.observation(0);
  CHECK(obs.channel(layout.belief + 2)[0] == 1.0f);                    // m_U
  CHECK(obs.channel(layout.blockage)[cell_of(env, 5, 5)] == 1.0f);     // B
  CHECK(obs.channel(layout.blockage)[cell_of(env, 3, 5)] == 0.0f);
  CHECK(obs.own_cell() == cell_of(env, 3, 5));                         // one-hot
  for (int t = 0; t < 2; ++t) env.step({test::kEast});
  CHECK(env.observation(0).own_cell() == cell_of(env, 5, 5));
  CHECK(env.observation(0).channel(layout.position)[cell_of(env, 3, 5)] == 0.0f);
  CHECK(env.observation(0).channel(layout.freshness)[17] == Approx(2.0 / 20.0));  // min(Δ/Δmax, 1)
}

TEST_CASE("Same scenario, seed and actions give a bit-identical trajectory", "[env][determinism]") {
  const auto scenario = swarm::core::load_scenario_file(SWARM_SOURCE_DIR "/scenarios/default.yaml");
  swarm::sim::Env a(scenario), b(scenario);
  auto team_a = swarm::policies::make_team("greedy", scenario);
  auto team_b = swarm::policies::make_team("greedy", scenario);
  const auto ra = swarm::policies::run_episode(a, team_a, 7);
  const auto rb = swarm::policies::run_episode(b, team_b, 7);
  REQUIRE(ra.digest == rb.digest);
  REQUIRE(ra.metrics.episode_return == rb.metrics.episode_return);
  // Reusing an Env gives the same again.
  REQUIRE(swarm::policies::run_episode(a, team_a, 7).digest == ra.digest);
  REQUIRE(swarm::policies::run_episode(a, team_a, 8).digest != ra.digest);
}

TEST_CASE("Fixed-seed digests", "[env][determinism]") {
  // Recorded from this implementation; a change here means the trajectory of
  // docs/model.md's model changed and must be explained.
  const auto scenario = swarm::core::load_scenario_file(SWARM_SOURCE_DIR "/scenarios/default.yaml");
  swarm::sim::Env env(scenario);
  auto greedy = swarm::policies::make_team("greedy", scenario);
  auto random = swarm::policies::make_team("random", scenario);
  auto least_visited = swarm::policies::make_team("least-visited", scenario);
  const auto g = swarm::policies::run_episode(env, greedy, 0);
  const auto r = swarm::policies::run_episode(env, random, 0);
  const auto v = swarm::policies::run_episode(env, least_visited, 0);
  CHECK(swarm::core::to_hex(g.digest) == "0dae5031e5c54373");
  CHECK(swarm::core::to_hex(r.digest) == "e2a7df3922595db2");
  CHECK(swarm::core::to_hex(v.digest) == "9a1444533ac6d51c");
  // Under the verification weight before issue 24 (w_v = 250) the digests
  // recorded then come back: only the reward changed, not the trajectories.
  auto before = scenario;
  before.reward.verify = 250;
  swarm::sim::Env old_env(before);
  CHECK(swarm::core::to_hex(swarm::policies::run_episode(old_env, greedy, 0).digest) == "0adacf0c4097f9fe");
  CHECK(swarm::core::to_hex(swarm::policies::run_episode(old_env, random, 0).digest) == "c4ee4a9edea3092d");
}
