#pragma once
// Deterministic random streams. Every entity (the world, each UAV's sensor, each
// policy) draws from its own stream derived from the episode seed, so adding a
// draw in one place never shifts the numbers another entity sees.
#include <cstdint>

namespace swarm::core {

__extension__ using Uint128 = unsigned __int128;  // GCC/Clang; silences -Wpedantic

// SplitMix64 finaliser: a bijective 64-bit mixer, used to derive stream seeds.
constexpr std::uint64_t mix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Stream families. The value only has to differ between families.
enum class Stream : std::uint64_t {
  kWorld = 0x574F524C44ULL,   // zones, targets, starts
  kSensor = 0x53454E53ULL,    // one per UAV
  kPolicy = 0x504F4C4943ULL,  // one per UAV
  kTargets = 0x54415247ULL,   // target motion, one per episode
  kChannel = 0x4C494E4BULL,   // one per UAV's link
};

constexpr std::uint64_t derive_seed(std::uint64_t seed, Stream family,
                                    std::uint64_t index = 0) noexcept {
  return mix64(mix64(seed ^ static_cast<std::uint64_t>(family)) + index);
}

// xoshiro256** (Blackman & Vigna): fast, 256-bit state, passes BigCrush.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) noexcept { reseed(seed); }

  void reseed(std::uint64_t seed) noexcept {
    std::uint64_t x = seed;
    for (auto& word : state_) {
      x += 0x9E3779B97F4A7C15ULL;
      word = mix64(x);
    }
  }

  std::uint64_t next() noexcept {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  // Uniform on [0, 1) with 53 random bits.
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  bool bernoulli(double p) noexcept { return uniform() < p; }

  // The same draw as bernoulli(p) against a threshold from bernoulli_threshold(p):
  // u·2^-53 < p exactly when the 53-bit integer u is below ceil(p·2^53).
  static std::uint64_t bernoulli_threshold(double p) noexcept {
    if (!(p > 0.0)) return 0;
    if (p >= 1.0) return std::uint64_t{1} << 53;
    const double scaled = p * 0x1.0p53;  // exact: a power-of-two scaling
    const auto floor = static_cast<std::uint64_t>(scaled);
    return static_cast<double>(floor) == scaled ? floor : floor + 1;
  }
  bool bernoulli_below(std::uint64_t threshold) noexcept { return (next() >> 11) < threshold; }

  // Uniform integer in [0, n), n > 0, without modulo bias (Lemire's method).
  std::uint64_t below(std::uint64_t n) noexcept {
    Uint128 product = static_cast<Uint128>(next()) * n;
    auto low = static_cast<std::uint64_t>(product);
    if (low < n) {
      const std::uint64_t threshold = (0 - n) % n;
      while (low < threshold) {
        product = static_cast<Uint128>(next()) * n;
        low = static_cast<std::uint64_t>(product);
      }
    }
    return static_cast<std::uint64_t>(product >> 64);
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept {
    return (x << k) | (x >> (64 - k));
  }
  std::uint64_t state_[4]{};
};

}  // namespace swarm::core
