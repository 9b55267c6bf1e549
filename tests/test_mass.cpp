#include <catch2/catch.hpp>
#include <cmath>

#include "core/rng.hpp"
#include "evidence/entropy.hpp"
#include "evidence/mass.hpp"

using swarm::evidence::Mass;
using Catch::Matchers::WithinAbs;

namespace {

Mass random_mass(swarm::core::Rng& rng) {
  // Uniform on the simplex: sorted uniforms as cut points.
  double a = rng.uniform(), b = rng.uniform();
  if (a > b) std::swap(a, b);
  return {a, b - a, 1.0 - b};
}

void require_mass(const Mass& m, double t, double n, double u, double tolerance = 1e-12) {
  REQUIRE_THAT(m.t, WithinAbs(t, tolerance));
  REQUIRE_THAT(m.n, WithinAbs(n, tolerance));
  REQUIRE_THAT(m.u, WithinAbs(u, tolerance));
}

}  // namespace

TEST_CASE("Dempster's rule matches a hand-computed combination", "[fusion]") {
  // k = 0.5·0.1 + 0.2·0.6 = 0.17, so every focal product is divided by 0.83.
  const auto r = swarm::evidence::combine({0.5, 0.2, 0.3}, {0.6, 0.1, 0.3});
  REQUIRE_FALSE(r.total_conflict);
  require_mass(r.mass, 0.63 / 0.83, 0.11 / 0.83, 0.09 / 0.83);
}

TEST_CASE("Dempster's rule: ignorance is neutral and certainty absorbs", "[fusion]") {
  const Mass e{0.3, 0.25, 0.45};
  require_mass(swarm::evidence::combine(swarm::evidence::kIgnorance, e).mass, 0.3, 0.25, 0.45);
  require_mass(swarm::evidence::combine(e, swarm::evidence::kIgnorance).mass, 0.3, 0.25, 0.45);
  require_mass(swarm::evidence::combine({1, 0, 0}, e).mass, 1, 0, 0);
}

TEST_CASE("Dempster's rule is commutative and associative and keeps masses valid", "[fusion][property]") {
  swarm::core::Rng rng(2024);
  for (int i = 0; i < 2000; ++i) {
    const Mass a = random_mass(rng), b = random_mass(rng), c = random_mass(rng);
    const auto ab = swarm::evidence::combine(a, b), ba = swarm::evidence::combine(b, a);
    if (ab.total_conflict) continue;
    require_mass(ab.mass, ba.mass.t, ba.mass.n, ba.mass.u);
    const auto ab_c = swarm::evidence::combine(ab.mass, c);
    const auto bc = swarm::evidence::combine(b, c);
    if (ab_c.total_conflict || bc.total_conflict) continue;
    const auto a_bc = swarm::evidence::combine(a, bc.mass);
    require_mass(ab_c.mass, a_bc.mass.t, a_bc.mass.n, a_bc.mass.u);
    for (const Mass& m : {ab.mass, ab_c.mass}) {
      REQUIRE(m.t >= 0);
      REQUIRE(m.n >= 0);
      REQUIRE(m.u >= 0);
      REQUIRE_THAT(m.t + m.n + m.u, WithinAbs(1.0, 1e-12));
    }
  }
}

TEST_CASE("Total conflict leaves the mass unchanged and is reported", "[fusion]") {
  const auto r = swarm::evidence::combine({1, 0, 0}, {0, 1, 0});
  REQUIRE(r.total_conflict);
  require_mass(r.mass, 1, 0, 0);
  // Just above the threshold the rule still combines: k = 1 − 1e-9.
  const auto near = swarm::evidence::combine({1, 0, 0}, {0, 1 - 1e-9, 1e-9});
  REQUIRE_FALSE(near.total_conflict);
  require_mass(near.mass, 1, 0, 0, 1e-6);
}

TEST_CASE("Discounting moves committed mass to the frame", "[fusion]") {
  require_mass(swarm::evidence::discount({0.6, 0.3, 0.1}, 0.5), 0.3, 0.15, 0.55);
  require_mass(swarm::evidence::discount({0.6, 0.3, 0.1}, 1.0), 0.6, 0.3, 0.1);
  require_mass(swarm::evidence::discount({0.6, 0.3, 0.1}, 0.0), 0, 0, 1);
}

TEST_CASE("Freshness weight is exp(-eta * age)", "[fusion][aoi]") {
  REQUIRE(swarm::evidence::freshness_weight(0.05, 0) == 1.0);
  REQUIRE_THAT(swarm::evidence::freshness_weight(0.05, 10), WithinAbs(std::exp(-0.5), 1e-15));
  REQUIRE_THAT(swarm::evidence::freshness_weight(0.05, 20), WithinAbs(0.36787944117144233, 1e-15));
}

TEST_CASE("Deng entropy: known values and bounds", "[entropy]") {
  using swarm::evidence::deng_entropy;
  REQUIRE_THAT(deng_entropy({0, 0, 1}), WithinAbs(std::log(3.0), 1e-15));
  REQUIRE(deng_entropy({1, 0, 0}) == 0.0);
  REQUIRE(deng_entropy({0, 1, 0}) == 0.0);
  REQUIRE_THAT(deng_entropy({0.5, 0.5, 0}), WithinAbs(std::log(2.0), 1e-15));
  // −0.2 ln 0.2 − 0.3 ln 0.3 − 0.5 ln(0.5/3)
  REQUIRE_THAT(deng_entropy({0.2, 0.3, 0.5}), WithinAbs(0.32188758248682 + 0.36119184129778 + 0.89587973461402, 1e-12));
  // Deng entropy is a relative entropy against weights (1, 1, 3): its maximum
  // is ln 5 at (1/5, 1/5, 3/5), above ignorance's ln 3 (docs/model.md says ln 3 is
  // the maximum; docs/model-notes.md records the correction).
  REQUIRE_THAT(deng_entropy({0.2, 0.2, 0.6}), WithinAbs(std::log(5.0), 1e-15));
  swarm::core::Rng rng(5);
  for (int i = 0; i < 5000; ++i) {
    const double e = deng_entropy(random_mass(rng));
    REQUIRE(e >= 0.0);
    REQUIRE(e <= std::log(5.0) + 1e-15);
  }
}

TEST_CASE("The vectorised logarithm agrees with std::log", "[entropy]") {
  double worst = 0;
  for (double x = 1e-300; x < 1e300; x *= 1.0137) {
    const double exact = std::log(x);
    if (exact != 0) worst = std::max(worst, std::fabs(swarm::evidence::log_positive(x) - exact) / std::fabs(exact));
  }
  for (double x = 0.25; x < 4; x += 1e-4) {
    worst = std::max(worst, std::fabs(swarm::evidence::log_positive(x) - std::log(x)));
  }
  REQUIRE(worst < 4e-16);
  const double values[] = {0.0, 1.0, 0.5, 1e-310, 0.25, 0.125, 0.9, 0.1, 0.3, 0.7, 0.2};
  double expected = 0;
  for (double v : values) expected += v > 0 ? v * std::log(v) : 0.0;
  REQUIRE_THAT(swarm::evidence::sum_xlogx(values, 11), WithinAbs(expected, 1e-15));
  REQUIRE(swarm::evidence::sum_xlogx(values, 0) == 0.0);
}

TEST_CASE("The gain ledger sums E(before) - E(after) over its fusions", "[entropy]") {
  swarm::core::Rng rng(11);
  swarm::evidence::GainLedger ledger(7);  // small capacity: exercises flushing
  double expected = 0;
  for (int i = 0; i < 100; ++i) {
    const Mass before = random_mass(rng), after = random_mass(rng);
    ledger.record(before, after);
    expected += swarm::evidence::deng_entropy(before) - swarm::evidence::deng_entropy(after);
  }
  REQUIRE_THAT(ledger.gain(), WithinAbs(expected, 1e-12));
  ledger.clear();
  REQUIRE(ledger.gain() == 0.0);
}

TEST_CASE("Mass validation rejects what a message must not carry", "[fusion]") {
  using swarm::evidence::is_valid_mass;
  REQUIRE(is_valid_mass({0.2, 0.3, 0.5}));
  REQUIRE_FALSE(is_valid_mass({std::nan(""), 0, 1}));
  REQUIRE_FALSE(is_valid_mass({-0.1, 0.6, 0.5}));
  REQUIRE_FALSE(is_valid_mass({0.2, 0.3, 0.6}));
  REQUIRE_FALSE(is_valid_mass({INFINITY, 0, 0}));
}
