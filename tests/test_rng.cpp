#include <catch2/catch.hpp>
#include <set>

#include "core/rng.hpp"

using swarm::core::Rng;

TEST_CASE("Streams are reproducible and independent", "[rng][determinism]") {
  Rng a(17), b(17), c(18);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next();
    REQUIRE(x == b.next());
    REQUIRE(x != c.next());
  }
  std::set<std::uint64_t> seeds;
  for (std::uint64_t k = 0; k < 64; ++k) {
    seeds.insert(swarm::core::derive_seed(5, swarm::core::Stream::kSensor, k));
    seeds.insert(swarm::core::derive_seed(5, swarm::core::Stream::kPolicy, k));
  }
  REQUIRE(seeds.size() == 128);
}

TEST_CASE("below(n) is in range and unbiased", "[rng]") {
  Rng rng(3);
  int counts[7] = {};
  for (int i = 0; i < 70000; ++i) {
    const auto v = rng.below(7);
    REQUIRE(v < 7);
    ++counts[v];
  }
  for (int c : counts) REQUIRE(std::abs(c - 10000) < 500);
  REQUIRE(rng.below(1) == 0);
}

TEST_CASE("Integer Bernoulli thresholds draw exactly as bernoulli(p)", "[rng]") {
  for (double p : {0.0, 1e-17, 0.05, 0.1, 0.45, 0.5, 0.7875, 0.9, 1.0 - 1e-16, 1.0}) {
    Rng a(11), b(11);
    const auto threshold = Rng::bernoulli_threshold(p);
    for (int i = 0; i < 20000; ++i) REQUIRE(a.bernoulli(p) == b.bernoulli_below(threshold));
  }
  REQUIRE(Rng::bernoulli_threshold(0.5) == (std::uint64_t{1} << 52));
  REQUIRE(Rng::bernoulli_threshold(1.0) == (std::uint64_t{1} << 53));
}
