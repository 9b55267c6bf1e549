// The ground station's journal (ground_station/journal.hpp): what a restarted
// ground station recovers, and how it treats a cut-off or corrupt tail.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "ground_station/journal.hpp"

using swarm::gs::Journal;
using swarm::gs::JournalTick;

namespace {

JournalTick tick(int episode, int t) {
  JournalTick k;
  k.episode = episode;
  k.t = t;
  k.linked_uavs = {0, 2};
  k.linked_cells = {17, 2499};
  k.uplinks = {{0, t, {{17, t, {0.5, 0.25, 0.25}, 5}, {18, t, {0.1, 0.2, 0.7}, 6}}}, {2, t, {}}};
  k.uplinks[1].given_up = {3, 4, 9, 9};
  return k;
}

bool same(const JournalTick& a, const JournalTick& b) {
  if (a.episode != b.episode || a.t != b.t || a.linked_uavs != b.linked_uavs || a.linked_cells != b.linked_cells ||
      a.uplinks.size() != b.uplinks.size())
    return false;
  for (std::size_t i = 0; i < a.uplinks.size(); ++i) {
    const auto &x = a.uplinks[i], &y = b.uplinks[i];
    if (x.uav != y.uav || x.t != y.t || x.records.size() != y.records.size() || x.given_up != y.given_up) return false;
    for (std::size_t j = 0; j < x.records.size(); ++j) {
      const auto &r = x.records[j], &s = y.records[j];
      if (r.seq != s.seq || r.cell != s.cell || r.t_obs != s.t_obs || r.evidence.t != s.evidence.t ||
          r.evidence.n != s.evidence.n || r.evidence.u != s.evidence.u)
        return false;
    }
  }
  return true;
}

std::string fresh_path(const char* name) {
  const auto dir = std::filesystem::temp_directory_path() / "swarm_journal_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::filesystem::remove(path);
  return path.string();
}

}  // namespace

TEST_CASE("CRC-32 of the standard check string", "[journal]") {
  CHECK(swarm::gs::crc32("123456789") == 0xCBF43926u);
  CHECK(swarm::gs::crc32("") == 0u);
}

TEST_CASE("a tick encodes and decodes exactly; a cut one does not decode", "[journal]") {
  const JournalTick original = tick(3, 41);
  const std::string bytes = swarm::gs::encode(original);
  JournalTick back;
  REQUIRE(swarm::gs::decode(bytes, back));
  CHECK(same(back, original));
  CHECK_FALSE(swarm::gs::decode(bytes.substr(0, bytes.size() - 1), back));
  CHECK_FALSE(swarm::gs::decode(bytes + "x", back));
}

TEST_CASE("a journal recovers the last episode's ticks; an episode start empties it", "[journal]") {
  const std::string path = fresh_path("episodes.journal");
  {
    Journal j(path);
    CHECK(j.recovered().episode == -1);
    j.start_episode(0);
    j.append(tick(0, 1));
    j.append(tick(0, 2));
    j.episode_over(0);
    j.start_episode(1);
    j.append(tick(1, 1));
  }
  Journal again(path);
  const auto& r = again.recovered();
  CHECK(r.episode == 1);
  CHECK_FALSE(r.episode_over);
  REQUIRE(r.ticks.size() == 1);
  CHECK(same(r.ticks[0], tick(1, 1)));
  CHECK(r.note.empty());
  again.episode_over(1);
  CHECK(Journal(path).recovered().episode_over);
}

TEST_CASE("a cut-off or corrupt tail is dropped and said, and appending goes on after the good part", "[journal]") {
  const std::string path = fresh_path("tail.journal");
  {
    Journal j(path);
    j.start_episode(4);
    j.append(tick(4, 1));
    j.append(tick(4, 2));
  }
  const auto whole = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, whole - 3);  // the last entry cut off, as by a crash mid-write
  {
    Journal j(path);
    REQUIRE(j.recovered().ticks.size() == 1);
    CHECK(j.recovered().note.find("entry 4 at byte") == 0);  // after the format, the start and a tick
    CHECK(j.recovered().note.find("cut off") != std::string::npos);
    CHECK(j.recovered().note.find("recovering from the 3 entries before it") != std::string::npos);
    j.append(tick(4, 2));  // written again, after the good part
  }
  CHECK(Journal(path).recovered().ticks.size() == 2);
  CHECK(Journal(path).recovered().note.empty());
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(whole) - 5);  // a byte of the last entry's payload
    f.put('\x7f');
  }
  Journal corrupt(path);
  CHECK(corrupt.recovered().ticks.size() == 1);
  CHECK(corrupt.recovered().note.find("fails its CRC") != std::string::npos);
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
}

TEST_CASE("a journal of another format is refused whole, naming its format", "[journal]") {
  const std::string path = fresh_path("old.journal");
  const auto write_entries = [&](const std::vector<std::string>& payloads) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    for (const auto& p : payloads) {
      const std::uint32_t length = static_cast<std::uint32_t>(p.size()), crc = swarm::gs::crc32(p);
      out.write(reinterpret_cast<const char*>(&length), 4);
      out.write(reinterpret_cast<const char*>(&crc), 4);
      out << p;
    }
  };
  const std::string start_of_episode_2("S\x02\0\0\0", 5);  // how a build before formats began a journal
  write_entries({start_of_episode_2});
  try {
    Journal j(path);
    FAIL("an unversioned journal was read");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find("journal format 1 (by a build before journal formats were numbered); this build "
                                     "reads format 2") != std::string::npos);
  }
  write_entries({std::string("V\x07\0\0\0", 5), start_of_episode_2});
  CHECK_THROWS_WITH(Journal(path), Catch::Contains("journal format 7; this build reads format 2"));
  CHECK(std::filesystem::file_size(path) == 2 * 8 + 10);  // refused, not truncated
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
}
