// libFuzzer harness: the readers of blocked fields (core/field.hpp) on any
// bytes: a map or heightmap file (PGM or a table) for a grid of 1..32 cells a
// side (the first byte), traced as a terrain's shadow when it parses, and the
// inline form zones.field. Every bad input must end in a ScenarioError; a
// crash, another exception or a sanitizer report is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/field.hpp"
#include "core/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int side = 1 + data[0] % 32;
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const auto file = swarm::core::parse_field_file(bytes, side, "fuzz.field", "zones.terrain");
    if (file.values.size() != static_cast<std::size_t>(side * side)) __builtin_trap();
    const auto heights = swarm::core::heights_from_terrain(file, 0.5);
    const auto shadow = swarm::core::terrain_shadow(heights, side, data[0] % 7 - 2.5, side / 2.0, 3, 1);
    if (shadow.size() != heights.size()) __builtin_trap();
    const auto blocked = swarm::core::blocked_from_map(file, side, "fuzz.field");
    if (swarm::core::decode_field(swarm::core::encode_field(blocked, side), side, "fuzz") != blocked) __builtin_trap();
  } catch (const swarm::core::ScenarioError&) {
  }
  try {
    (void)swarm::core::decode_field(bytes, side, "fuzz");
  } catch (const swarm::core::ScenarioError&) {
  }
  return 0;
}
