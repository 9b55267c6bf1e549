// libFuzzer harness: the ground station's journal (ground_station/journal.hpp)
// on any bytes: a tick payload decoded, and a whole journal file recovered.
// A bad journal must be cut at its last good entry and said, or refused whole
// when its first entry says another format (or is of another kind: a build
// before formats were numbered), never crash or allocate without bound.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>

#include "ground_station/journal.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  swarm::gs::JournalTick tick;
  if (swarm::gs::decode(bytes, tick) && swarm::gs::encode(tick) != bytes) __builtin_trap();  // must round-trip
  static const std::string path = "/tmp/swarm_fuzz_journal." + std::to_string(getpid());
  { std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes; }
  try {
    swarm::gs::Journal journal(path);
    for (const auto& t : journal.recovered().ticks)
      if (t.episode != journal.recovered().episode) __builtin_trap();
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).find("written in journal format") == std::string::npos) __builtin_trap();
  }
  return 0;
}
