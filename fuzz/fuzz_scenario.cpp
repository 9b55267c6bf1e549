// libFuzzer harness: the scenario loader (core/scenario.hpp) on any text.
// Every bad input must end in a ScenarioError that names what was wrong;
// anything else (a crash, another exception, a sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const swarm::core::Scenario scenario = swarm::core::parse_scenario(text, "fuzz.yaml");
    (void)swarm::core::to_yaml(scenario);
  } catch (const swarm::core::ScenarioError&) {
  }
  return 0;
}
