#pragma once
// A running 64-bit digest of a trajectory. Values are fed as exact bit patterns,
// so two runs print the same digest only if they are bit-identical.
#include <cstdint>
#include <cstring>
#include <string>

#include "core/rng.hpp"

namespace swarm::core {

class Digest {
 public:
  void add(std::uint64_t word) noexcept { state_ = mix64(state_ ^ word) + 0x2545F4914F6CDD1DULL; }
  void add(std::int64_t word) noexcept { add(static_cast<std::uint64_t>(word)); }
  void add(int word) noexcept { add(static_cast<std::uint64_t>(static_cast<std::int64_t>(word))); }
  void add(double value) noexcept {
    std::uint64_t bits;
    std::memcpy(&bits, &value, sizeof bits);
    add(bits);
  }
  std::uint64_t value() const noexcept { return state_; }
  // Continues a digest whose value() was passed on, e.g. between processes.
  static Digest resume(std::uint64_t value) noexcept {
    Digest digest;
    digest.state_ = value;
    return digest;
  }

 private:
  std::uint64_t state_ = 0x6A09E667F3BCC908ULL;
};

std::string to_hex(std::uint64_t value);

}  // namespace swarm::core
