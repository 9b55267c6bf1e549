#pragma once
// The ground station's journal (docs/dds.md, "The ground station dies"): an
// append-only file of the tick closes it processed, written before it
// processes each, so that a restarted ground station replays them into
// exactly the map, acknowledgements and counts it had, and answers the tick
// it died in.
//
// The map resets at every episode start, so that is the journal's snapshot:
// the file is emptied there and holds at most one episode's ticks (replayed
// in well under a second). Each entry is [length u32][CRC-32 u32][payload],
// little-endian; the first says the journal's format ('V', u32), and a
// journal of another format (another build's) is refused whole, naming its
// format. A restarted ground station reads entries up to the first
// that is cut off or fails its CRC, truncates the file there and says so.
//
// Durability: entries are written with write(2), not fsync'd. They survive
// the ground station's process dying (SIGKILL, a crash) because the kernel
// holds them; a power loss or kernel crash can lose the last ones.
#include <cstdint>
#include <string>
#include <vector>

#include "protocol/messages.hpp"

namespace swarm::gs {

// A journaled tick close, as the simulator sent it. The uplinks' episode and
// the close's episode_over are not journaled: a journaled tick is one of the
// journal's episode, and never an episode's end (that has its own entry).
using JournalUplink = msg::Uplink;
using JournalTick = msg::TickClose;

std::string encode(const JournalTick& tick);
// False when `payload` is not a whole tick (it is then left unspecified).
bool decode(const std::string& payload, JournalTick& tick);

std::uint32_t crc32(const std::string& bytes);

class Journal {
 public:
  // What the file held: the last episode started, its ticks, whether it was
  // over, and a note when a bad tail was dropped ("" otherwise).
  struct Recovered {
    int episode = -1;
    bool episode_over = false;
    std::vector<JournalTick> ticks;
    std::string note;
  };

  // Opens `path` (creating it), recovers what it holds and truncates a bad
  // tail. Throws std::runtime_error naming the file when it cannot.
  explicit Journal(const std::string& path);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  const Recovered& recovered() const { return recovered_; }
  const std::string& path() const { return path_; }

  void start_episode(int episode);  // empties the file, then notes the start
  void append(const JournalTick& tick);
  void episode_over(int episode);

 private:
  void write_entry(const std::string& payload);

  std::string path_;
  int fd_ = -1;
  Recovered recovered_;
};

}  // namespace swarm::gs
