// Faulty sensors (sensor.faults) and the ground station's reliability
// discounting (reliability.*, docs/model.md §2, §3), on hand-worked cases.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/scenario.hpp"
#include "evidence/reliability.hpp"
#include "ground_station/ground_station.hpp"
#include "sim/simulator.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using swarm::evidence::Mass;

namespace {

const Mass kHit{0.8, 0.0, 0.2}, kMiss{0.0, 0.9, 0.1};

swarm::core::Scenario with_faults(const std::string& faults) {
  return swarm::core::parse_scenario("", "t.yaml", {"sensor.faults=" + faults});
}

// Every reading of UAV k over `steps` steps of hovering, as 0/1 in draw order.
std::vector<int> readings(const swarm::core::Scenario& s, int uav, int steps, std::uint64_t seed = 4) {
  swarm::sim::Simulator sim(s);
  sim.reset(seed);
  std::vector<int> out;
  for (int t = 0; t < steps; ++t) {
    sim.begin_step(std::vector<int>(static_cast<std::size_t>(s.uav_count), 0));
    for (int k = 0; k < s.uav_count; ++k) {
      const auto& r = sim.sense(k);
      if (k == uav)
        for (const auto& record : r) out.push_back(record.evidence.t > 0 ? 1 : 0);
    }
    sim.finish_step(0.0);
  }
  return out;
}

}  // namespace

TEST_CASE("Faulty sensors: stuck reads only hits, dead only misses, from their step; the others are untouched",
          "[faults][sensor]") {
  const auto nominal = swarm::core::parse_scenario("", "t.yaml");
  const auto honest = readings(nominal, 1, 20);
  const auto stuck = readings(with_faults("1:stuck@6"), 1, 20);
  const auto dead = readings(with_faults("1:dead"), 1, 20);
  REQUIRE(honest.size() == stuck.size());
  const std::size_t before = 5 * 41;  // steps 1 .. 5, a full zone each (hovering far from the edges)
  int honest_hits = 0;
  for (std::size_t i = 0; i < honest.size(); ++i) {
    honest_hits += honest[i];
    if (i < before) CHECK(stuck[i] == honest[i]);  // the fault starts at step 6
    else CHECK(stuck[i] == 1);
    CHECK(dead[i] == 0);
  }
  CHECK(honest_hits > 0);
  // A fault draws as many numbers as an honest sensor: the other UAVs' readings do not move.
  CHECK(readings(with_faults("1:stuck"), 0, 20) == readings(nominal, 0, 20));
  CHECK(readings(with_faults("1:dead"), 2, 20) == readings(nominal, 2, 20));
  // A false-alarm rate of 1 at d = 0 (0.5 at d = 4 with the default falloff):
  // far more hits than honest, not all.
  const auto alarmed = readings(with_faults("1:false_alarm=1"), 1, 20);
  int alarmed_hits = 0;
  for (const int z : alarmed) alarmed_hits += z;
  CHECK(alarmed_hits > 5 * honest_hits);  // 64% of the zone (the mean f(d)) against about 8%
  CHECK(alarmed_hits < static_cast<int>(alarmed.size()));
}

TEST_CASE("The reliability estimator on hand-worked readings", "[faults][reliability]") {
  swarm::core::ReliabilityConfig config;
  config.memory = 0.5;
  config.min_records = 2;
  config.commitment = 0.5;
  config.floor = 0.01;
  swarm::evidence::ReliabilityEstimator estimator(4, config);
  estimator.begin_step();
  for (int k = 0; k < 4; ++k) CHECK(estimator.weight(k) == 1.0);  // start-up: nothing known
  const Mass empty{0.0, 0.9, 0.1}, target{0.7, 0.1, 0.2}, open{0.2, 0.2, 0.6};
  // UAV 0 hits four cells the map holds as empty: κ = 0.9 · 0.8 = 0.72 each.
  for (int i = 0; i < 4; ++i) estimator.observe(0, empty, kHit);
  estimator.observe(0, open, kHit);  // commitment 0.4 < 0.5: not counted
  // UAV 1 misses: three empty cells (κ = 0) and a target's (κ = 0.7 · 0.9 = 0.63).
  for (int i = 0; i < 3; ++i) estimator.observe(1, empty, kMiss);
  estimator.observe(1, target, kMiss);
  // UAV 2: four records, κ = 0.1 · 0.8 = 0.08 once.
  for (int i = 0; i < 3; ++i) estimator.observe(2, empty, kMiss);
  estimator.observe(2, Mass{0.0, 0.1, 0.9}, kHit);  // commitment 0.1: not counted
  estimator.observe(2, Mass{0.45, 0.1, 0.45}, kHit);  // κ = 0.1 · 0.8
  // UAV 3: three records only: 1.5 after forgetting, below min_records.
  for (int i = 0; i < 3; ++i) estimator.observe(3, empty, kHit);
  estimator.begin_step();  // ×0.5: S = 1.44, 0.315, 0.04; W = 2, 2, 2 (and 1.5)
  CHECK_THAT(estimator.conflict(0), WithinAbs(0.72, 1e-15));
  CHECK_THAT(estimator.conflict(1), WithinAbs(0.1575, 1e-15));
  CHECK_THAT(estimator.conflict(2), WithinAbs(0.02, 1e-15));
  CHECK(std::isnan(estimator.conflict(3)));
  CHECK_THAT(estimator.records(3), WithinAbs(1.5, 1e-15));
  // C_ref = median(0.72, 0.1575, 0.02) = 0.1575.
  CHECK_THAT(estimator.weight(0), WithinAbs((0.1575 + 0.01) / (0.72 + 0.01), 1e-15));  // 0.2295
  CHECK(estimator.weight(1) == 1.0);
  CHECK(estimator.weight(2) == 1.0);  // conflicts less than the swarm: trusted, not rewarded
  CHECK(estimator.weight(3) == 1.0);  // still starting up
  // Forgotten: W halves to 1 < min_records, and everyone is trusted again.
  estimator.begin_step();
  for (int k = 0; k < 4; ++k) CHECK(estimator.weight(k) == 1.0);
  estimator.reset();
  CHECK(estimator.records(0) == 0.0);
}

TEST_CASE("The ground station discounts a UAV's records by its reliability", "[faults][reliability]") {
  auto s = swarm::core::parse_scenario("", "t.yaml",
                                       {"reliability.discount=true", "reliability.min_records=1", "reliability.memory=1"});
  swarm::gs::GroundStation ground(s);
  const int a = 10, b = 20, c = 30;
  ground.begin_step();
  ground.deliver({a, 1, kMiss}, 1, 0);  // onto ignorance: not counted
  ground.deliver({b, 1, kMiss}, 1, 1);
  ground.begin_step();
  ground.deliver({b, 2, kHit}, 2, 0);   // UAV 0 hits a cell held empty: κ = 0.72
  ground.deliver({a, 2, kMiss}, 2, 1);  // UAV 1 agrees with the map: κ = 0
  ground.begin_step();
  // C = (0.72, 0): C_ref = 0.36, w_0 = 0.37 / 0.73, w_1 = 1.
  const double w0 = 0.37 / 0.73;
  REQUIRE_THAT(ground.reliability()[0], WithinAbs(w0, 1e-15));
  REQUIRE(ground.reliability()[1] == 1.0);
  ground.deliver({c, 3, kHit}, 3, 0);
  CHECK_THAT(ground.map().at(c).t, WithinAbs(0.8 * w0, 1e-12));
  CHECK_THAT(ground.map().at(c).u, WithinAbs(1 - 0.8 * w0, 1e-12));
  ground.deliver({c + 1, 3, kHit}, 3, 1);
  CHECK_THAT(ground.map().at(c + 1).t, WithinAbs(0.8, 1e-12));
  // Without the switch nothing is discounted.
  swarm::gs::GroundStation plain(swarm::core::parse_scenario("", "t.yaml"));
  plain.begin_step();
  plain.deliver({c, 1, kHit}, 1, 0);
  CHECK_THAT(plain.map().at(c).t, WithinAbs(0.8, 1e-12));
}

TEST_CASE("Fault and reliability keys: values and what is refused", "[faults][scenario]") {
  const auto s = with_faults("2:false_alarm=0.4@30, 0:stuck");
  REQUIRE(s.faults.size() == 2);
  CHECK(s.faults[0] == swarm::core::SensorFault{0, swarm::core::FaultKind::kStuck, 0.0, 1});
  CHECK(s.faults[1] == swarm::core::SensorFault{2, swarm::core::FaultKind::kFalseAlarm, 0.4, 30});
  const std::string yaml = swarm::core::to_yaml(s);
  CHECK_THAT(yaml, Contains("faults: \"0:stuck, 2:false_alarm=0.4@30\""));
  CHECK(swarm::core::parse_scenario(yaml, "resolved.yaml").faults == s.faults);
  CHECK(with_faults("none").faults.empty());
  CHECK_THAT(swarm::core::to_yaml(swarm::core::Scenario{}), Contains("faults: none"));
  const auto error_of = [](const std::vector<std::string>& sets) {
    try {
      swarm::core::parse_scenario("", "t.yaml", sets);
    } catch (const swarm::core::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK_THAT(error_of({"sensor.faults=1:broken"}),
             Contains("key 'sensor.faults': fault '1:broken': 'broken' is not a fault kind (false_alarm, dead or stuck)"));
  CHECK_THAT(error_of({"sensor.faults=1:false_alarm"}), Contains("false_alarm needs its rate"));
  CHECK_THAT(error_of({"sensor.faults=1:false_alarm=2"}), Contains("the rate after = is not a number in [0, 1]"));
  CHECK_THAT(error_of({"sensor.faults=1:dead=0.3"}), Contains("dead takes no rate"));
  CHECK_THAT(error_of({"sensor.faults=1:dead@0"}), Contains("the step after @ is not an integer in [1, 100000000]"));
  CHECK_THAT(error_of({"sensor.faults=1:dead, 1:stuck"}), Contains("UAV 1 has two faults"));
  CHECK_THAT(error_of({"sensor.faults=stuck"}), Contains("expected UAV:KIND"));
  CHECK_THAT(error_of({"sensor.faults=5:dead"}), Contains("sensor.faults names UAV 5 but uavs.count = 3"));
  CHECK_THAT(error_of({"reliability.discount=true", "belief.model=bayes", "features=no_aoi"}),
             Contains("reliability.discount discounts Dempster-Shafer evidence, but belief.model is bayes"));
  CHECK_THAT(error_of({"reliability.memory=0"}), Contains("key 'reliability.memory': value 0 is out of range"));
}
