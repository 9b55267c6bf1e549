// libFuzzer harness: the policy-file loader (policies/torch_policy.hpp) on any
// bytes. A hot-swapped `torch:PATH` is untrusted input: swarm-agent calls
// policies::make_policy (whose torch: branch is the plugin's load_torch_policy,
// called here directly), catches std::exception, keeps its old policy and
// reports the refusal; then, every tick, it calls act() outside any try. So:
//   - the bytes are written to a file and loaded as swarm-agent loads them, on
//     scenarios/tiny.yaml (the scenario the seed files were trained on), UAV
//     size % 2, drawn or argmax by size / 2 % 2;
//   - a refusal must be a std::exception whose message names the file;
//   - a policy that loads must act: reset, then one act() on a valid
//     observation, without throwing, giving an action 0..4.
// Anything else (a crash, an abort, a refusal not naming the file, a
// sanitizer report, a leak, a hang past -timeout, memory past -rss_limit_mb /
// -malloc_limit_mb) is a bug. Findings so far: tests/test_policy_file.cpp.
//
// Seeds (fuzz/corpus/policy_file/): a MAPPO, PPO and QMIX policy file and a
// full MAPPO checkpoint of `swarm train --algo A --scenario scenarios/tiny.yaml
// --steps 16 --envs 1 --rollout 8 --batch 8 --hidden 4,4` (QMIX with
// --replay 80) and `swarm export`; the two TorchScript modules of
// tests/make_torchscript.py (channel means, and a wrong [B, 3] output),
// written from C++ with Module::define; a policy file cut to 10000 bytes and
// one without its zip end record; an empty file and a text file.
//
// A policy file is a zip archive (libtorch's): mutated as flat bytes, nearly
// every input dies in the zip reader. So the custom mutator below mostly
// takes the archive apart, mutates one member (data.pkl, the TorchScript code,
// a tensor's bytes, the version, a name) or drops / duplicates one, and writes
// a well-formed zip again (stored, offsets and CRCs right); one time in four,
// or when the input is no zip, it mutates the flat bytes. Either way the input
// run is exactly the bytes in the file. libtorch itself is not instrumented
// (coverage feedback comes from our code only; see scripts/fuzz.sh).
#include <unistd.h>
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "agents/observation.hpp"
#include "core/scenario.hpp"
#include "policies/torch_policy.hpp"

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace {

const swarm::core::Scenario& scenario() {
  static const swarm::core::Scenario s = swarm::core::load_scenario_file(SWARM_SOURCE_DIR "/scenarios/tiny.yaml", {});
  return s;
}

// An observation as the agent builds one: no belief yet, open terrain, the UAV
// in cell 0, fresh.
const swarm::agents::Observation& observation() {
  static const swarm::agents::Observation o = [] {
    swarm::agents::Observation made;
    made.configure(swarm::agents::ObservationLayout::make(scenario()));
    const auto cells = static_cast<std::size_t>(scenario().grid_size) * scenario().grid_size;
    made.set_blockage(std::vector<std::uint8_t>(cells, 0));
    made.set_position(0);
    made.set_freshness(1.0f);
    made.set_time_left(1.0f);
    return made;
  }();
  return o;
}

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_policy_file: %s: %s\n", what, detail.c_str());
  std::abort();
}

// ---- A minimal zip reader and writer, for the mutator only. ----

struct Member {
  std::string name;
  std::string data;  // uncompressed
};

std::uint32_t u16(const std::uint8_t* p) { return p[0] | (p[1] << 8); }
std::uint32_t u32(const std::uint8_t* p) { return p[0] | (p[1] << 8) | (p[2] << 16) | (std::uint32_t{p[3]} << 24); }

bool inflate_raw(const std::uint8_t* in, std::size_t in_size, std::size_t out_size, std::string& out) {
  if (out_size > (1u << 20)) return false;
  out.assign(out_size, '\0');
  z_stream z{};
  if (inflateInit2(&z, -MAX_WBITS) != Z_OK) return false;
  z.next_in = const_cast<Bytef*>(in);
  z.avail_in = static_cast<uInt>(in_size);
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out_size);
  const int status = inflate(&z, Z_FINISH);
  const bool ok = status == Z_STREAM_END && z.total_out == out_size;
  inflateEnd(&z);
  return ok;
}

// The members of a zip, by its central directory (32-bit fields only; the
// zip64 end records libtorch adds are skipped over). False when it is none.
bool read_zip(const std::uint8_t* data, std::size_t size, std::vector<Member>& members) {
  if (size < 22) return false;
  std::size_t end = size - 22;
  for (;; --end) {
    if (u32(data + end) == 0x06054b50) break;
    if (end == 0 || size - end > 22 + 65535) return false;
  }
  const std::size_t count = u16(data + end + 10);
  std::size_t at = u32(data + end + 16);
  if (count > 4096) return false;
  for (std::size_t i = 0; i < count; ++i) {
    if (at + 46 > size || u32(data + at) != 0x02014b50) return false;
    const std::uint32_t method = u16(data + at + 10);
    const std::size_t packed = u32(data + at + 20), unpacked = u32(data + at + 24);
    const std::size_t name_size = u16(data + at + 28), extra = u16(data + at + 30), comment = u16(data + at + 32);
    const std::size_t local = u32(data + at + 42);
    if (at + 46 + name_size > size) return false;
    Member m;
    m.name.assign(reinterpret_cast<const char*>(data + at + 46), name_size);
    if (local + 30 > size || u32(data + local) != 0x04034b50) return false;
    const std::size_t start = local + 30 + u16(data + local + 26) + u16(data + local + 28);
    if (start > size || packed > size - start) return false;
    if (method == 0) {
      if (packed != unpacked) return false;
      m.data.assign(reinterpret_cast<const char*>(data + start), packed);
    } else if (method == 8) {
      if (!inflate_raw(data + start, packed, unpacked, m.data)) return false;
    } else {
      return false;
    }
    members.push_back(std::move(m));
    at += 46 + name_size + extra + comment;
  }
  return true;
}

void put16(std::string& out, std::uint32_t v) {
  out += static_cast<char>(v & 0xff);
  out += static_cast<char>((v >> 8) & 0xff);
}
void put32(std::string& out, std::uint32_t v) {
  put16(out, v & 0xffff);
  put16(out, v >> 16);
}

// Stored members, each one's data 64-byte aligned by an "FB" extra field as
// libtorch writes them.
std::string write_zip(const std::vector<Member>& members) {
  std::string out, directory;
  for (const auto& m : members) {
    const auto crc = static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(m.data.data()),
                                                      static_cast<uInt>(m.data.size())));
    const auto offset = static_cast<std::uint32_t>(out.size());
    std::size_t extra = 64 - (out.size() + 30 + m.name.size() + 4) % 64;
    if (extra == 64) extra = 0;
    auto header = [&](std::string& to, bool central) {
      put32(to, central ? 0x02014b50 : 0x04034b50);
      if (central) put16(to, 20);
      put16(to, 20), put16(to, 0x800), put16(to, 0), put16(to, 0), put16(to, 0);
      put32(to, crc), put32(to, static_cast<std::uint32_t>(m.data.size()));
      put32(to, static_cast<std::uint32_t>(m.data.size()));
      put16(to, static_cast<std::uint32_t>(m.name.size()));
      put16(to, central ? 0 : static_cast<std::uint32_t>(extra + 4));
      if (central) put16(to, 0), put16(to, 0), put16(to, 0), put32(to, 0), put32(to, offset);
      to += m.name;
    };
    header(out, false);
    out += "FB";
    put16(out, static_cast<std::uint32_t>(extra));
    out.append(extra, 'Z');
    out += m.data;
    header(directory, true);
  }
  const auto directory_at = static_cast<std::uint32_t>(out.size());
  out += directory;
  put32(out, 0x06054b50), put16(out, 0), put16(out, 0);
  put16(out, static_cast<std::uint32_t>(members.size())), put16(out, static_cast<std::uint32_t>(members.size()));
  put32(out, static_cast<std::uint32_t>(directory.size())), put32(out, directory_at), put16(out, 0);
  return out;
}

// Mutates `bytes` in place with libFuzzer's own mutations, up to `max_size`.
void mutate_bytes(std::string& bytes, std::size_t max_size) {
  const std::size_t size = bytes.size();
  bytes.resize(std::max<std::size_t>(max_size, 1));
  bytes.resize(LLVMFuzzerMutate(reinterpret_cast<std::uint8_t*>(bytes.data()), size, bytes.size()));
}

}  // namespace

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed) {
  std::srand(seed);
  std::vector<Member> members;
  if (std::rand() % 4 == 0 || !read_zip(data, size, members) || members.empty())
    return LLVMFuzzerMutate(data, size, max_size);
  std::size_t pick = static_cast<std::size_t>(std::rand()) % members.size();
  // data.pkl (the pickled module, our swarm record in it) half the time.
  if (std::rand() % 2 == 0)
    for (std::size_t i = 0; i < members.size(); ++i)
      if (members[i].name.size() >= 8 && members[i].name.compare(members[i].name.size() - 8, 8, "data.pkl") == 0) pick = i;
  switch (std::rand() % 16) {
    case 0: members.erase(members.begin() + static_cast<std::ptrdiff_t>(pick)); break;
    case 1: members.push_back(members[pick]); break;
    case 2: mutate_bytes(members[pick].name, members[pick].name.size() + 16); break;
    default: mutate_bytes(members[pick].data, members[pick].data.size() + 64); break;
  }
  const std::string out = write_zip(members);
  if (out.size() > max_size) return LLVMFuzzerMutate(data, size, max_size);
  std::memcpy(data, out.data(), out.size());
  return out.size();
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/swarm_fuzz_policy." + std::to_string(getpid()) + ".pt";
  {
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    file.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  const int uav = static_cast<int>(size % 2);
  const bool argmax = size / 2 % 2 == 1;
  std::unique_ptr<swarm::policies::Policy> policy;
  try {
    policy = swarm::policies::load_torch_policy(path, scenario(), uav, argmax);
  } catch (const std::exception& e) {
    if (std::string(e.what()).find(path) == std::string::npos) finding("a refusal that does not name the file", e.what());
    if (std::getenv("FUZZ_POLICY_VERBOSE")) std::fprintf(stderr, "refused: %s\n", e.what());
    return 0;
  }
  if (std::getenv("FUZZ_POLICY_VERBOSE")) std::fprintf(stderr, "loaded: %s\n", policy->name().c_str());
  try {
    policy->reset(7);
    const int action = policy->act(observation().view());
    if (action < 0 || action > 4) finding("an action outside 0..4", std::to_string(action));
  } catch (const std::exception& e) {
    finding("a policy that loaded but cannot act (swarm-agent would die)", e.what());
  }
  return 0;
}
