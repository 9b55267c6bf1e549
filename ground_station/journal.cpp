#include "ground_station/journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace swarm::gs {

namespace {

constexpr char kVersion = 'V', kEpisodeStart = 'S', kTick = 'T', kEpisodeOver = 'O';
// The journal's format, in its first entry. 1: before versions were written
// (no such entry); 2: each uplink carries its given-up seqs.
constexpr std::uint32_t kFormat = 2;
// A bound on one entry: a corrupt length must not make recovery allocate
// gigabytes (a tick of 4096 UAVs' uplinks is far below it).
constexpr std::uint32_t kMaxEntry = 256u << 20;

class Writer {
 public:
  template <class T>
  void put(T value) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out.append(bytes, sizeof(T));
  }
  template <class T>
  void put_all(const std::vector<T>& values) {
    put(static_cast<std::uint32_t>(values.size()));
    for (const T& v : values) put(v);
  }
  std::string out;
};

class Reader {
 public:
  explicit Reader(const std::string& bytes) : in_(bytes) {}
  template <class T>
  bool get(T& value) {
    if (in_.size() - at_ < sizeof(T)) return false;
    std::memcpy(&value, in_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return true;
  }
  // A count of items of at least `item_size` bytes each, checked against
  // what is left so that a bad count cannot allocate.
  bool get_count(std::uint32_t& count, std::size_t item_size) {
    return get(count) && static_cast<std::size_t>(count) * item_size <= in_.size() - at_;
  }
  template <class T>
  bool get_all(std::vector<T>& values) {
    std::uint32_t count = 0;
    if (!get_count(count, sizeof(T))) return false;
    values.resize(count);
    for (T& v : values)
      if (!get(v)) return false;
    return true;
  }
  bool done() const { return at_ == in_.size(); }

 private:
  const std::string& in_;
  std::size_t at_ = 0;
};

std::string marker(char kind, int episode) {
  Writer w;
  w.put(kind);
  w.put(static_cast<std::int32_t>(episode));
  return w.out;
}

// The first entry of a journal must say this build's format: one written by
// another build is refused whole, not read as a tail cut off after its first
// entry (a tick of another layout fails to decode).
void check_format(const std::string& path, const std::string& first_payload) {
  std::uint32_t format = 1;  // an entry of any other kind first: written before versions were
  if (first_payload.size() == 5 && first_payload[0] == kVersion) std::memcpy(&format, first_payload.data() + 1, 4);
  if (format != kFormat)
    throw std::runtime_error("journal " + path + " was written in journal format " + std::to_string(format) +
                             (format == 1 ? " (by a build before journal formats were numbered)" : "") +
                             "; this build reads format " + std::to_string(kFormat) +
                             ": remove the file or name another --journal (a journal holds one episode, so "
                             "nothing of a finished run is lost)");
}

}  // namespace

std::uint32_t crc32(const std::string& bytes) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const char ch : bytes) crc = table[(crc ^ static_cast<std::uint8_t>(ch)) & 0xFFu] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

std::string encode(const JournalTick& tick) {
  Writer w;
  w.put(kTick);
  w.put(tick.episode);
  w.put(tick.t);
  w.put_all(tick.linked_uavs);
  w.put_all(tick.linked_cells);
  w.put(tick.snapshot_since);
  w.put(static_cast<std::uint32_t>(tick.uplinks.size()));
  for (const auto& u : tick.uplinks) {
    w.put(u.uav);
    w.put(u.t);
    w.put(static_cast<std::uint32_t>(u.records.size()));
    for (const auto& r : u.records) {
      w.put(r.seq);
      w.put(r.cell);
      w.put(r.t_obs);
      w.put(r.evidence.t);
      w.put(r.evidence.n);
      w.put(r.evidence.u);
    }
    w.put_all(u.given_up);
  }
  return w.out;
}

bool decode(const std::string& payload, JournalTick& tick) {
  Reader r(payload);
  char kind = 0;
  tick.episode_over = false;
  if (!r.get(kind) || kind != kTick || !r.get(tick.episode) || !r.get(tick.t) || !r.get_all(tick.linked_uavs) ||
      !r.get_all(tick.linked_cells) || !r.get(tick.snapshot_since))
    return false;
  std::uint32_t uplinks = 0;
  if (!r.get_count(uplinks, 12)) return false;
  tick.uplinks.assign(uplinks, {});
  for (auto& u : tick.uplinks) {
    std::uint32_t records = 0;
    if (!r.get(u.uav) || !r.get(u.t) || !r.get_count(records, 40)) return false;
    u.episode = tick.episode;
    u.records.assign(records, {});
    for (auto& rec : u.records)
      if (!r.get(rec.seq) || !r.get(rec.cell) || !r.get(rec.t_obs) || !r.get(rec.evidence.t) || !r.get(rec.evidence.n) ||
          !r.get(rec.evidence.u))
        return false;
    if (!r.get_all(u.given_up)) return false;
  }
  return r.done();
}

Journal::Journal(const std::string& path) : path_(path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t at = 0, good = 0;
  int entries = 0;
  while (at < bytes.size()) {
    std::uint32_t length = 0, crc = 0;
    std::string why;
    if (bytes.size() - at < 8) {
      why = "cut off in its header";
    } else {
      std::memcpy(&length, bytes.data() + at, 4);
      std::memcpy(&crc, bytes.data() + at + 4, 4);
      if (length == 0 || length > kMaxEntry) why = "has an impossible length (" + std::to_string(length) + " bytes)";
      else if (bytes.size() - at - 8 < length) why = "cut off (" + std::to_string(length) + " bytes announced)";
    }
    std::string payload;
    if (why.empty()) {
      payload = bytes.substr(at + 8, length);
      if (crc32(payload) != crc) why = "fails its CRC";
    }
    JournalTick tick;
    if (why.empty() && entries == 0) check_format(path, payload);
    if (why.empty()) {
      if (payload[0] == kVersion && entries == 0) {
        // checked above
      } else if (payload[0] == kTick) {
        if (!decode(payload, tick) || tick.episode != recovered_.episode) why = "is not a tick of the episode";
        else recovered_.ticks.push_back(std::move(tick));
      } else if ((payload[0] == kEpisodeStart || payload[0] == kEpisodeOver) && payload.size() == 5) {
        std::int32_t episode = 0;
        std::memcpy(&episode, payload.data() + 1, 4);
        if (payload[0] == kEpisodeStart) recovered_ = {episode, false, {}, ""};
        else recovered_.episode_over = episode == recovered_.episode;
      } else {
        why = "is of no known kind";
      }
    }
    if (!why.empty()) {
      recovered_.note = "entry " + std::to_string(entries + 1) + " at byte " + std::to_string(at) + " " + why +
                        "; recovering from the " + std::to_string(entries) + " entries before it (" +
                        std::to_string(bytes.size() - at) + " bytes dropped)";
      break;
    }
    at += 8 + length;
    good = at;
    ++entries;
  }
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0600);
  if (fd_ < 0) throw std::runtime_error("journal " + path + ": cannot open it: " + std::strerror(errno));
  if (good < bytes.size() && ::ftruncate(fd_, static_cast<off_t>(good)) != 0)
    throw std::runtime_error("journal " + path + ": cannot drop its bad tail: " + std::strerror(errno));
}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

void Journal::write_entry(const std::string& payload) {
  Writer header;
  header.put(static_cast<std::uint32_t>(payload.size()));
  header.put(crc32(payload));
  const std::string entry = header.out + payload;
  std::size_t written = 0;
  while (written < entry.size()) {
    const ssize_t n = ::write(fd_, entry.data() + written, entry.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("journal " + path_ + ": cannot write: " + std::strerror(errno));
    written += static_cast<std::size_t>(n);
  }
}

void Journal::start_episode(int episode) {
  if (::ftruncate(fd_, 0) != 0) throw std::runtime_error("journal " + path_ + ": cannot empty it: " + std::strerror(errno));
  Writer version;
  version.put(kVersion);
  version.put(kFormat);
  write_entry(version.out);
  write_entry(marker(kEpisodeStart, episode));
}

void Journal::append(const JournalTick& tick) { write_entry(encode(tick)); }

void Journal::episode_over(int episode) { write_entry(marker(kEpisodeOver, episode)); }

}  // namespace swarm::gs
