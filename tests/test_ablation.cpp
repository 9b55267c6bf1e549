// Each ablation feature (docs/model.md §7) changes only what the learner sees, what
// it is rewarded for, or how stale evidence is weighted; the dynamics stay.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/rng.hpp"
#include "sim/env.hpp"

using Catch::Matchers::WithinAbs;

namespace {

struct Trace {
  std::vector<swarm::sim::StepResult> steps;
  std::vector<int> positions;
  std::vector<std::vector<float>> observations;  // UAV 0, every step
  std::uint64_t map_digest = 0;
  swarm::sim::EpisodeMetrics metrics;
  swarm::agents::ObservationLayout layout;
};

// An episode under actions drawn from a fixed stream, whatever the observation.
Trace run(const swarm::core::Features& features, std::uint64_t seed) {
  swarm::core::Scenario s;
  s.zone_count = 6;
  s.zone_radius = 6;  // plenty of blocked steps and syncs
  s.features = features;
  swarm::sim::Env env(s);
  env.reset(seed);
  swarm::core::Rng actions_rng(seed + 1000);
  Trace trace;
  trace.layout = env.observation_layout();
  std::vector<int> actions(3);
  while (!env.done()) {
    for (auto& a : actions) a = static_cast<int>(actions_rng.below(5));
    trace.steps.push_back(env.step(actions));
    for (int k = 0; k < 3; ++k) trace.positions.push_back(env.world().grid.flat(env.position(k)));
    const auto obs = env.observation(0);
    trace.observations.emplace_back(obs.data, obs.data + env.observation_layout().floats());
  }
  trace.map_digest = env.belief().digest();
  trace.metrics = env.metrics();
  return trace;
}

void require_same_dynamics(const Trace& a, const Trace& b) {
  REQUIRE(a.positions == b.positions);
  REQUIRE(a.map_digest == b.map_digest);
  REQUIRE(a.metrics.verified == b.metrics.verified);
  REQUIRE(a.metrics.false_claims == b.metrics.false_claims);
  REQUIRE(a.metrics.records_synced == b.metrics.records_synced);
  for (std::size_t t = 0; t < a.steps.size(); ++t) {
    REQUIRE(a.steps[t].evidence_gain == b.steps[t].evidence_gain);
    REQUIRE(a.steps[t].staleness == b.steps[t].staleness);
  }
}

// The planes of `channel` in a full observation and `other_channel` in another.
bool same_plane(const Trace& a, int channel, const Trace& b, int other_channel) {
  const std::size_t plane = a.layout.plane();
  for (std::size_t t = 0; t < a.observations.size(); ++t)
    for (std::size_t i = 0; i < plane; ++i)
      if (a.observations[t][channel * plane + i] != b.observations[t][other_channel * plane + i]) return false;
  return true;
}

const swarm::core::Features kFull{};

}  // namespace

TEST_CASE("aoi_weighting changes only how buffered evidence is weighted", "[ablation]") {
  auto off = kFull;
  off.aoi_weighting = false;
  const Trace a = run(kFull, 4), b = run(off, 4);
  REQUIRE(a.metrics.records_synced > 0);
  REQUIRE(a.positions == b.positions);
  REQUIRE(a.metrics.records_synced == b.metrics.records_synced);
  REQUIRE(a.map_digest != b.map_digest);  // stale evidence now counts in full
  REQUIRE(a.layout.channels == b.layout.channels);
  for (std::size_t t = 0; t < a.steps.size(); ++t) REQUIRE(a.steps[t].staleness == b.steps[t].staleness);
}

TEST_CASE("freshness_obs removes only the freshness channel", "[ablation]") {
  auto off = kFull;
  off.freshness_obs = false;
  const Trace a = run(kFull, 5), b = run(off, 5);
  require_same_dynamics(a, b);
  for (std::size_t t = 0; t < a.steps.size(); ++t) REQUIRE(a.steps[t].reward == b.steps[t].reward);
  REQUIRE(b.layout.channels == a.layout.channels - 1);
  REQUIRE(b.layout.freshness == -1);
  for (int c = 0; c < b.layout.channels; ++c) REQUIRE(same_plane(a, c, b, c));
}

TEST_CASE("freshness_penalty removes only the w_f term of the reward", "[ablation]") {
  auto off = kFull;
  off.freshness_penalty = false;
  const Trace a = run(kFull, 6), b = run(off, 6);
  require_same_dynamics(a, b);
  REQUIRE(a.layout.channels == b.layout.channels);
  double total_staleness = 0;
  for (std::size_t t = 0; t < a.steps.size(); ++t) {
    REQUIRE_THAT(b.steps[t].reward - a.steps[t].reward, WithinAbs(1.0 * a.steps[t].staleness, 1e-9));
    total_staleness += a.steps[t].staleness;
  }
  REQUIRE(total_staleness > 0);
}

TEST_CASE("belief_obs removes only the three belief channels", "[ablation]") {
  auto off = kFull;
  off.belief_obs = false;
  const Trace a = run(kFull, 7), b = run(off, 7);
  require_same_dynamics(a, b);
  for (std::size_t t = 0; t < a.steps.size(); ++t) REQUIRE(a.steps[t].reward == b.steps[t].reward);
  REQUIRE(b.layout.channels == 3);
  REQUIRE(b.layout.belief == -1);
  REQUIRE(same_plane(a, a.layout.blockage, b, b.layout.blockage));
  REQUIRE(same_plane(a, a.layout.position, b, b.layout.position));
  REQUIRE(same_plane(a, a.layout.freshness, b, b.layout.freshness));
}

TEST_CASE("evidence_reward removes only the w_g term of the reward", "[ablation]") {
  auto off = kFull;
  off.evidence_reward = false;
  const Trace a = run(kFull, 8), b = run(off, 8);
  require_same_dynamics(a, b);
  for (std::size_t t = 0; t < a.steps.size(); ++t)
    REQUIRE_THAT(a.steps[t].reward - b.steps[t].reward, WithinAbs(0.25 * a.steps[t].evidence_gain, 1e-9));
  for (int c = 0; c < a.layout.channels; ++c) REQUIRE(same_plane(a, c, b, c));
}

TEST_CASE("The paper's ablation columns", "[ablation][scenario]") {
  using swarm::core::features_preset;
  const auto no_aoi = features_preset("no_aoi");
  CHECK_FALSE(no_aoi.aoi_weighting);
  CHECK_FALSE(no_aoi.freshness_obs);
  CHECK_FALSE(no_aoi.freshness_penalty);
  CHECK(no_aoi.belief_obs);
  CHECK(no_aoi.evidence_reward);
  const auto no_belief = features_preset("no_belief");
  CHECK(no_belief.aoi_weighting);
  CHECK_FALSE(no_belief.belief_obs);
  CHECK_FALSE(no_belief.evidence_reward);
  const auto vanilla = features_preset("vanilla");
  CHECK(vanilla == swarm::core::Features{false, false, false, false, false});
}
