// MARL-DSC's Bayesian map (belief.model: bayes, docs/model.md §8), worked by
// hand: Bayes' rule with p_h and p_f, decay toward the prior, claims at
// p ≥ verify.probability, the binary Shannon gain, and what the learner sees.
#include <catch2/catch.hpp>

#include <cmath>

#include "agents/compact_input.hpp"
#include "core/digest.hpp"
#include "env_fixtures.hpp"
#include "ground_station/ground_station.hpp"
#include "policies/policy.hpp"
#include "policies/rollout.hpp"
#include "sim/env.hpp"

using swarm::gs::BeliefMap;
using swarm::gs::Mass;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

// The evidence of a reading at distance 0 with p_h = 0.9, p_f = 0.1.
constexpr Mass kHit{1.0 - 0.1 / 0.9, 0.0, 0.1 / 0.9};
constexpr Mass kMiss{0.0, 1.0 - 0.1 / 0.9, 0.1 / 0.9};
constexpr double kPrior = 15.0 / 2500.0;  // H / L² of the default scenario

double shannon(double p) { return -p * std::log(p) - (1.0 - p) * std::log(1.0 - p); }

swarm::core::Scenario bayes_scenario() {
  swarm::core::Scenario s = swarm::core::parse_scenario("belief: {model: bayes}\nfeatures: no_aoi\n", "bayes.yaml");
  return s;
}

}  // namespace

TEST_CASE("Bayes' rule: a hit and a miss from the prior, by hand", "[bayes]") {
  double p = kPrior;
  REQUIRE(swarm::gs::bayes_update(p, kHit));
  // p·p_h / (p·p_h + (1 − p)·p_f) = 0.0054 / (0.0054 + 0.0994)
  CHECK_THAT(p, WithinRel(0.0054 / 0.1048, 1e-12));
  p = kPrior;
  REQUIRE(swarm::gs::bayes_update(p, kMiss));
  // p·(1 − p_h) / (p·(1 − p_h) + (1 − p)·(1 − p_f)) = 0.0006 / (0.0006 + 0.8946)
  CHECK_THAT(p, WithinRel(0.0006 / 0.8952, 1e-12));
  // No information leaves p alone; evidence against a certainty is refused.
  p = 0.3;
  REQUIRE(swarm::gs::bayes_update(p, swarm::gs::kIgnorance));
  CHECK(p == 0.3);
  p = 0.0;
  CHECK_FALSE(swarm::gs::bayes_update(p, {1.0, 0.0, 0.0}));
  CHECK(p == 0.0);
}

TEST_CASE("Bayes' rule is Dempster's rule on the Bayesian mass (p, 1 - p, 0)", "[bayes][property]") {
  for (const double start : {0.001, kPrior, 0.2, 0.5, 0.93}) {
    for (const Mass& e : {kHit, kMiss, Mass{0.3, 0.0, 0.7}, Mass{0.0, 0.45, 0.55}}) {
      double p = start;
      REQUIRE(swarm::gs::bayes_update(p, e));
      const auto ds = swarm::gs::combine({start, 1.0 - start, 0.0}, e);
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
  map.set(3, swarm::gs::kCleared);
  CHECK_THAT(map.at(3).t, WithinAbs(0.0, 1e-17));
  // The observation plane is p.
  std::vector<float> plane(4);
  map.write_planes(plane.data());
  CHECK(plane[0] == static_cast<float>(kPrior));
  CHECK(plane[2] == static_cast<float>(map.at(2).t));
}

TEST_CASE("The evidence gain on a Bayesian map is the binary Shannon entropy removed", "[bayes][entropy]") {
  BeliefMap map(1, {true, kPrior});
  swarm::gs::GainLedger ledger;
  REQUIRE(map.fuse(0, kHit, &ledger));
  REQUIRE(map.fuse(0, kHit, &ledger));
  const double p = map.at(0).t;
  CHECK_THAT(ledger.gain(), WithinAbs(shannon(kPrior) - shannon(p), 1e-12));
}

TEST_CASE("A Bayesian cell is claimed once p reaches verify.probability", "[bayes][verify]") {
  auto s = bayes_scenario();
  s.grid_size = 5;
  s.target_count = 1;
  s.mission = 1;
  s.sensor.radius = 0;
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
    REQUIRE(swarm::gs::bayes_update(expected, kHit));
    CHECK_THAT(ground.map().at(cell).t, WithinRel(expected, 1e-12));
    ground.claim(&here, 1, [&](int c) {
      CHECK(c == cell);
      ++claims;
    });
    CHECK(claims == (hit == 3 ? 1 : 0));
  }
  CHECK_THAT(expected, WithinRel(1.0 / (1.0 + 24.0 / 729.0), 1e-12));
  CHECK_THAT(ground.map().at(cell).t, WithinAbs(0.0, 1e-15));  // reset to p = 0
}

TEST_CASE("belief.model bayes: keys, checks and the shipped scenario", "[bayes][scenario]") {
  const auto s = swarm::core::load_scenario_file(SWARM_SOURCE_DIR "/scenarios/marl_dsc.yaml");
  CHECK(s.belief_model == swarm::core::BeliefModel::kBayes);
  CHECK_FALSE(s.features.aoi_weighting);
  CHECK_FALSE(s.features.freshness_obs);
  CHECK(s.features.belief_obs);
  CHECK(s.verify_probability == 0.95);
  CHECK(s.target_prior() == kPrior);
  CHECK_THROWS_WITH(swarm::core::parse_scenario("belief: {model: bayes}\n", "x.yaml"),
                    Contains("fuses buffered readings without freshness weighting, but features.aoi_weighting is on"));
  CHECK_THROWS_WITH(swarm::core::parse_scenario("belief: {model: markov}\n", "x.yaml"),
                    Contains("'markov' is not a belief model; allowed: ds or bayes"));
  CHECK_THROWS_WITH(swarm::core::parse_scenario("verify: {probability: 0}\n", "x.yaml"),
                    Contains("key 'verify.probability': value 0 is out of range; allowed: a number in (0, 1]"));
  CHECK_THROWS_WITH(swarm::policies::make_policy("greedy", s), Contains("which belief.model bayes"));
}

TEST_CASE("MARL-DSC observes p, B and its position", "[bayes][observation]") {
  const auto s = bayes_scenario();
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

TEST_CASE("MARL-DSC episodes are deterministic and claim what they verify", "[bayes][env][determinism]") {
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
  CHECK(swarm::core::to_hex(ra.digest) == "7a584fa893977998");
}
