// Bayesian maps, worked by hand (docs/model.md §8): Bayes' rule with p_h and
// p_f, decay toward the prior, and the binary Shannon gain; the Bayes-verified
// option (belief.model bayes: claims at p ≥ verify.probability); and MARL-DSC
// (belief.observed bayes): a Bayesian map beside the DS ground station, fed
// the same readings unweighted, what its UAVs see, while claims, reward and
// digest stay those of the DS task.
#include <catch2/catch.hpp>

#include <cmath>

#include "agents/compact_input.hpp"
#include "core/digest.hpp"
#include "core/rng.hpp"
#include "env_fixtures.hpp"
#include "ground_station/ground_station.hpp"
#include "policies/policy.hpp"
#include "policies/rollout.hpp"
#include "sim/env.hpp"

using swarm::evidence::BeliefMap;
using swarm::evidence::Mass;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

// The evidence of a reading at distance 0 with p_h = 0.9, p_f = 0.1.
constexpr Mass kHit{1.0 - 0.1 / 0.9, 0.0, 0.1 / 0.9};
constexpr Mass kMiss{0.0, 1.0 - 0.1 / 0.9, 0.1 / 0.9};
constexpr double kPrior = 15.0 / 2500.0;  // H / L² of the default scenario

double shannon(double p) { return -p * std::log(p) - (1.0 - p) * std::log(1.0 - p); }

// The Bayes-verified option: the ground station's own map is Bayesian.
swarm::core::Scenario bayes_scenario() {
  return swarm::core::parse_scenario("belief: {model: bayes}\nfeatures: no_aoi\n", "bayes.yaml");
}

// One UAV's sensor on a 5 × 5 grid with one target, seeing its own cell only.
swarm::core::Scenario one_cell(swarm::core::Scenario s) {
  s.grid_size = 5;
  s.target_count = 1;
  s.mission = 1;
  s.sensor.radius = 0;
  return s;
}

swarm::core::Scenario marl_dsc_scenario() {
  return swarm::core::load_scenario_file(SWARM_SOURCE_DIR "/scenarios/marl_dsc.yaml");
}

}  // namespace

TEST_CASE("Bayes' rule: a hit and a miss from the prior, by hand", "[bayes]") {
  double p = kPrior;
  REQUIRE(swarm::evidence::bayes_update(p, kHit));
  // p·p_h / (p·p_h + (1 − p)·p_f) = 0.0054 / (0.0054 + 0.0994)
  CHECK_THAT(p, WithinRel(0.0054 / 0.1048, 1e-12));
  p = kPrior;
  REQUIRE(swarm::evidence::bayes_update(p, kMiss));
  // p·(1 − p_h) / (p·(1 − p_h) + (1 − p)·(1 − p_f)) = 0.0006 / (0.0006 + 0.8946)
  CHECK_THAT(p, WithinRel(0.0006 / 0.8952, 1e-12));
  // No information leaves p alone; evidence against a certainty is refused.
  p = 0.3;
  REQUIRE(swarm::evidence::bayes_update(p, swarm::evidence::kIgnorance));
  CHECK(p == 0.3);
  p = 0.0;
  CHECK_FALSE(swarm::evidence::bayes_update(p, {1.0, 0.0, 0.0}));
  CHECK(p == 0.0);
}

TEST_CASE("Bayes' rule is Dempster's rule on the Bayesian mass (p, 1 - p, 0)", "[bayes][property]") {
  for (const double start : {0.001, kPrior, 0.2, 0.5, 0.93}) {
    for (const Mass& e : {kHit, kMiss, Mass{0.3, 0.0, 0.7}, Mass{0.0, 0.45, 0.55}}) {
      double p = start;
      REQUIRE(swarm::evidence::bayes_update(p, e));
      const auto ds = swarm::evidence::combine({start, 1.0 - start, 0.0}, e);
      CHECK_THAT(p, WithinAbs(ds.mass.t, 1e-15));
      CHECK_THAT(ds.mass.u, WithinAbs(0.0, 1e-15));
    }
  }
}

TEST_CASE("A Bayesian map starts at the prior and decays toward it", "[bayes][belief_map]") {
  BeliefMap map(4, {true, kPrior});
  REQUIRE(map.planes() == 1);
  const Mass start = map.at(2);
  CHECK(start.t == kPrior);
  CHECK(start.n == 1.0 - kPrior);
  CHECK(start.u == 0.0);
  REQUIRE(map.fuse(2, kHit));
  const double after_hit = 0.0054 / 0.1048;
  CHECK_THAT(map.at(2).t, WithinRel(after_hit, 1e-12));
  // p ← p0 + w·(p − p0), twice at w = 0.995; untouched cells stay at p0.
  map.decay(0.995);
  map.decay(0.995);
  CHECK_THAT(map.at(2).t, WithinRel(kPrior + 0.995 * 0.995 * (after_hit - kPrior), 1e-12));
  CHECK_THAT(map.at(0).t, WithinRel(kPrior, 1e-15));
  // A miss pulls p below the prior; decay brings it back up.
  REQUIRE(map.fuse(1, kMiss));
  const double after_miss = map.at(1).t;
  CHECK(after_miss < kPrior);
  map.decay(0.5);
  CHECK_THAT(map.at(1).t, WithinRel(kPrior + 0.5 * (after_miss - kPrior), 1e-12));
  // The cleared state (0, 1, 0) is p = 0.
  map.set(3, swarm::evidence::kCleared);
  CHECK_THAT(map.at(3).t, WithinAbs(0.0, 1e-17));
  // The observation plane is p.
  std::vector<float> plane(4);
  map.write_planes(plane.data());
  CHECK(plane[0] == static_cast<float>(kPrior));
  CHECK(plane[2] == static_cast<float>(map.at(2).t));
}

TEST_CASE("The evidence gain on a Bayesian map is the binary Shannon entropy removed", "[bayes][entropy]") {
  BeliefMap map(1, {true, kPrior});
  swarm::evidence::GainLedger ledger;
  REQUIRE(map.fuse(0, kHit, &ledger));
  REQUIRE(map.fuse(0, kHit, &ledger));
  const double p = map.at(0).t;
  CHECK_THAT(ledger.gain(), WithinAbs(shannon(kPrior) - shannon(p), 1e-12));
}

TEST_CASE("A Bayesian cell is claimed once p reaches verify.probability", "[bayes][verify]") {
  const auto s = one_cell(bayes_scenario());
  const double prior = 1.0 / 25.0;
  swarm::gs::GroundStation ground(s);
  ground.reset();
  const swarm::core::Cell here{2, 2};
  const int cell = 12;
  int claims = 0;
  // Each hit multiplies the odds by p_h / p_f = 9: from 1/24, three hits give
  // odds 30.4 (p = 0.968 ≥ 0.95); two give 3.375 (p = 0.771).
  double expected = prior;
  for (int hit = 1; hit <= 3; ++hit) {
    ground.begin_step();
    ground.deliver({cell, 0, kHit}, 0);
    REQUIRE(swarm::evidence::bayes_update(expected, kHit));
    CHECK_THAT(ground.map().at(cell).t, WithinRel(expected, 1e-12));
    ground.claim(&here, 1, [&](int c, int) {
      CHECK(c == cell);
      ++claims;
    });
    CHECK(claims == (hit == 3 ? 1 : 0));
  }
  CHECK_THAT(expected, WithinRel(1.0 / (1.0 + 24.0 / 729.0), 1e-12));
  CHECK_THAT(ground.map().at(cell).t, WithinAbs(0.0, 1e-15));  // reset to p = 0
}

TEST_CASE("belief.model bayes: keys and checks", "[bayes][scenario]") {
  const auto s = bayes_scenario();
  CHECK(s.belief_model == swarm::core::BeliefModel::kBayes);
  CHECK(s.observed_belief == swarm::core::ObservedBelief::kGround);
  CHECK(s.observes_probability());
  CHECK(s.verify_probability == 0.95);
  CHECK(s.target_prior() == kPrior);
  CHECK_THROWS_WITH(swarm::core::parse_scenario("belief: {model: bayes}\n", "x.yaml"),
                    Contains("fuses buffered readings without freshness weighting, but features.aoi_weighting is on"));
  CHECK_THROWS_WITH(swarm::core::parse_scenario("belief: {model: markov}\n", "x.yaml"),
                    Contains("'markov' is not a belief model; allowed: ds or bayes"));
  CHECK_THROWS_WITH(swarm::core::parse_scenario("verify: {probability: 0}\n", "x.yaml"),
                    Contains("key 'verify.probability': value 0 is out of range; allowed: a number in (0, 1]"));
  CHECK_THROWS_WITH(swarm::policies::make_policy("greedy", s), Contains("does not have; allowed there: least-visited"));
}

TEST_CASE("MARL-DSC's scenario: the DS task, a Bayesian map observed, no AoI", "[bayes][marl_dsc][scenario]") {
  const auto s = marl_dsc_scenario();
  CHECK(s.belief_model == swarm::core::BeliefModel::kDempsterShafer);
  CHECK(s.observed_belief == swarm::core::ObservedBelief::kBayes);
  CHECK(s.verify_belief == 0.8);  // claims as in every other method
  CHECK(s.verify_undetermined == 0.1);
  CHECK(s.reward.verify == 200);
  CHECK(s.features == swarm::core::features_preset("no_aoi"));
  CHECK_THROWS_WITH(swarm::core::parse_scenario("belief: {observed: both}\n", "x.yaml"),
                    Contains("'both' is not an observed belief; allowed: ground or bayes"));
  CHECK_THROWS_WITH(
      swarm::core::parse_scenario("belief: {model: bayes, observed: bayes}\nfeatures: no_aoi\n", "x.yaml"),
      Contains("belief.model is bayes already"));
  CHECK_THROWS_WITH(swarm::core::parse_scenario("grid: {size: 2}\ntargets: {count: 4, mission: 1}\nbelief: {observed: bayes}\n"
                                                "sensor: {radius: 1}\nzones: {count: 0}\nuavs: {count: 1}\n", "x.yaml"),
                    Contains("needs a target prior below 1"));
}

TEST_CASE("MARL-DSC's ground station: DS claims, a Bayesian map fed unweighted beside it", "[bayes][marl_dsc][verify]") {
  // ψ on, to tell the maps apart.
  const auto s = one_cell(swarm::core::parse_scenario("belief: {observed: bayes}\n", "x.yaml"));
  const double prior = 1.0 / 25.0;
  swarm::gs::GroundStation ground(s);
  ground.reset();
  const swarm::core::Cell here{2, 2};
  const int cell = 12;
  REQUIRE(ground.observed().model().bayes);
  REQUIRE_FALSE(ground.map().model().bayes);
  CHECK(ground.observed().at(cell).t == prior);
  // A hit, fresh: DS (8/9, 0, 1/9); Bayes p/(p + (1 − p)/9) = (1/25)/(1/25 + 24/225) = 3/11.
  ground.begin_step();
  ground.deliver({cell, 3, kHit}, 3);
  CHECK_THAT(ground.map().at(cell).t, WithinRel(8.0 / 9.0, 1e-12));
  CHECK_THAT(ground.map().at(cell).u, WithinRel(1.0 / 9.0, 1e-12));
  CHECK_THAT(ground.observed().at(cell).t, WithinRel(3.0 / 11.0, 1e-12));
  // m_U = 1/9 > τ_U: no claim yet; the gain is the DS map's (Deng entropy removed).
  int claims = 0;
  ground.claim(&here, 1, [&](int, int) { ++claims; });
  CHECK(claims == 0);
  CHECK_THAT(ground.evidence_gain(), WithinAbs(std::log(3.0) - swarm::evidence::deng_entropy({8.0 / 9.0, 0.0, 1.0 / 9.0}), 1e-12));
  // The same hit, buffered 2 steps: ψ = e^-0.1 discounts it for DS, not for Bayes.
  ground.begin_step();
  ground.deliver({cell, 1, kHit}, 3);
  const Mass weighted = swarm::evidence::discount(kHit, std::exp(-0.05 * 2));
  const Mass ds = swarm::evidence::combine({8.0 / 9.0, 0.0, 1.0 / 9.0}, weighted).mass;
  CHECK_THAT(ground.map().at(cell).t, WithinRel(ds.t, 1e-12));
  double p = 3.0 / 11.0;
  REQUIRE(swarm::evidence::bayes_update(p, kHit));  // odds 3/8 · 9 = 27/8: p = 27/35
  CHECK_THAT(p, WithinRel(27.0 / 35.0, 1e-12));
  CHECK_THAT(ground.observed().at(cell).t, WithinRel(27.0 / 35.0, 1e-12));
  // m_T = 0.9868, m_U = 0.0132: the DS map claims, on whatever p says; both maps are cleared.
  ground.claim(&here, 1, [&](int c, int) {
    CHECK(c == cell);
    ++claims;
  });
  CHECK(claims == 1);
  CHECK(ground.map().at(cell).n == 1.0);
  CHECK_THAT(ground.observed().at(cell).t, WithinAbs(0.0, 1e-15));
  // Decay: the DS map toward ignorance, p toward the prior.
  ground.age();
  CHECK_THAT(ground.map().at(cell).n, WithinRel(0.995, 1e-12));
  CHECK_THAT(ground.observed().at(cell).t, WithinRel(0.005 * prior, 1e-9));
  CHECK_THAT(ground.observed().at(0).t, WithinRel(prior, 1e-12));
}

TEST_CASE("MARL-DSC observes p, B and its position", "[bayes][marl_dsc][observation]") {
  for (const auto& s : {bayes_scenario(), marl_dsc_scenario()}) {
    swarm::sim::Env env(s);
    env.reset(4);
    const auto& layout = env.observation_layout();
    REQUIRE(layout.channels == 3);
    REQUIRE(layout.belief_channels == 1);
    const auto obs = env.observation(0);
    for (std::size_t c = 0; c < layout.plane(); ++c) REQUIRE(obs.channel(layout.belief)[c] == static_cast<float>(kPrior));
    CHECK(obs.own_cell() >= 0);
    // The compact input's second belief block is min(p / p0, 1): 1 before any reading.
    const auto compact = swarm::agents::CompactLayout::make(layout, 2, 4);
    REQUIRE(compact.bayes_prior == kPrior);
    std::vector<float> input(compact.floats());
    swarm::agents::write_compact_input(obs, compact, input.data());
    const std::size_t cells = static_cast<std::size_t>(compact.window_cells());
    CHECK(input[cells + 2 * 5 + 2] == 1.0f);  // the window's centre
    CHECK(input[2 * 5 + 2] == static_cast<float>(kPrior));
  }
}

TEST_CASE("MARL-DSC's UAVs see the Bayesian map, on board while blocked", "[bayes][marl_dsc][env]") {
  // Urban's six zones of radius 6, so that a random walk meets them.
  const auto s = swarm::core::load_scenario_file(SWARM_SOURCE_DIR "/scenarios/marl_dsc.yaml",
                                                 {"zones.count=6", "zones.radius=6"});
  swarm::sim::Env env(s);
  env.reset(7);
  std::vector<float> planes(env.observation_layout().plane());
  int blocked_steps = 0;
  swarm::core::Rng moves(1);
  while (!env.done() && env.time() < 300) {
    std::vector<int> actions;
    for (int k = 0; k < env.uav_count(); ++k) actions.push_back(static_cast<int>(moves.below(5)));
    env.step(actions);
    for (int k = 0; k < env.uav_count(); ++k) {
      const auto& held = env.held_belief(k);
      REQUIRE(held.model().bayes);
      if (env.linked(k)) {
        REQUIRE(&held == &env.observed_belief());
      } else {
        ++blocked_steps;
        REQUIRE(&held != &env.observed_belief());
      }
      held.write_planes(planes.data());
      const auto obs = env.observation(k);
      for (std::size_t c = 0; c < planes.size(); c += 97) REQUIRE(obs.channel(0)[c] == planes[c]);
    }
  }
  CHECK(blocked_steps > 0);
  CHECK(&env.observed_belief() != &env.belief());
  CHECK_FALSE(env.belief().model().bayes);
}

TEST_CASE("MARL-DSC plays the DS task: the same readings give the same claims as the default scenario",
          "[bayes][marl_dsc][env][determinism]") {
  // Random play never looks at its observation, so both worlds see the same
  // readings; the ground station's DS map, its claims, the reward and the
  // digest must not notice the Bayesian map beside them.
  auto plain = swarm::core::load_scenario_file(SWARM_SOURCE_DIR "/scenarios/default.yaml", {"features=no_aoi"});
  const auto marl_dsc = marl_dsc_scenario();
  swarm::sim::Env a(plain), b(marl_dsc);
  for (std::uint64_t seed : {2, 3}) {
    auto team_a = swarm::policies::make_team("random", plain);
    auto team_b = swarm::policies::make_team("random", marl_dsc);
    const auto ra = swarm::policies::run_episode(a, team_a, seed);
    const auto rb = swarm::policies::run_episode(b, team_b, seed);
    CHECK(ra.digest == rb.digest);
    CHECK(ra.metrics.verified == rb.metrics.verified);
    CHECK(ra.metrics.false_claims == rb.metrics.false_claims);
    CHECK(ra.metrics.episode_return == rb.metrics.episode_return);
    CHECK(ra.metrics.records_synced == rb.metrics.records_synced);
    CHECK(ra.metrics.verified > 0);
  }
}

TEST_CASE("Bayes-verified episodes are deterministic and claim what they verify", "[bayes][env][determinism]") {
  const auto s = bayes_scenario();
  swarm::sim::Env a(s), b(s);
  auto team_a = swarm::policies::make_team("random", s);
  auto team_b = swarm::policies::make_team("random", s);
  const auto ra = swarm::policies::run_episode(a, team_a, 2);
  const auto rb = swarm::policies::run_episode(b, team_b, 2);
  REQUIRE(ra.digest == rb.digest);
  CHECK(ra.metrics.length == s.horizon);  // random finds 6 of the 12 targets in 300 steps
  CHECK(ra.metrics.verified == 6);
  CHECK(ra.metrics.false_claims == 0);
  CHECK(ra.metrics.records_synced == 2214);  // buffered readings reached the map on exit
  // Recorded from this implementation; a change means the Bayesian model changed.
  CHECK(swarm::core::to_hex(ra.digest) == "b9be7b57bd3fd326");
  // The same episode under the verification weight before issue 24 (250):
  // the digest recorded then, so only the reward changed.
  auto before = s;
  before.reward.verify = 250;
  swarm::sim::Env c(before);
  auto team_c = swarm::policies::make_team("random", before);
  CHECK(swarm::core::to_hex(swarm::policies::run_episode(c, team_c, 2).digest) == "7a584fa893977998");
}
