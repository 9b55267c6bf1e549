#include <catch2/catch.hpp>

#include "core/rng.hpp"
#include "evidence/belief_map.hpp"

using swarm::evidence::BeliefMap;
using swarm::evidence::Mass;
using Catch::Matchers::WithinAbs;

TEST_CASE("A new map is all ignorance", "[belief_map]") {
  BeliefMap map(9);
  for (int c = 0; c < 9; ++c) {
    const Mass m = map.at(c);
    REQUIRE(m.t == 0.0);
    REQUIRE(m.n == 0.0);
    REQUIRE(m.u == 1.0);
  }
}

TEST_CASE("Lazy decay equals discounting every cell every step", "[belief_map][property]") {
  BeliefMap map(50);
  std::vector<Mass> eager(50, swarm::evidence::kIgnorance);
  swarm::core::Rng rng(3);
  for (int step = 0; step < 400; ++step) {
    for (int i = 0; i < 10; ++i) {
      const int cell = static_cast<int>(rng.below(50));
      const double t = rng.uniform() * 0.6, n = rng.uniform() * 0.3;
      const Mass e{t, n, 1 - t - n};
      map.fuse(cell, e);
      eager[cell] = swarm::evidence::combine(eager[cell], e).mass;
    }
    if (step % 37 == 0) {
      map.set(7, swarm::evidence::kCleared);
      eager[7] = swarm::evidence::kCleared;
    }
    map.decay(0.995);
    for (auto& m : eager) m = swarm::evidence::discount(m, 0.995);
  }
  for (int c = 0; c < 50; ++c) {
    REQUIRE_THAT(map.at(c).t, WithinAbs(eager[c].t, 1e-12));
    REQUIRE_THAT(map.at(c).n, WithinAbs(eager[c].n, 1e-12));
    REQUIRE_THAT(map.at(c).u, WithinAbs(eager[c].u, 1e-12));
  }
}

TEST_CASE("Very long decay folds the scale without losing the masses", "[belief_map]") {
  BeliefMap map(4);
  map.set(1, {0.5, 0.25, 0.25});
  for (int i = 0; i < 700; ++i) map.decay(0.5);  // 2^-700: past the point where the scale is folded in
  REQUIRE_THAT(map.at(1).t / std::ldexp(0.5, -700), WithinAbs(1.0, 1e-12));
  REQUIRE(map.at(1).u == 1.0);
  map.set(2, {0.7, 0.2, 0.1});
  map.decay(0.5);
  REQUIRE_THAT(map.at(2).t, WithinAbs(0.35, 1e-15));
  REQUIRE_THAT(map.at(2).u, WithinAbs(0.55, 1e-15));
  for (int i = 0; i < 2000; ++i) map.decay(0.5);  // below the smallest double: exactly nothing left
  REQUIRE(map.at(1).t == 0.0);
  map.set(3, {0.7, 0.2, 0.1});
  map.decay(0.0);  // full decay: back to ignorance
  REQUIRE(map.at(3).u == 1.0);
}

TEST_CASE("Planes carry m_T, m_N, m_U as floats", "[belief_map]") {
  BeliefMap map(3);
  map.set(0, {0.5, 0.25, 0.25});
  map.decay(0.8);
  std::vector<float> planes(9);
  map.write_planes(planes.data());
  REQUIRE(planes[0] == Approx(0.4f));
  REQUIRE(planes[3] == Approx(0.2f));
  REQUIRE(planes[6] == Approx(0.4f));
  REQUIRE(planes[1] == 0.0f);
  REQUIRE(planes[7] == 1.0f);
}

TEST_CASE("Total conflict in the map leaves the cell and reports it", "[belief_map][fusion]") {
  BeliefMap map(2);
  swarm::evidence::GainLedger ledger;
  map.set(0, {1, 0, 0});
  REQUIRE_FALSE(map.fuse(0, {0, 1, 0}, &ledger));
  REQUIRE(map.at(0).t == 1.0);
  REQUIRE(ledger.gain() == 0.0);
  REQUIRE(map.fuse(1, {0, 0.5, 0.5}, &ledger));
  REQUIRE_THAT(ledger.gain(), WithinAbs(std::log(3.0) - swarm::evidence::deng_entropy({0, 0.5, 0.5}), 1e-15));
}

TEST_CASE("The map digest sees every bit", "[belief_map][determinism]") {
  BeliefMap a(16), b(16);
  REQUIRE(a.digest() == b.digest());
  b.set(5, {0.0, 1e-300, 1.0});
  REQUIRE(a.digest() != b.digest());
  b.copy_from(a);
  REQUIRE(a.digest() == b.digest());
}
