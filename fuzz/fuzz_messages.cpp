// libFuzzer harness: every message type a process receives, fed to the
// protocol state machine that validates and acts on it — the ground
// station's (tick closes, foreign uplinks), an agent's (episode starts,
// frames, downlinks, snapshots) and the simulator's (hellos, actions,
// uplinks, snapshots, claims, ground-station reports) — in any order and with
// any field values, between the phases their process runs them in. A hostile
// or broken participant must be refused and counted, never crash a process,
// corrupt its state or make it allocate or loop without bound.
//
// The first byte picks the process; the rest is a script of messages drawn
// with FuzzedDataProvider, in the bundles the processes send them in (an
// agent's actions and uplinks, the simulator's frames and downlinks for the
// UAVs of an agent that hosts one or two), routed as the process adapters
// route them. Invariants checked after each message trap.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <climits>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "agents/agent_protocol.hpp"
#include "core/scenario.hpp"
#include "ground_station/station_protocol.hpp"
#include "sim/sim_protocol.hpp"

namespace {

using namespace swarm;

const core::Scenario& scenario() {  // 12 × 12, 2 UAVs, horizon 80
  static const core::Scenario s = core::load_scenario_file(SWARM_SOURCE_DIR "/scenarios/tiny.yaml");
  return s;
}

void check(bool ok) {
  if (!ok) __builtin_trap();
}

// Field values: mostly near the valid range, sometimes extreme.
std::int32_t field(FuzzedDataProvider& in, std::int32_t lo, std::int32_t hi) {
  switch (in.ConsumeIntegralInRange(0, 7)) {
    case 0: return in.ConsumeIntegral<std::int32_t>();
    case 1: return INT_MIN;
    case 2: return INT_MAX;
    default: return in.ConsumeIntegralInRange(lo, hi);
  }
}

double real(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange(0, 9)) {
    case 0: return in.ConsumeFloatingPoint<double>();
    case 1: return -0.25;
    case 2: return 1e308;
    default: return in.ConsumeProbability<double>();
  }
}

std::size_t length(FuzzedDataProvider& in, std::size_t usual) {
  return in.ConsumeBool() ? usual : in.ConsumeIntegralInRange<std::size_t>(0, 2 * usual + 2);
}

evidence::EvidenceRecord record(FuzzedDataProvider& in, int t) {
  t = std::clamp(t, 0, 1000);
  evidence::EvidenceRecord r;
  r.cell = field(in, -1, 144);
  r.t_obs = field(in, 0, t + 1);
  const double a = real(in), b = in.ConsumeBool() ? (1.0 - a) * in.ConsumeProbability<double>() : real(in);
  r.evidence = {a, b, in.ConsumeBool() ? 1.0 - a - b : real(in)};
  r.seq = in.ConsumeBool() ? in.ConsumeIntegralInRange<std::uint64_t>(0, 64) : in.ConsumeIntegral<std::uint64_t>();
  return r;
}

std::vector<evidence::EvidenceRecord> records(FuzzedDataProvider& in, int t) {
  std::vector<evidence::EvidenceRecord> out(in.ConsumeIntegralInRange<std::size_t>(0, 12));
  for (auto& r : out) r = record(in, t);
  return out;
}

// The seqs an uplink says were given up on board: mostly ascending [first,
// last] pairs near the records' seqs, sometimes odd, overlapping, reversed or huge.
std::vector<std::uint64_t> given_up(FuzzedDataProvider& in) {
  std::vector<std::uint64_t> out(in.ConsumeIntegralInRange<std::size_t>(0, 3) * 2 + (in.ConsumeIntegralInRange(0, 7) == 0));
  std::uint64_t at = in.ConsumeIntegralInRange<std::uint64_t>(0, 8);
  for (auto& seq : out) {
    at += in.ConsumeIntegralInRange<std::uint64_t>(0, 6);
    seq = in.ConsumeIntegralInRange(0, 9) == 0 ? in.ConsumeIntegral<std::uint64_t>() : at;
  }
  return out;
}

msg::Uplink uplink(FuzzedDataProvider& in, int episode, int t) {
  t = std::clamp(t, 0, 1000);  // the centre of the values drawn; extremes come from field()
  return {field(in, -1, 2), field(in, t - 2, t + 1), records(in, t), in.ConsumeBool() ? episode : field(in, -1, 3),
          field(in, -1, t + 1), given_up(in)};
}

std::vector<msg::StoredCell> stored_cells(FuzzedDataProvider& in) {
  std::vector<msg::StoredCell> out(in.ConsumeIntegralInRange<std::size_t>(0, 16));
  for (auto& c : out) c = {field(in, -1, 144), real(in), real(in)};
  return out;
}

msg::Snapshot snapshot(FuzzedDataProvider& in, int episode, int t) {
  t = std::clamp(t, 0, 1000);
  msg::Snapshot s{in.ConsumeBool() ? episode : field(in, -1, 3), field(in, t - 1, t + 1), {}, field(in, -1, t + 1),
                  {real(in), real(in)}, {real(in), real(in)}, stored_cells(in)};
  s.recipients.resize(in.ConsumeIntegralInRange<std::size_t>(0, 3));
  for (auto& k : s.recipients) k = field(in, -1, 2);
  return s;
}

// ---- the ground station ----------------------------------------------------

struct NullStation final : gs::StationOutbox {
  void claims(const msg::Claims& c) override { check(c.acks.size() == 2); }
  void snapshot(const msg::Snapshot& s) override {
    check(!s.recipients.empty() && s.since >= 0 && s.since < s.t && s.cells.size() <= 144);
    for (const int k : s.recipients) check(k >= 0 && k < 2);
    for (const auto& c : s.cells) check(c.cell >= 0 && c.cell < 144);
  }
  void report(const gs::StationReport& r) override {
    // Nothing acknowledged is lost: the sum is exactly what was fused or given up.
    check(r.fused >= 0 && r.given_up >= 0 && r.out_of_sequence >= 0 && r.acked == r.fused + r.given_up);
  }
};

void fuzz_station(FuzzedDataProvider& in) {
  NullStation out;
  gs::StationProtocol station(scenario(), 3, nullptr, out);
  while (in.remaining_bytes() > 0) {
    const int episode = std::max(0, station.episode()) + (in.ConsumeIntegralInRange(0, 15) == 0 ? 1 : 0);
    const int t = station.tick() + (in.ConsumeIntegralInRange(0, 7) == 0 ? 0 : 1);
    std::vector<std::uint64_t> upto_before(2);
    for (int k = 0; k < 2; ++k) upto_before[k] = station.fused_upto(k);
    const int before = station.episode();
    if (in.ConsumeIntegralInRange(0, 3) == 0) {
      station.on_foreign_uplink(uplink(in, episode, t));
      for (int k = 0; k < 2; ++k) check(station.fused_upto(k) == upto_before[k]);  // never fused
      continue;
    }
    msg::TickClose c{in.ConsumeBool() ? episode : field(in, -1, 3), in.ConsumeBool() ? t : field(in, -1, 90), {}, {}, {},
                     in.ConsumeIntegralInRange(0, 31) == 0, field(in, -1, t + 1)};
    const auto linked = in.ConsumeIntegralInRange<std::size_t>(0, 3);
    for (std::size_t i = 0; i < linked; ++i) c.linked_uavs.push_back(field(in, -1, 2));
    c.linked_cells.resize(in.ConsumeBool() ? linked : length(in, linked));
    for (auto& cell : c.linked_cells) cell = field(in, -1, 144);
    c.uplinks.resize(in.ConsumeIntegralInRange<std::size_t>(0, 3));
    for (auto& u : c.uplinks) u = uplink(in, c.episode, c.t);
    station.on_tick_close(c);
    if (station.episode() == before)  // within an episode, what is fused only grows
      for (int k = 0; k < 2; ++k) check(station.fused_upto(k) >= upto_before[k]);
    check(station.fused() >= 0 && station.rejected() >= 0 && station.duplicates() >= 0);
  }
}

// ---- an agent ----------------------------------------------------------------

// Hosts UAVs first .. first + count − 1 (UAV 1 alone, or both).
struct NullAgent final : agents::AgentOutbox {
  NullAgent(int first, int count) : first(first), count(count) {}
  bool hosted(int uav) const { return uav >= first && uav < first + count; }
  void uplink(const msg::Uplink& u) override {
    check(hosted(u.uav));
    for (const auto& r : u.records) check(r.cell >= 0 && r.cell < 144 && evidence::is_valid_mass(r.evidence));
    // The seqs given up: ascending, disjoint [first, last] pairs (the station refuses anything else).
    check(u.given_up.size() % 2 == 0);
    for (std::size_t i = 0; i < u.given_up.size(); i += 2)
      check(u.given_up[i] >= 1 && u.given_up[i] <= u.given_up[i + 1] && (i == 0 || u.given_up[i] > u.given_up[i - 1] + 1));
  }
  void episode_started(int uav, std::uint64_t) override { check(hosted(uav)); }
  void act(int uav, int t, const agents::ObservationView&) override { check(hosted(uav) && t >= 1); }
  void report(const agents::AgentReport& r) override { check(r.uavs == count && r.buffered >= 0 && r.dropped >= 0); }
  int first, count;
};

msg::SensorFrame frame(FuzzedDataProvider& in, int episode, int t, int uav) {
  return {in.ConsumeBool() ? episode : field(in, -1, 3), uav, in.ConsumeBool() ? t : field(in, -1, 90),
          field(in, -1, 144), in.ConsumeBool(), in.ConsumeBool() ? 0 : in.ConsumeIntegral<std::uint64_t>(), records(in, t)};
}

msg::Downlink downlink(FuzzedDataProvider& in, int episode, int t, int uav) {
  msg::Downlink d;
  d.episode = episode;
  d.t = t;
  d.uav = uav;
  d.reward = real(in);
  d.done = in.ConsumeIntegralInRange(0, 15) == 0;
  d.has_ack = in.ConsumeBool();
  d.acked = in.ConsumeIntegral<std::uint64_t>() % 128;
  d.has_delta = in.ConsumeBool();
  d.snapshot = in.ConsumeIntegralInRange(0, 7) == 0;
  return d;
}

void fuzz_agent(FuzzedDataProvider& in) {
  const bool both = in.ConsumeBool();
  NullAgent out(both ? 0 : 1, both ? 2 : 1);
  agents::AgentProtocol agent(scenario(), 3, out.first, out.count, out);
  int t = 1;
  while (in.remaining_bytes() > 0) {
    const int episode = std::max(0, agent.episode()) + (in.ConsumeIntegralInRange(0, 15) == 0 ? 1 : 0);
    switch (in.ConsumeIntegralInRange(0, 5)) {
      case 0: {
        msg::EpisodeStart s{in.ConsumeBool() ? episode : field(in, -1, 3), in.ConsumeIntegral<std::uint64_t>(), {}, {}};
        s.blocked.resize(length(in, 144));
        for (auto& b : s.blocked) b = in.ConsumeIntegral<std::uint8_t>() % 3;
        s.start_cells.resize(length(in, 2));
        for (auto& c : s.start_cells) c = field(in, -1, 144);
        agent.on_start(s);
        break;
      }
      case 1: {  // a sensor bundle: frames for the UAVs of a partition, routed as swarm-agent does
        const auto frames = in.ConsumeIntegralInRange<std::size_t>(1, 3);
        for (std::size_t j = 0; j < frames; ++j) {
          const msg::SensorFrame f = frame(in, episode, t, in.ConsumeBool() ? out.first : field(in, -1, 2));
          const int i = agent.index_of(f.uav);
          if (i >= 0) agent.on_frame(i, f);
        }
        if (in.ConsumeBool()) ++t;
        break;
      }
      case 2: {  // a downlink bundle: one step's (the bundle's episode and t) for several UAVs
        const int e = in.ConsumeBool() ? episode : field(in, -1, 3), step = in.ConsumeBool() ? t : field(in, -1, 90);
        const auto downlinks = in.ConsumeIntegralInRange<std::size_t>(1, 3);
        for (std::size_t j = 0; j < downlinks; ++j) {
          const msg::Downlink d = downlink(in, e, step, in.ConsumeBool() ? out.first : field(in, -1, 2));
          const int i = agent.index_of(d.uav);
          if (i >= 0) agent.on_downlink(i, d);
        }
        break;
      }
      case 3: agent.on_snapshot(snapshot(in, episode, t)); break;
      case 4: {
        msg::MapDelta d;
        d.episode = in.ConsumeBool() ? episode : field(in, -1, 3);
        d.t = in.ConsumeBool() ? t : field(in, -1, 90);
        d.ageing = {real(in), real(in)};
        d.recipients.resize(in.ConsumeIntegralInRange<std::size_t>(0, 3));
        for (auto& k : d.recipients) k = field(in, -1, 2);
        d.changed = stored_cells(in);
        agent.on_map_delta(d);
        break;
      }
      default: break;
    }
    for (int i = 0; i < out.count; ++i) agent.advance(i);
    agent.settle();
    if (agent.episode() >= 0 && agent.episode() != episode) t = 1;
  }
}

// ---- the simulator -----------------------------------------------------------

msg::Sender process(std::uint8_t id) {
  msg::Sender s{};
  s[0] = id;
  return s;
}

// Reaches the ground station (1) and agents (2, 3), not participant 4.
struct NullSim final : sim::SimOutbox {
  void episode_start(const msg::EpisodeStart& s) override { check(s.start_cells.size() == 2 && s.blocked.size() == 144); }
  void frame(const msg::SensorFrame& f) override { check(f.uav >= 0 && f.uav < 2 && f.cell >= 0 && f.cell < 144); }
  void tick_close(const msg::TickClose& c) override {
    check(c.linked_uavs.size() == c.linked_cells.size());
    for (const auto& u : c.uplinks) check(u.uav >= 0 && u.uav < 2 && u.t >= 1 && u.t <= c.t);
  }
  void downlink(const msg::Downlink& d) override { check(d.uav >= 0 && d.uav < 2); }
  void map_delta(const msg::MapDelta& d) override {
    check(!d.recipients.empty());
    for (const int k : d.recipients) check(k >= 0 && k < 2);
  }
  bool reaches_agent(int uav, const msg::Sender& p) const override { return uav >= 0 && uav < 2 && (p[0] == 2 || p[0] == 3); }
  bool reaches_ground(const msg::Sender& p) const override { return p[0] == 1; }
};

std::optional<msg::Sender> sender(FuzzedDataProvider& in) {
  const int id = in.ConsumeIntegralInRange(0, 4);
  if (id == 0) return std::nullopt;
  return process(static_cast<std::uint8_t>(id));
}

msg::Hello hello(FuzzedDataProvider& in) {
  return {field(in, 0, 3), field(in, -1, 2), field(in, -1, 3), in.ConsumeIntegral<std::int32_t>()};
}

void fuzz_sim(FuzzedDataProvider& in) {
  NullSim out;
  sim::SimProtocol sim(scenario(), std::chrono::milliseconds(2000), in.ConsumeBool(), out);
  sim.on_join_hello({msg::kGroundStationRole, 0, 0, 1}, process(1));
  sim.on_join_hello({msg::kAgentRole, 0, 2, 2}, process(2));
  while (in.ConsumeBool()) sim.on_join_hello(hello(in), sender(in));
  check(sim.joined());
  auto now = sim::Clock::now();
  for (int episode = 0; episode < 2 && in.remaining_bytes() > 0; ++episode) {
    sim.start_episode(episode, episode);
    while (!sim.done() && in.remaining_bytes() > 0) {
      sim.begin_actions(now);
      const int t = sim.step_now();
      while (in.ConsumeIntegralInRange(0, 3) != 0) {
        if (in.ConsumeBool()) {
          sim.on_hello(hello(in), sender(in));
        } else {  // an action bundle: one process's actions for the UAVs it hosts
          const auto from = sender(in);
          for (auto n = in.ConsumeIntegralInRange(1, 3); n > 0; --n)
            sim.on_action({in.ConsumeBool() ? episode : field(in, -1, 3), field(in, -1, 2),
                           in.ConsumeBool() ? t : field(in, -1, 90), field(in, -1, 5)},
                          from, now);
        }
        if (in.ConsumeBool()) sim.on_snapshot(field(in, -1, 2), field(in, -1, 90));  // (episode, t)
      }
      now += std::chrono::milliseconds(in.ConsumeIntegralInRange(0, 3000));
      sim.end_actions(now);
      sim.step();
      while (in.ConsumeIntegralInRange(0, 3) != 0) {  // an uplink bundle: one process's uplinks
        const auto from = sender(in);
        for (auto n = in.ConsumeIntegralInRange(1, 3); n > 0; --n) sim.on_uplink(uplink(in, episode, t), from, now);
      }
      sim.end_relay();
      sim.close_tick();
      while (in.ConsumeIntegralInRange(0, 3) != 0) {
        msg::Claims c{in.ConsumeBool() ? episode : field(in, -1, 3), in.ConsumeBool() ? t : field(in, -1, 90),
                      real(in), 0, 0, {}, {}, {real(in), real(in)}, stored_cells(in), {}};
        c.cells.resize(in.ConsumeIntegralInRange<std::size_t>(0, 6));
        for (auto& cell : c.cells) cell = field(in, -1, 144);
        // Each claim's observation step (claims.judge observed): missing, in range or not.
        c.observed.resize(in.ConsumeIntegralInRange<std::size_t>(0, c.cells.size()));
        for (auto& step : c.observed) step = field(in, -2, 95);
        c.acks.resize(in.ConsumeIntegralInRange<std::size_t>(0, 3));
        for (auto& a : c.acks) a = {field(in, -1, 2), in.ConsumeIntegral<std::uint64_t>()};
        sim.on_claims(c);
        if (in.ConsumeBool()) sim.on_snapshot(in.ConsumeBool() ? episode : field(in, -1, 3), in.ConsumeBool() ? t : field(in, -1, 90));
        if (in.ConsumeBool()) sim.on_hello(hello(in), sender(in));
        sim.resend_to_new_ground();
      }
      // The adapter would time out without an answer; the ground station's is supplied.
      if (!sim.claims_complete()) {
        sim.on_claims({episode, t, 0, 0, 0, {}, {}, {1.0, 1.0}, {}, {}});
        sim.on_snapshot(episode, t);
      }
      check(sim.claims_complete());
      sim.finish_step();
      check(sim.time() == t && t <= scenario().horizon);
    }
    sim.close_episode();
    sim.on_ground_report(episode);
    check(sim.ground_reported());
    sim.episode_report();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  switch (in.ConsumeIntegralInRange(0, 2)) {
    case 0: fuzz_station(in); break;
    case 1: fuzz_agent(in); break;
    default: fuzz_sim(in); break;
  }
  return 0;
}
