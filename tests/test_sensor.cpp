#include <catch2/catch.hpp>

#include "sim/sensor.hpp"

using Catch::Matchers::WithinAbs;

TEST_CASE("Coverage is the Manhattan ball in ascending flat order", "[sensor]") {
  swarm::sim::Sensor sensor(swarm::core::SensorConfig{});
  const auto& ball = sensor.coverage();
  REQUIRE(ball.size() == 41);  // 2r² + 2r + 1 for r = 4
  for (std::size_t i = 1; i < ball.size(); ++i) {
    const auto& a = ball[i - 1];
    const auto& b = ball[i];
    REQUIRE((a.dy < b.dy || (a.dy == b.dy && a.dx < b.dx)));
  }
  REQUIRE(swarm::core::manhattan_ball(0).size() == 1);
}

TEST_CASE("Likelihood evidence at several distances (defaults)", "[sensor][evidence]") {
  swarm::sim::Sensor sensor(swarm::core::SensorConfig{});
  // p_h = 0.9 f(d), p_f = 0.1 f(d), f(d) = 1 − 0.5 d / 4.
  // A hit always carries p_f/p_h = 1/9 on the frame.
  for (int d = 0; d <= 4; ++d) {
    const auto& hit = sensor.evidence(d, true);
    REQUIRE_THAT(hit.t, WithinAbs(8.0 / 9.0, 1e-15));
    REQUIRE(hit.n == 0.0);
    REQUIRE_THAT(hit.u, WithinAbs(1.0 / 9.0, 1e-15));
  }
  // A miss carries (1 − p_h)/(1 − p_f): 0.1/0.9, 0.2125/0.9125, 0.325/0.925, 0.55/0.95.
  const double expected_u[] = {0.1 / 0.9, 0.2125 / 0.9125, 0.325 / 0.925, 0.4375 / 0.9375, 0.55 / 0.95};
  for (int d = 0; d <= 4; ++d) {
    const auto& miss = sensor.evidence(d, false);
    REQUIRE(miss.t == 0.0);
    REQUIRE_THAT(miss.u, WithinAbs(expected_u[d], 1e-15));
    REQUIRE_THAT(miss.n, WithinAbs(1.0 - expected_u[d], 1e-15));
  }
}

TEST_CASE("Readings follow the range-dependent rates", "[sensor]") {
  swarm::sim::Sensor sensor(swarm::core::SensorConfig{});
  swarm::core::Rng rng(99);
  const int draws = 200000;
  int hits_near = 0, hits_far = 0, alarms_near = 0;
  for (int i = 0; i < draws; ++i) {
    hits_near += sensor.read(rng, 0, true);
    hits_far += sensor.read(rng, 4, true);
    alarms_near += sensor.read(rng, 0, false);
  }
  // Five standard errors around 0.9, 0.45 and 0.1.
  REQUIRE(std::abs(hits_near / double(draws) - 0.9) < 5 * std::sqrt(0.09 / draws));
  REQUIRE(std::abs(hits_far / double(draws) - 0.45) < 5 * std::sqrt(0.2475 / draws));
  REQUIRE(std::abs(alarms_near / double(draws) - 0.1) < 5 * std::sqrt(0.09 / draws));
}
