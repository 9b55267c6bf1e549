// Claims as a deployed ground station makes them (docs/model.md §3 and §5.5,
// issue 38): claims.where fused (any cell that qualifies after the step's
// fusion, covered or not), claims.judge observed (judged where the targets
// were at the observation step of the newest record behind the claim), false
// claims that cost reward and can fail an episode. Hand-worked cases.
#include <catch2/catch.hpp>

#include <vector>

#include "core/scenario.hpp"
#include "ground_station/ground_station.hpp"
#include "sim/simulator.hpp"
#include "sim/world.hpp"

using swarm::core::Cell;
using swarm::core::ClaimJudge;
using swarm::core::ClaimWhere;
using swarm::core::Scenario;
using swarm::evidence::EvidenceRecord;
using swarm::evidence::Mass;

namespace {

// A hit at the default sensor: p_f/p_h = 1/9 at every distance.
const Mass kHit{8.0 / 9.0, 0.0, 1.0 / 9.0};

struct Claimed {
  int cell, observed;
  bool operator==(const Claimed& o) const { return cell == o.cell && observed == o.observed; }
};

Scenario station_scenario(ClaimWhere where) {
  Scenario s;
  s.features.aoi_weighting = false;  // records fused as read: two hits make m_U = 1/81
  s.claims.where = where;
  return s;
}

// One step of the ground station: `records` delivered at `now`, then the
// claims around a single linked UAV at `uav`.
std::vector<Claimed> claims_after(swarm::gs::GroundStation& ground, const std::vector<EvidenceRecord>& records, int now,
                                  Cell uav) {
  ground.begin_step();
  for (const auto& r : records) ground.deliver(r, now);
  std::vector<Claimed> claimed;
  ground.claim(&uav, 1, [&](int cell, int observed) { claimed.push_back({cell, observed}); });
  return claimed;
}

}  // namespace

TEST_CASE("claims.where fused: the ground station claims a qualifying cell no linked UAV covers", "[claims]") {
  const int far = 40 * 50 + 40, near = 2 * 50 + 1;  // (40, 40), out of reach of a UAV at (0, 0); (1, 2) in it
  const std::vector<EvidenceRecord> records = {{far, 3, kHit}, {near, 5, kHit}, {far, 4, kHit}, {near, 6, kHit}};
  SECTION("covered (the paper's): only the covered cell") {
    swarm::gs::GroundStation ground(station_scenario(ClaimWhere::kCovered));
    CHECK(claims_after(ground, records, 6, {0, 0}) == std::vector<Claimed>{{near, 6}});
    // The far cell still qualifies, unclaimed: (80/81, 0, 1/81).
    CHECK(ground.map().at(far).u == Approx(1.0 / 81));
    CHECK(ground.observed_step(far) == 4);
  }
  SECTION("fused: both, in ascending flat order, each with its newest record's step") {
    swarm::gs::GroundStation ground(station_scenario(ClaimWhere::kFused));
    CHECK(claims_after(ground, records, 6, {0, 0}) == std::vector<Claimed>{{near, 6}, {far, 4}});
    // Reset to (0, 1, 0), the observation step forgotten with the evidence.
    CHECK(ground.map().at(far).n == 1.0);
    CHECK(ground.observed_step(far) == 0);
    // A cell fused by one hit (m_U = 1/9) does not qualify; nothing else is judged.
    CHECK(claims_after(ground, {{far + 1, 7, kHit}}, 7, {0, 0}).empty());
    // Its second hit a step later: claimed wherever the UAV is, speaking for step 8.
    CHECK(claims_after(ground, {{far + 1, 8, kHit}}, 8, {49, 0}) == std::vector<Claimed>{{far + 1, 8}});
  }
  SECTION("an older record fused after a newer one leaves the newer step") {
    swarm::gs::GroundStation ground(station_scenario(ClaimWhere::kFused));
    CHECK(claims_after(ground, {{far, 9, kHit}, {far, 2, kHit}}, 9, {0, 0}) == std::vector<Claimed>{{far, 9}});
  }
}

TEST_CASE("claims.judge observed: a claim is judged where the target was when its evidence was read", "[claims][motion]") {
  Scenario s;
  s.grid_size = 20;
  s.uav_count = 1;
  s.target_count = 2;
  s.mission = 2;
  s.zone_count = 0;
  s.target_motion.model = swarm::core::TargetMotion::kRandomWalk;
  s.target_motion.speed = 1.0;  // every target moves every step (to a free cell on the grid)
  const auto world = swarm::sim::make_world(s, {}, {{10, 10}, {3, 3}}, {{0, 0}});
  const auto run_to_step_3 = [&](const Scenario& scenario, std::vector<std::vector<int>>& cells) {
    auto sim = std::make_unique<swarm::sim::Simulator>(scenario);
    sim->reset(21, world);
    cells = {sim->world().target_cells};
    for (int t = 1; t <= 3; ++t) {
      sim->begin_step({swarm::core::kStay});
      cells.push_back(sim->world().target_cells);
      if (t < 3) sim->finish_step(0.0);
    }
    return sim;
  };
  std::vector<std::vector<int>> cells;  // cells[t][h]: target h's cell after step t's motion
  SECTION("observed") {
    s.claims.judge = ClaimJudge::kObserved;
    auto sim = run_to_step_3(s, cells);
    REQUIRE(cells[1][0] != cells[3][0]);
    REQUIRE(sim->active_target_at(cells[1][0], 1) == 0);
    CHECK(sim->active_target_at(cells[0][0], 1) == (cells[0][0] == cells[1][0] ? 0 : -1));
    CHECK(sim->active_target_at(cells[2][1], 2) == 1);
    // Where target 0 was at step 1: verified, though it has moved on since.
    CHECK(sim->judge(cells[1][0], 1).target == 0);
    // Claimed again for the same sighting: it is verified already, a false claim.
    CHECK(sim->judge(cells[1][0], 1).target == -1);
    // Where it is now, seen now: it is no longer active.
    CHECK(sim->judge(cells[3][0], 3).target == -1);
    // Target 1 where it is now, from evidence of now.
    CHECK(sim->judge(cells[3][1], 3).target == 1);
    const auto& step = sim->finish_step(0.0);
    CHECK(step.verified == 2);
    CHECK(step.false_claims == 2);
    CHECK(step.success);
    REQUIRE(sim->claims().size() == 4);
    CHECK(sim->claims()[0] == swarm::sim::ClaimEvent{3, cells[1][0], 1, 0});
    CHECK(sim->claims()[1] == swarm::sim::ClaimEvent{3, cells[1][0], 1, -1});
    CHECK(sim->metrics().first_false_claim == 3);
  }
  SECTION("now (the paper's): the same claim finds nothing where the target was") {
    auto sim = run_to_step_3(s, cells);
    CHECK(sim->judge(cells[1][0], 1).target == (cells[1][0] == cells[3][0] ? 0 : -1));
    CHECK(sim->judge(cells[3][1], 1).target == 1);  // the observation step is ignored
  }
}

TEST_CASE("False claims cost reward.false_claim each, and past targets.max_false_claims the episode fails",
          "[claims]") {
  Scenario s;
  s.zone_count = 0;
  s.reward.false_claim = 5.0;
  s.claims.max_false = 2;
  const auto world = swarm::sim::make_world(s, {}, {{10, 10}}, {{0, 0}, {1, 1}, {2, 2}});
  swarm::sim::Simulator sim(s);
  sim.reset(1, world);
  const std::vector<int> stay(3, swarm::core::kStay);
  sim.begin_step(stay);
  sim.judge(0, 1);
  sim.judge(1, 1);
  const auto& first = sim.finish_step(0.25);
  // r = w_v·0 − c_s + w_g·G − w_f·0 − w_c·2 = −1 + 0.0625 − 10.
  CHECK(first.reward == Approx(-1.0 + 0.25 * 0.25 - 10.0));
  CHECK(first.false_claims == 2);
  CHECK_FALSE(first.done);  // two is not past the limit of two
  sim.begin_step(stay);
  sim.judge(2, 2);
  const auto& second = sim.finish_step(0.0);
  CHECK(second.done);
  CHECK_FALSE(second.success);
  CHECK(sim.metrics().false_claims_exceeded);
  CHECK(sim.metrics().first_false_claim == 1);
  CHECK(sim.metrics().length == 2);
  // Without a limit or a weight (the paper's rules) the same claims cost nothing and end nothing.
  Scenario paper;
  paper.zone_count = 0;
  swarm::sim::Simulator free_sim(paper);
  free_sim.reset(1, world);
  free_sim.begin_step(stay);
  free_sim.judge(0, 1);
  free_sim.judge(1, 1);
  free_sim.judge(2, 1);
  const auto& step = free_sim.finish_step(0.25);
  CHECK(step.reward == -1.0 + 0.25 * 0.25);
  CHECK_FALSE(step.done);
}

TEST_CASE("The claim keys parse, print and refuse bad values", "[claims][scenario]") {
  const auto s = swarm::core::parse_scenario(
      "claims: {judge: observed, where: fused}\ntargets: {max_false_claims: 40}\nreward: {false_claim: 2.5}\n", "t.yaml");
  CHECK(s.claims.judge == ClaimJudge::kObserved);
  CHECK(s.claims.where == ClaimWhere::kFused);
  CHECK(s.claims.max_false == 40);
  CHECK(s.reward.false_claim == 2.5);
  CHECK(swarm::core::parse_scenario(swarm::core::to_yaml(s), "back.yaml").claims.max_false == 40);
  const Scenario defaults;
  CHECK(defaults.claims.judge == ClaimJudge::kNow);
  CHECK(defaults.claims.where == ClaimWhere::kCovered);
  CHECK(defaults.claims.max_false == -1);
  CHECK_THAT(swarm::core::to_yaml(defaults), Catch::Contains("max_false_claims: none") &&
                                                  Catch::Contains("judge: now") && Catch::Contains("where: covered"));
  CHECK_THROWS_WITH(swarm::core::parse_scenario("claims: {judge: later}\n", "t.yaml"),
                    Catch::Contains("claims.judge") && Catch::Contains("now or observed"));
  CHECK_THROWS_WITH(swarm::core::parse_scenario("targets: {max_false_claims: -3}\n", "t.yaml"),
                    Catch::Contains("targets.max_false_claims") && Catch::Contains("none"));
}
