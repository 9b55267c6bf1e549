#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/scenario.hpp"

using swarm::core::parse_scenario;
using swarm::core::Scenario;
using swarm::core::ScenarioError;
using Catch::Matchers::Contains;

namespace {

std::string error_of(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    parse_scenario(yaml, "test.yaml", overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("Defaults are docs/model.md's", "[scenario]") {
  const Scenario s = parse_scenario("", "empty.yaml");
  CHECK(s.grid_size == 50);
  CHECK(s.uav_count == 3);
  CHECK(s.target_count == 15);
  CHECK(s.mission == 12);
  CHECK(s.horizon == 300);
  CHECK(s.zone_count == 2);
  CHECK(s.zone_radius == 4);
  CHECK(s.seed == 0);
  CHECK(s.sensor.radius == 4);
  CHECK(s.sensor.p_hit == 0.9);
  CHECK(s.sensor.p_false == 0.1);
  CHECK(s.sensor.falloff == 0.5);
  CHECK(s.belief_decay == 0.995);
  CHECK(s.belief_ageing == swarm::core::BeliefAgeing::kDecay);
  CHECK(s.aoi_rule == swarm::core::FreshnessRule::kExponential);
  CHECK(s.verify_belief == 0.8);
  CHECK(s.verify_undetermined == 0.1);
  CHECK(s.aoi_rate == 0.05);
  CHECK(s.aoi_max == 20);
  CHECK(s.downlink == swarm::core::Downlink::kGated);
  CHECK(s.buffer_limit == 0);
  CHECK(s.reward.verify == 200);
  CHECK(s.reward.evidence == 0.25);
  CHECK(s.reward.freshness == 1.0);
  CHECK(s.reward.step == 1.0);
  CHECK(s.features == swarm::core::features_preset("aoi_ds"));
}

TEST_CASE("The shipped scenarios load", "[scenario]") {
  const std::string dir = SWARM_SOURCE_DIR "/scenarios/";
  const Scenario d = swarm::core::load_scenario_file(dir + "default.yaml");
  CHECK(swarm::core::to_yaml(d) == swarm::core::to_yaml(Scenario{}));
  const Scenario urban = swarm::core::load_scenario_file(dir + "urban.yaml");
  CHECK(urban.zone_count == 6);
  CHECK(urban.zone_radius == 6);
  const Scenario large = swarm::core::load_scenario_file(dir + "large.yaml");
  CHECK(large.grid_size == 128);
  CHECK(large.uav_count == 16);
}

TEST_CASE("Values, presets and overrides are applied", "[scenario]") {
  const Scenario s = parse_scenario(
      "grid: {size: 20}\nsensor:\n  p_hit: 0.8\ncomms: {downlink: ideal, buffer_limit: 7}\nfeatures: no_aoi\n",
      "x.yaml", {"sensor.radius=2", "features.belief_obs=false", "seed=18446744073709551615"});
  CHECK(s.grid_size == 20);
  CHECK(s.sensor.p_hit == 0.8);
  CHECK(s.sensor.radius == 2);
  CHECK(s.downlink == swarm::core::Downlink::kIdeal);
  CHECK(s.buffer_limit == 7);
  CHECK_FALSE(s.features.aoi_weighting);
  CHECK_FALSE(s.features.belief_obs);
  CHECK(s.features.evidence_reward);
  CHECK(s.seed == 18446744073709551615ULL);
  // A preset given with --set replaces switches the file set one by one.
  const Scenario p = parse_scenario("features: {belief_obs: false}\n", "x.yaml", {"features=aoi_ds"});
  CHECK(p.features.belief_obs);
}

TEST_CASE("Resolved YAML reads back to the same scenario", "[scenario]") {
  Scenario s = parse_scenario("grid: {size: 31}\naoi: {rate: 0.125}\nfeatures: vanilla\n", "x.yaml");
  const std::string text = swarm::core::to_yaml(s);
  const Scenario back = parse_scenario(text, "resolved.yaml");
  CHECK(swarm::core::to_yaml(back) == text);
  CHECK(back.features == s.features);
}

TEST_CASE("Defaults print as scenarios/default.yaml writes them", "[scenario]") {
  const std::string text = swarm::core::to_yaml(Scenario{});
  for (const char* line : {"  max: 20\n", "  verify: 200\n", "  tick_hz: 50\n", "  freshness: 1\n", "  decay: 0.995\n",
                           "  rate: 0.05\n", "  p_hit: 0.9\n"})
    CHECK_THAT(text, Catch::Contains(line));
  CHECK_THAT(text, !Catch::Contains("e+"));
}

TEST_CASE("Bad input names the file, the key, the value and what is allowed", "[scenario][errors]") {
  CHECK_THAT(error_of("sensor:\n  p_hit: 1.5\n"),
             Contains("test.yaml:2: key 'sensor.p_hit': value 1.5 is out of range; allowed: a number in [0, 1]"));
  CHECK_THAT(error_of("grid: {size: abc}\n"),
             Contains("key 'grid.size': 'abc' is not an integer; allowed: an integer in [1, 4096]"));
  CHECK_THAT(error_of("grid: {size: 2.5}\n"), Contains("'2.5' is not an integer"));
  CHECK_THAT(error_of("sensor: {p_false: -0.1}\n"), Contains("value -0.1 is out of range"));
  CHECK_THAT(error_of("zones: {radius: -1}\n"), Contains("key 'zones.radius': value -1 is out of range"));
  CHECK_THAT(error_of("sensor: {radius: -2}\n"), Contains("key 'sensor.radius'"));
  CHECK_THAT(error_of("belief: {decay: .nan}\n"), Contains("is not a finite number"));
  CHECK_THAT(error_of("comms: {downlink: satellite}\n"),
             Contains("'satellite' is not a downlink mode; allowed: gated or ideal"));
  CHECK_THAT(error_of("features: {belief_obs: maybe}\n"), Contains("allowed: true or false"));
  CHECK_THAT(error_of("belief: {ageing: fast}\n"),
             Contains("key 'belief.ageing': 'fast' is not a belief ageing; allowed: decay or motion"));
  CHECK_THAT(error_of("aoi: {rule: linear}\n"),
             Contains("key 'aoi.rule': 'linear' is not a freshness rule; allowed: exponential, motion or propagate"));
  CHECK_THAT(error_of("features: full\n"), Contains("allowed: aoi_ds, no_aoi, no_belief, vanilla"));
  CHECK_THAT(error_of("aoi: {max: 0}\n"), Contains("allowed: a number in (0, inf)"));
  CHECK_THAT(error_of("horizon: [1, 2]\n"), Contains("key 'horizon': a list was given"));
  CHECK_THAT(error_of("horizon:\n"), Contains("key 'horizon': no value was given"));
  CHECK_THAT(error_of("sensor: 5\n"), Contains("key 'sensor' must be a map of: sensor.radius"));
  CHECK_THAT(error_of("seed: -1\n"), Contains("key 'seed'"));
}

TEST_CASE("Unknown keys are rejected with a suggestion", "[scenario][errors]") {
  CHECK_THAT(error_of("sensor: {p_hti: 0.5}\n"),
             Contains("test.yaml:1: unknown key 'sensor.p_hti'; did you mean 'sensor.p_hit'?"));
  CHECK_THAT(error_of("gird: {size: 4}\n"), Contains("unknown key 'gird'; did you mean 'grid'?"));
  // A section is compared with sections and top-level keys, not with full keys.
  CHECK_THAT(error_of("sensr: {radius: 3}\n"), Contains("unknown key 'sensr'; did you mean 'sensor'?"));
  CHECK_THAT(error_of("rewards: {step: 2}\n"), Contains("unknown key 'rewards'; did you mean 'reward'?"));
  CHECK_THAT(error_of("sensor: {radus: 3}\n"), Contains("unknown key 'sensor.radus'; did you mean 'sensor.radius'?"));
  CHECK_THAT(error_of("hrz: 30\n"), !Contains("did you mean"));
  CHECK_THAT(error_of("colour: blue\n"), Contains("allowed keys: grid.size"));
  CHECK_THAT(error_of("", {"uavs.cont=4"}), Contains("--set: unknown key 'uavs.cont'; did you mean 'uavs.count'?"));
  CHECK_THAT(error_of("", {"uavs.count"}), Contains("expected key=value"));
  CHECK_THAT(error_of("", {"sensor=3"}), Contains("is a section"));
}

TEST_CASE("Relations between keys are checked", "[scenario][errors]") {
  CHECK_THAT(error_of("grid: {size: 3}\ntargets: {count: 10, mission: 5}\n"),
             Contains("targets.count = 10 is more than the 9 cells of the grid"));
  CHECK_THAT(error_of("targets: {count: 5, mission: 6}\n"),
             Contains("targets.mission = 6 is more than targets.count = 5"));
  CHECK_THAT(error_of("sensor: {p_hit: 0.1, p_false: 0.1}\n"), Contains("is not above its false-alarm rate"));
  CHECK_THAT(error_of("sensor: {p_hit: 0.05, p_false: 0.1}\n"), Contains("allowed: p_hit > p_false"));
  // falloff 1 makes both rates 0 at the edge of the coverage zone.
  CHECK_THAT(error_of("sensor: {falloff: 1}\n"), Contains("at distance 4"));
  CHECK(error_of("sensor: {falloff: 1, radius: 0}\n").empty());
}

TEST_CASE("Files that cannot be read or parsed are reported", "[scenario][errors]") {
  try {
    swarm::core::load_scenario_file("/nonexistent/dir/none.yaml");
    FAIL("no error");
  } catch (const ScenarioError& e) {
    CHECK_THAT(e.what(), Contains("cannot read scenario file '/nonexistent/dir/none.yaml'"));
  }
  CHECK_THAT(error_of("grid: {size: 5\n"), Contains("not valid YAML"));
  // A directory, an empty file and a file of comments are not scenarios.
  const auto dir = std::filesystem::temp_directory_path() / ("swarm_scenario_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto load_error = [](const std::filesystem::path& path) {
    try {
      swarm::core::load_scenario_file(path.string());
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK_THAT(load_error(dir), Contains("is a directory, not a scenario file"));
  std::ofstream(dir / "empty.yaml").flush();
  std::ofstream(dir / "comments.yaml") << "# a scenario to come\n\n   # nothing yet\n";
  CHECK_THAT(load_error(dir / "empty.yaml"), Contains("empty.yaml: the file sets no key (it is empty or only comments)"));
  CHECK_THAT(load_error(dir / "comments.yaml"), Contains("comments.yaml: the file sets no key"));
  std::filesystem::remove_all(dir);
  CHECK_THAT(error_of("- 1\n- 2\n"), Contains("must be a map of keys"));
  CHECK_THAT(error_of("grid: {size: 5}\ngrid: {size: 6}\n"), Contains("given twice"));
}

TEST_CASE("Numbers too large for their key are out of range, not 'not an integer'", "[scenario][errors]") {
  CHECK_THAT(error_of("grid: {size: 99999999999999999999}\n"),
             Contains("key 'grid.size': value 99999999999999999999 is out of range; allowed: an integer in [1, 4096]"));
  CHECK_THAT(error_of("seed: 99999999999999999999999\n"),
             Contains("key 'seed': value 99999999999999999999999 is out of range"));
  CHECK_THAT(error_of("grid: {size: 12x}\n"), Contains("'12x' is not an integer"));
}

TEST_CASE("A scenario that cannot fit in memory is refused before it starts, naming the estimate", "[scenario][errors]") {
  // 4096^2 cells, each held by the ground station (21 bytes) and by 4096 UAVs
  // (40 bytes each): 16,777,216 × 163,861 bytes = 2749.1 GB, more than any
  // machine this runs on.
  CHECK_THAT(error_of("grid: {size: 4096}\nuavs: {count: 4096}\n"),
             Contains("this scenario needs at least 2749.1 GB of memory (grid.size^2 = 16777216 cells") &&
                 Contains("~163861 bytes a cell)") && Contains("allowed: a smaller grid.size or uavs.count"));
  CHECK(error_of("grid: {size: 200}\nuavs: {count: 16}\n").empty());  // 40,000 cells × 661 bytes = 26 MB
}
