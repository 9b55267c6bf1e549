// The per-tick protocol's state machines without DDS (docs/dds.md): the
// ground station's (gs::StationProtocol) and the agent's
// (agents::AgentProtocol), driven with scripted message sequences —
// reordered, lost, duplicated, late. Each defect found reading the old
// process mains (issue 11, item 7) has its case here, beside its
// multi-process test.
#include <catch2/catch.hpp>

#include <malloc.h>

#include <climits>
#include <filesystem>
#include <map>

#include "agents/agent_protocol.hpp"
#include "core/scenario.hpp"
#include "ground_station/station_protocol.hpp"
#include "sanitizer.hpp"

namespace {

using namespace swarm;

core::Scenario tiny() { return core::load_scenario_file(SWARM_SOURCE_DIR "/scenarios/tiny.yaml"); }  // 12×12, 2 UAVs

evidence::EvidenceRecord record(int cell, int t_obs, std::uint64_t seq, double t = 0.6, double n = 0.1) {
  return {cell, t_obs, {t, n, 1.0 - t - n}, seq};
}

msg::TickClose close(int episode, int t, std::vector<std::int32_t> uavs, std::vector<std::int32_t> cells,
                     std::vector<msg::Uplink> uplinks = {}) {
  return {episode, t, std::move(uavs), std::move(cells), std::move(uplinks), false};
}

msg::TickClose episode_over(int episode, int t) {
  msg::TickClose c;
  c.episode = episode;
  c.t = t;
  c.episode_over = true;
  return c;
}

// What the ground station sent, in order.
struct StationLog final : gs::StationOutbox {
  std::vector<msg::Claims> claims_sent;
  std::vector<msg::Snapshot> snapshots;
  std::vector<gs::StationReport> reports;
  int refusals = 0;
  void claims(const msg::Claims& c) override { claims_sent.push_back(c); }
  void snapshot(const msg::Snapshot& s) override { snapshots.push_back(s); }
  void report(const gs::StationReport& r) override { reports.push_back(r); }
  void refused(const char*, int) override { ++refusals; }
};

std::uint64_t ack_of(const msg::Claims& c, int uav) {
  for (const auto& a : c.acks)
    if (a.uav == uav) return a.upto;
  FAIL("no acknowledgement for UAV " << uav);
  return 0;
}

}  // namespace

TEST_CASE("the ground station acknowledges a late uplink of a UAV that is not linked", "[protocol][station]") {
  // Item 7: it acknowledged only the UAVs listed in the tick close. A late
  // uplink fused while its UAV is blocked left the simulator's count behind;
  // an agent restarted then numbered its records from the stale count, they
  // looked like duplicates, and the next acknowledgement dropped them unfused.
  const auto scenario = tiny();
  StationLog log;
  gs::StationProtocol station(scenario, 1, nullptr, log);
  station.on_tick_close(close(0, 1, {0, 1}, {5, 9}, {{0, 1, {record(5, 1, 1)}}, {1, 1, {record(9, 1, 1)}}}));
  // Step 2: UAV 1 is in a blocked zone; its uplink of step 1 came late, relayed now.
  station.on_tick_close(close(0, 2, {0}, {5}, {{1, 1, {record(10, 1, 2), record(11, 1, 3)}}}));
  REQUIRE(log.claims_sent.size() == 2);
  const auto& claims = log.claims_sent.back();
  REQUIRE(claims.acks.size() == 2);
  CHECK(ack_of(claims, 0) == 1);
  CHECK(ack_of(claims, 1) == 3);
  CHECK(station.fused() == 4);
}

// A replica that held the map of step `since` plus a snapshot is the map.
std::uint64_t caught_up(const evidence::BeliefMap& at_since, const msg::Snapshot& s) {
  evidence::BeliefMap replica = at_since;
  if (s.since == 0) replica.reset();
  for (const auto& c : s.cells) replica.set_stored(c.cell, c.t, c.n);
  replica.set_scales(s.scale, s.inverse_scale);
  return replica.digest();
}

TEST_CASE("the ground station's snapshot holds the cells changed since the recipients' step, once for all of them",
          "[protocol][station]") {
  // Issue 28: a snapshot was the whole map, once per UAV back in range
  // (256 KiB each on large.yaml); it is now what changed since the step up to
  // which the recipients' replicas hold the map (their uplinks say).
  const auto scenario = tiny();
  StationLog log;
  gs::StationProtocol station(scenario, 1, nullptr, log);
  station.on_tick_close(close(0, 1, {0, 1}, {5, 9}, {{0, 1, {record(5, 1, 1)}}, {1, 1, {record(9, 1, 1)}}}));
  const evidence::BeliefMap at_step_1 = station.ground().observed();
  // Steps 2 and 3: UAV 1 in a blocked zone; UAV 0's records change cells 20 and 30.
  station.on_tick_close(close(0, 2, {0}, {5}, {{0, 2, {record(20, 2, 2)}}}));
  station.on_tick_close(close(0, 3, {0}, {5}, {{0, 3, {record(30, 3, 3)}}}));
  CHECK(log.snapshots.empty());
  auto back = close(0, 4, {0, 1}, {5, 9}, {{1, 4, {record(40, 4, 2)}}});
  back.snapshot_since = 1;  // UAV 1's replica holds the map up to step 1
  station.on_tick_close(back);
  REQUIRE(log.snapshots.size() == 1);
  const auto& s = log.snapshots[0];
  CHECK(s.t == 4);
  CHECK(s.recipients == std::vector<std::int32_t>{1});
  CHECK(s.since == 1);
  std::vector<int> cells;
  for (const auto& c : s.cells) cells.push_back(c.cell);
  CHECK(cells == std::vector<int>{20, 30, 40});  // changed at steps 2, 3, 4; not 5 or 9 (step 1)
  CHECK(caught_up(at_step_1, s) == station.ground().observed().digest());
  // A since of 0 (a UAV without an uplink, or an agent started again): every cell changed this episode.
  auto again = close(0, 5, {0}, {5});
  station.on_tick_close(again);  // UAV 1 blocked
  auto fresh = close(0, 6, {0, 1}, {5, 9});
  station.on_tick_close(fresh);
  REQUIRE(log.snapshots.size() == 2);
  CHECK(log.snapshots[1].since == 0);
  CHECK(log.snapshots[1].cells.size() == 5);
  const evidence::BeliefMap empty(scenario.grid_size * scenario.grid_size, evidence::observed_model(scenario));
  CHECK(caught_up(empty, log.snapshots[1]) == station.ground().observed().digest());
}

TEST_CASE("the ground station fuses a record delivered twice once, and counts the second", "[protocol][station]") {
  const auto scenario = tiny();
  StationLog log;
  gs::StationProtocol station(scenario, 1, nullptr, log);
  const msg::Uplink uplink{0, 1, {record(5, 1, 1), record(6, 1, 2)}};
  station.on_tick_close(close(0, 1, {0}, {5}, {uplink}));
  const auto digest = station.ground().map().digest();
  // The same records again, bundled in the next step (an agent that resent them).
  station.on_tick_close(close(0, 2, {0}, {5}, {uplink}));
  CHECK(station.fused() == 2);
  CHECK(station.duplicates() == 2);
  CHECK(ack_of(log.claims_sent.back(), 0) == 2);
  // Nothing was fused in step 2: the map only decayed.
  gs::GroundStation reference(scenario);
  reference.begin_step();
  reference.deliver(uplink.records[0], 1);
  reference.deliver(uplink.records[1], 1);
  reference.age();
  CHECK(reference.map().digest() == digest);
  reference.begin_step();
  reference.age();
  CHECK(reference.map().digest() == station.ground().map().digest());
}

TEST_CASE("the ground station fuses UAV by UAV whatever order the uplinks came in", "[protocol][station]") {
  const auto scenario = tiny();
  const msg::Uplink a{0, 1, {record(7, 1, 1, 0.7, 0.1)}}, b{1, 1, {record(7, 1, 1, 0.2, 0.5)}};
  StationLog log1, log2;
  gs::StationProtocol in_order(scenario, 1, nullptr, log1), reordered(scenario, 1, nullptr, log2);
  in_order.on_tick_close(close(0, 1, {0, 1}, {7, 7}, {a, b}));
  reordered.on_tick_close(close(0, 1, {0, 1}, {7, 7}, {b, a}));
  CHECK(in_order.ground().map().digest() == reordered.ground().map().digest());
}

TEST_CASE("the ground station answers a re-sent tick close again and ignores a close out of order",
          "[protocol][station]") {
  const auto scenario = tiny();
  StationLog log;
  gs::StationProtocol station(scenario, 1, nullptr, log);
  station.on_tick_close(close(0, 1, {0}, {5}, {{0, 1, {record(5, 1, 1)}}}));
  station.on_tick_close(close(0, 1, {0}, {5}, {{0, 1, {record(5, 1, 1)}}}));  // the simulator's resend
  REQUIRE(log.claims_sent.size() == 2);
  CHECK(log.claims_sent[1].t == 1);
  CHECK(log.claims_sent[1].changed.size() == log.claims_sent[0].changed.size());
  CHECK(station.fused() == 1);
  CHECK(station.duplicates() == 0);  // answered, not processed again
  station.on_tick_close(close(0, 3, {0}, {5}));  // step 2 never came: not processed
  CHECK(station.tick() == 1);
  CHECK(log.claims_sent.size() == 2);
}

TEST_CASE("the ground station refuses a malformed tick close and foreign uplinks are never fused",
          "[protocol][station]") {
  const auto scenario = tiny();
  StationLog log;
  gs::StationProtocol station(scenario, 1, nullptr, log);
  station.on_tick_close(close(0, 1, {0}, {144}));  // a cell outside the 12×12 grid
  station.on_tick_close(close(0, 1, {0, 1}, {5}));  // lists of different lengths
  station.on_tick_close(close(0, 1, {2}, {5}));     // no UAV 2
  CHECK(log.refusals == 3);
  CHECK(log.claims_sent.empty());
  CHECK(station.tick() == 0);
  station.on_tick_close(close(0, 1, {0}, {5}, {{0, 1, {record(5, 1, 1)}}}));
  // A forged uplink on the ground partition with a huge seq: refused, never
  // fused, and the genuine records after it are not taken for duplicates.
  station.on_foreign_uplink({0, 1, {record(6, 1, 1000000)}});
  station.on_foreign_uplink({7, 1, {record(6, 1, 1), record(6, 1, 2)}});  // no UAV 7
  CHECK(station.rejected() == 3 + 1 + 2);
  CHECK(station.fused() == 1);
  station.on_tick_close(close(0, 2, {0}, {5}, {{0, 2, {record(6, 2, 2)}}}));
  CHECK(station.fused() == 2);
  CHECK(station.fused_upto(0) == 2);
}

TEST_CASE("the ground station refuses a tick close of an episode outside the run", "[protocol][station][fuzz]") {
  // Found by fuzz/fuzz_messages.cpp: episode 2147483647 started an episode
  // past the run's end, which then overflowed the count of finished episodes
  // (and, forged, would have ended the run). Also found: the acknowledgement
  // counts did not exist before the first episode.
  const auto scenario = tiny();
  StationLog log;
  gs::StationProtocol station(scenario, 3, nullptr, log);
  CHECK(station.fused_upto(1) == 0);
  station.on_tick_close(episode_over(INT_MAX, 1));
  station.on_tick_close(close(3, 1, {0}, {5}));
  station.on_tick_close(close(-1, 1, {0}, {5}));
  CHECK(log.refusals == 3);
  CHECK(station.rejected() == 3);
  CHECK(station.episode() == -1);
  CHECK_FALSE(station.finished());
  CHECK(log.reports.empty());
}

TEST_CASE("the ground station refuses a record whose seq its UAV cannot have reached", "[protocol][station][fuzz]") {
  // Found by fuzz/fuzz_messages.cpp: seqs near 2^63 were fused, and the
  // episode report's sum of acknowledgements overflowed; one such record
  // would also have made every genuine record after it a "duplicate".
  const auto scenario = tiny();  // sensor radius 2: at most 25 readings a step
  StationLog log;
  gs::StationProtocol station(scenario, 1, nullptr, log);
  station.on_tick_close(close(0, 1, {0}, {5}, {{0, 1, {record(5, 1, 4928611496285437962ULL), record(6, 1, 0)}}}));
  CHECK(station.rejected() == 2);
  CHECK(station.fused_upto(0) == 0);
  msg::Uplink up_to_the_bound{0, 2, {record(5, 2, 50), record(6, 2, 51)}};  // 2 × 25 = 50
  up_to_the_bound.given_up = {1, 49};
  station.on_tick_close(close(0, 2, {0}, {5}, {up_to_the_bound}));
  CHECK(station.fused() == 1);
  CHECK(station.fused_upto(0) == 50);
  CHECK(station.rejected() == 3);
  msg::Uplink beyond{0, 3, {record(5, 3, 51)}};
  beyond.given_up = {52, 76};  // a given-up seq is held to the same bound: 3 × 25 = 75
  station.on_tick_close(close(0, 3, {0}, {5}, {beyond}));
  CHECK(station.rejected() == 4);
  CHECK(log.refusals == 1);
  CHECK(station.fused_upto(0) == 50);
  station.on_tick_close(episode_over(0, 4));
  REQUIRE(log.reports.size() == 1);
  CHECK(log.reports[0].acked == 50);
  CHECK(log.reports[0].given_up == 49);
  CHECK(log.reports[0].fused + log.reports[0].given_up == log.reports[0].acked);
}

TEST_CASE("the ground station fuses a UAV's records without a hole: one after a missing seq waits to come again",
          "[protocol][station]") {
  // Issue 40: in real time under datagram loss an uplink can be lost on the
  // way (overwritten in its writer's bounded history). The ground station
  // fused the next one, acknowledged past the lost records, and they were
  // never fused: 67,896 fused against an acknowledged sum of 68,060.
  const auto scenario = tiny();
  StationLog log;
  gs::StationProtocol station(scenario, 1, nullptr, log);
  station.on_tick_close(close(0, 1, {0}, {5}, {{0, 1, {record(5, 1, 1), record(6, 1, 2)}}}));
  station.on_tick_close(close(0, 2, {0}, {5}));  // step 2's uplink (seqs 3, 4) is lost; step 3's comes
  station.on_tick_close(close(0, 3, {0}, {5}, {{0, 3, {record(7, 3, 5), record(8, 3, 6)}}}));
  CHECK(station.fused() == 2);
  CHECK(station.fused_upto(0) == 2);
  CHECK(ack_of(log.claims_sent.back(), 0) == 2);  // not past the hole
  // The agent sends again what is not acknowledged: 3..6.
  station.on_tick_close(
      close(0, 4, {0}, {5}, {{0, 4, {record(9, 2, 3), record(10, 2, 4), record(7, 3, 5), record(8, 3, 6)}}}));
  CHECK(station.fused() == 6);
  CHECK(station.fused_upto(0) == 6);
  station.on_tick_close(episode_over(0, 5));
  REQUIRE(log.reports.size() == 1);
  const auto& r = log.reports[0];
  CHECK(r.out_of_sequence == 2);
  CHECK(r.duplicates == 0);
  CHECK(r.given_up == 0);
  CHECK(r.acked == r.fused);
}

TEST_CASE("the ground station steps over the seqs an uplink says were given up on board, and over nothing else",
          "[protocol][station]") {
  const auto scenario = tiny();
  StationLog log;
  gs::StationProtocol station(scenario, 1, nullptr, log);
  // Seqs 2 and 3 were dropped from a full buffer; 5 is missing on the way.
  msg::Uplink u{0, 2, {record(5, 1, 1), record(6, 2, 4), record(7, 2, 6)}};
  u.given_up = {2, 3};
  station.on_tick_close(close(0, 1, {0}, {5}));
  station.on_tick_close(close(0, 2, {0}, {5}, {u}));
  CHECK(station.fused() == 2);
  CHECK(station.fused_upto(0) == 4);
  // Given-up seqs ahead of the acknowledgement wait for it too: 5 comes, then 6, 7 (given up), 8.
  msg::Uplink later{0, 3, {record(8, 3, 5), record(7, 2, 6), record(9, 3, 8)}};
  later.given_up = {7, 7};
  station.on_tick_close(close(0, 3, {0}, {5}, {later}));
  CHECK(station.fused_upto(0) == 8);
  station.on_tick_close(episode_over(0, 4));
  REQUIRE(log.reports.size() == 1);
  const auto& r = log.reports[0];
  CHECK(r.fused == 5);  // 1, 4, 5, 6, 8
  CHECK(r.given_up == 3);  // 2, 3, 7
  CHECK(r.out_of_sequence == 1);  // 6, the first time
  CHECK(r.acked == r.fused + r.given_up);
}

TEST_CASE("the ground station refuses an uplink whose given-up seqs are not ascending [first, last] pairs",
          "[protocol][station]") {
  const auto scenario = tiny();
  for (const std::vector<std::uint64_t>& bad :
       {std::vector<std::uint64_t>{2}, {3, 2}, {0, 1}, {2, 3, 4, 5}, {5, 6, 2, 3}}) {
    StationLog log;
    gs::StationProtocol station(scenario, 1, nullptr, log);
    msg::Uplink u{0, 1, {record(5, 1, 1)}};
    u.given_up = bad;
    station.on_tick_close(close(0, 1, {0}, {5}, {u}));
    INFO("given up: " << bad.size() << " numbers, first " << bad[0]);
    CHECK(station.rejected() == 1);
    CHECK(station.fused() == 0);
    CHECK(log.refusals == 1);
  }
}

TEST_CASE("the ground station reports each episode once, also one that ended without its end",
          "[protocol][station]") {
  const auto scenario = tiny();
  StationLog log;
  gs::StationProtocol station(scenario, 3, nullptr, log);
  station.on_tick_close(close(0, 1, {0}, {5}, {{0, 1, {record(5, 1, 1)}}}));
  station.on_tick_close(episode_over(0, 2));
  station.on_tick_close(episode_over(0, 2));  // re-sent: reported once
  REQUIRE(log.reports.size() == 1);
  CHECK(log.reports[0].episode == 0);
  CHECK(log.reports[0].fused == 1);
  CHECK(log.reports[0].acked == 1);
  station.on_tick_close(close(1, 1, {0}, {5}));
  station.on_tick_close(close(2, 1, {0}, {5}));  // episode 1's end was lost
  REQUIRE(log.reports.size() == 2);
  CHECK(log.reports[1].episode == 1);
  CHECK_FALSE(station.finished());
  station.on_tick_close(episode_over(2, 2));
  CHECK(station.finished());
}

TEST_CASE("a ground station rebuilt on the journal of a dead one goes on as if it had not died",
          "[protocol][station][journal]") {
  const auto scenario = tiny();
  const auto path = std::filesystem::temp_directory_path() / "swarm_protocol_journal.bin";
  std::filesystem::remove(path);
  std::vector<msg::TickClose> ticks;
  for (int t = 1; t <= 6; ++t)
    ticks.push_back(close(0, t, {0, 1}, {5, 20 + t},
                          {{0, t, {record(5 + t, t, static_cast<std::uint64_t>(t))}},
                           {1, t, {record(30 + t, t, static_cast<std::uint64_t>(t), 0.3, 0.4)}}}));
  StationLog whole;
  gs::StationProtocol uninterrupted(scenario, 1, nullptr, whole);
  for (const auto& c : ticks) uninterrupted.on_tick_close(c);

  StationLog first_life, second_life;
  {
    gs::Journal journal(path.string());
    gs::StationProtocol dies(scenario, 1, &journal, first_life);
    for (int i = 0; i < 4; ++i) dies.on_tick_close(ticks[i]);
  }  // killed after step 4
  gs::Journal journal(path.string());
  gs::StationProtocol restarted(scenario, 1, &journal, second_life);
  CHECK(restarted.tick() == 4);
  CHECK(second_life.claims_sent.empty());  // replaying sends nothing
  restarted.resume();                      // the simulator can hear it: step 4 answered again
  REQUIRE(second_life.claims_sent.size() == 1);
  CHECK(second_life.claims_sent[0].t == 4);
  CHECK(second_life.claims_sent[0].acks.size() == first_life.claims_sent.back().acks.size());
  restarted.on_tick_close(ticks[3]);  // the simulator re-sends the open tick: answered, not fused twice
  for (int i = 4; i < 6; ++i) restarted.on_tick_close(ticks[i]);
  CHECK(restarted.ground().map().digest() == uninterrupted.ground().map().digest());
  CHECK(restarted.fused() == uninterrupted.fused());
  CHECK(restarted.duplicates() == 0);
  std::filesystem::remove(path);
}

TEST_CASE("a ground station rebuilt on the journal of an episode's end reports it again and stays for the rest",
          "[protocol][station][journal]") {
  const auto scenario = tiny();
  const auto path = std::filesystem::temp_directory_path() / "swarm_protocol_journal_end.bin";
  std::filesystem::remove(path);
  StationLog first_life, second_life;
  {
    gs::Journal journal(path.string());
    gs::StationProtocol dies(scenario, 2, &journal, first_life);
    dies.on_tick_close(close(0, 1, {0}, {5}, {{0, 1, {record(5, 1, 1)}}}));
    dies.on_tick_close(episode_over(0, 2));
    REQUIRE(first_life.reports.size() == 1);
  }  // killed between episode 0's end and episode 1's first tick
  gs::Journal journal(path.string());
  gs::StationProtocol restarted(scenario, 2, &journal, second_life);
  restarted.resume();  // its report may have died with it: sent again
  REQUIRE(second_life.reports.size() == 1);
  CHECK(second_life.reports[0].episode == 0);
  CHECK_FALSE(restarted.finished());  // episode 1 is still to come
  restarted.resume();                 // and again: still one episode finished
  CHECK_FALSE(restarted.finished());
  restarted.on_tick_close(close(1, 1, {0}, {5}));
  REQUIRE(second_life.claims_sent.size() == 3);  // episode 0's last tick answered again twice, then this one
  CHECK(second_life.claims_sent.back().episode == 1);
  CHECK(second_life.claims_sent.back().t == 1);
  CHECK_FALSE(restarted.finished());
  restarted.on_tick_close(episode_over(1, 2));
  CHECK(restarted.finished());
  std::filesystem::remove(path);
}

namespace {

// What the agent sent, in order.
struct AgentLog final : agents::AgentOutbox {
  std::vector<msg::Uplink> uplinks;
  std::vector<std::pair<int, int>> actions;  // (uav, t)
  std::vector<agents::AgentReport> reports;
  std::vector<std::pair<int, std::uint64_t>> updates;  // (t, replica digest)
  int refusals = 0;
  void uplink(const msg::Uplink& u) override { uplinks.push_back(u); }
  void episode_started(int, std::uint64_t) override {}
  void act(int uav, int t, const agents::ObservationView&) override { actions.push_back({uav, t}); }
  void report(const agents::AgentReport& r) override { reports.push_back(r); }
  void replica_updated(int, int t, int, const evidence::BeliefMap& replica) override { updates.push_back({t, replica.digest()}); }
  void refused(const char*, int) override { ++refusals; }
};

msg::EpisodeStart start(const core::Scenario& s, int episode) {
  return {episode, 42, std::vector<std::uint8_t>(static_cast<std::size_t>(s.grid_size * s.grid_size), 0),
          std::vector<std::int32_t>(static_cast<std::size_t>(s.uav_count), 0)};
}

msg::SensorFrame frame(int t, bool linked, std::vector<evidence::EvidenceRecord> readings = {}, std::uint64_t acked = 0,
                       int episode = 0) {
  return {episode, 0, t, 13, linked, acked, std::move(readings)};
}

// A step's downlink to UAV 0 and the map's change that comes with it (on
// its own topic, once for every UAV it reaches).
struct Down {
  msg::Downlink downlink;
  msg::MapDelta delta;
};

Down downlink(int t, std::vector<msg::StoredCell> changed, std::uint64_t acked = 0, bool snapshot = false,
              bool done = false) {
  Down d;
  d.downlink.t = t;
  d.downlink.has_ack = true;
  d.downlink.acked = acked;
  d.downlink.has_delta = true;
  d.downlink.snapshot = snapshot;
  d.downlink.done = done;
  d.delta.t = t;
  d.delta.ageing = {0.99, 0.99};
  d.delta.recipients = {0};
  d.delta.changed = std::move(changed);
  return d;
}

// An agent hosting UAV 0 of the tiny scenario (or another), in episode 0, having acted in step 1.
struct Rig {
  core::Scenario scenario;
  AgentLog log;
  agents::AgentProtocol agent{scenario, 2, 0, 1, log};
  Rig() : Rig(tiny()) {}
  explicit Rig(core::Scenario s) : scenario(std::move(s)) {
    agent.on_start(start(scenario, 0));
    agent.settle();
  }
  void pump() {
    agent.advance(0);
    agent.settle();
  }
  void deliver(const Down& d) {
    agent.on_map_delta(d.delta);
    agent.on_downlink(0, d.downlink);
  }
  evidence::BeliefMap fresh_map() const {
    return evidence::BeliefMap(scenario.grid_size * scenario.grid_size, evidence::observed_model(scenario));
  }
};

}  // namespace

TEST_CASE("an agent applies a downlink overtaken by the next frame", "[protocol][agent]") {
  // Item 7: a downlink overtaken by the next frame (different writers: no
  // ordering) was erased without being applied.
  Rig rig;
  REQUIRE(rig.log.actions == std::vector<std::pair<int, int>>{{0, 1}});
  rig.agent.on_frame(0, frame(1, true));
  rig.agent.on_frame(0, frame(2, true));  // a slow agent: step 2's frame before step 1's downlink
  rig.pump();
  rig.deliver(downlink(1, {{3, 0.5, 0.25}}));
  rig.deliver(downlink(2, {{4, 0.125, 0.5}}));
  rig.pump();
  auto expected = rig.fresh_map();
  expected.set_stored(3, 0.5, 0.25);
  expected.decay(0.99);
  expected.set_stored(4, 0.125, 0.5);
  expected.decay(0.99);
  CHECK(rig.agent.replica(0).digest() == expected.digest());
  REQUIRE(rig.log.updates.size() == 2);
  CHECK(rig.log.updates[0].first == 1);
  CHECK(rig.log.updates[1].first == 2);
}

TEST_CASE("an agent keeps a snapshot that comes before its step's frame", "[protocol][agent]") {
  // Item 7: snapshots were kept only when their step equalled the step
  // awaited; one that came first was dropped, and the next delta went onto a
  // stale replica, wrong until the UAV next re-entered coverage.
  Rig rig;
  rig.agent.on_frame(0, frame(1, false));  // in a blocked zone
  rig.deliver(downlink(1, {{3, 0.5, 0.25}}));
  rig.pump();
  msg::Snapshot snapshot{0, 2, {0}, 0, {0.5, 0.25}, {2.0, 4.0}, {{17, 0.75, 0.125}}};
  rig.agent.on_snapshot(snapshot);  // back in range: the whole map, before the frame
  rig.pump();
  rig.agent.on_frame(0, frame(2, true));
  rig.deliver(downlink(2, {}, 0, true));
  rig.pump();
  auto expected = rig.fresh_map();
  expected.set_stored(17, 0.75, 0.125);
  expected.set_scales({0.5, 0.25}, {2.0, 4.0});
  CHECK(rig.agent.replica(0).digest() == expected.digest());
  // Step 3's delta lands on the snapshot.
  rig.agent.on_frame(0, frame(3, true));
  rig.deliver(downlink(3, {{5, 0.25, 0.25}}));
  rig.pump();
  expected.set_stored(5, 0.25, 0.25);
  expected.decay(0.99);
  CHECK(rig.agent.replica(0).digest() == expected.digest());
}

TEST_CASE("an agent applies a duplicated downlink once and skips a lost one, counting it", "[protocol][agent]") {
  Rig rig;
  rig.agent.on_frame(0, frame(1, true));
  rig.deliver(downlink(1, {{3, 0.5, 0.25}}));
  rig.deliver(downlink(1, {{3, 0.5, 0.25}}));
  rig.pump();
  rig.deliver(downlink(1, {{3, 0.5, 0.25}}));  // after it was applied
  rig.pump();
  auto expected = rig.fresh_map();
  expected.set_stored(3, 0.5, 0.25);
  expected.decay(0.99);
  CHECK(rig.agent.replica(0).digest() == expected.digest());  // decayed once, not three times
  // Step 2's downlink is lost; step 3's comes.
  rig.agent.on_frame(0, frame(2, true));
  rig.pump();
  rig.agent.on_frame(0, frame(3, true));
  rig.deliver(downlink(3, {{4, 0.25, 0.5}}, 0, false, true));
  rig.pump();
  expected.set_stored(4, 0.25, 0.5);
  expected.decay(0.99);
  CHECK(rig.agent.replica(0).digest() == expected.digest());
  REQUIRE(rig.log.reports.size() == 1);  // step 3 ended the episode
  CHECK(rig.log.reports[0].lost_downlinks == 1);
}

TEST_CASE("hosted UAVs whose replicas are whole share one; one left behind gets its own until its snapshot", "[protocol][agent]") {
  // Issue 40, item 6: a step's change is applied once a process, not once a
  // UAV; a UAV that does not take it (blocked) keeps the map it had, and a
  // snapshot that brings it back makes it share again, every replica still
  // the map it must be, bit for bit.
  auto scenario = tiny();
  scenario.uav_count = 3;
  AgentLog log;
  agents::AgentProtocol agent(scenario, 2, 0, 3, log);
  agent.on_start(start(scenario, 0));
  agent.settle();
  CHECK(agent.distinct_replicas() == 1);
  const auto step = [&](int t, const Down& d, const std::vector<bool>& linked) {
    for (int i = 0; i < 3; ++i) {
      auto f = frame(t, linked[static_cast<std::size_t>(i)]);
      f.uav = i;
      agent.on_frame(i, f);
      msg::Downlink down = d.downlink;
      down.uav = i;
      if (!linked[static_cast<std::size_t>(i)]) down.has_delta = false;
      agent.on_downlink(i, down);
    }
    agent.on_map_delta(d.delta);
    for (int i = 0; i < 3; ++i) agent.advance(i);
    agent.settle();
  };
  auto map = evidence::BeliefMap(scenario.grid_size * scenario.grid_size, evidence::observed_model(scenario));
  step(1, downlink(1, {{3, 0.5, 0.25}}), {true, true, true});
  map.set_stored(3, 0.5, 0.25);
  map.decay(0.99);
  const auto after_1 = map.digest();
  CHECK(agent.distinct_replicas() == 1);
  for (int i = 0; i < 3; ++i) CHECK(agent.replica(i).digest() == after_1);

  step(2, downlink(2, {{4, 0.125, 0.5}}), {true, true, false});  // UAV 2 in a blocked zone
  map.set_stored(4, 0.125, 0.5);
  map.decay(0.99);
  CHECK(agent.distinct_replicas() == 2);
  CHECK(agent.replica(0).digest() == map.digest());
  CHECK(agent.replica(1).digest() == map.digest());
  CHECK(agent.replica(2).digest() == after_1);

  // Step 3: UAV 2 is back and takes a snapshot of what changed after step 1;
  // the others take step 3's change.
  Down d3 = downlink(3, {{5, 0.25, 0.25}});
  map.set_stored(5, 0.25, 0.25);
  map.decay(0.99);
  msg::Snapshot snapshot{0, 3, {2}, 1, map.scale(), map.inverse_scale(),
                         {{4, map.stored_t(4), map.stored_n(4)}, {5, map.stored_t(5), map.stored_n(5)}}};
  agent.on_snapshot(snapshot);
  for (int i = 0; i < 3; ++i) {
    auto f = frame(3, true);
    f.uav = i;
    agent.on_frame(i, f);
    msg::Downlink down = d3.downlink;
    down.uav = i;
    if (i == 2) down.snapshot = true, down.has_delta = false;
    agent.on_downlink(i, down);
  }
  agent.on_map_delta(d3.delta);
  for (int i = 0; i < 3; ++i) agent.advance(i);
  agent.settle();
  for (int i = 0; i < 3; ++i) CHECK(agent.replica(i).digest() == map.digest());
  CHECK(agent.distinct_replicas() == 1);
  CHECK(agent.rejected() == 0);
}

TEST_CASE("an agent takes a step's map change once for the UAVs it hosts, and only those its downlink says", "[protocol][agent]") {
  // Issue 28: the delta comes once for every UAV the channel reaches, not in
  // each UAV's downlink; the simulator still decides who hears it.
  const auto scenario = tiny();
  AgentLog log;
  agents::AgentProtocol agent(scenario, 2, 0, 2, log);
  agent.on_start(start(scenario, 0));
  agent.settle();
  auto linked = frame(1, true), blocked = frame(1, false);
  blocked.uav = 1;
  agent.on_frame(0, linked);
  agent.on_frame(1, blocked);
  Down d = downlink(1, {{3, 0.5, 0.25}});
  msg::Downlink for_blocked = d.downlink;
  for_blocked.uav = 1;
  for_blocked.has_ack = for_blocked.has_delta = false;
  agent.on_downlink(0, d.downlink);
  agent.on_downlink(1, for_blocked);
  for (int i = 0; i < 2; ++i) agent.advance(i);
  agent.settle();
  // UAV 0 waits for the delta its downlink announces; UAV 1 goes on without it.
  CHECK(log.actions == std::vector<std::pair<int, int>>{{0, 1}, {1, 1}, {1, 2}});
  agent.on_map_delta(d.delta);
  for (int i = 0; i < 2; ++i) agent.advance(i);
  agent.settle();
  CHECK(log.actions.back() == std::pair<int, int>{0, 2});
  auto expected = evidence::BeliefMap(scenario.grid_size * scenario.grid_size, evidence::observed_model(scenario));
  const auto fresh = expected.digest();
  expected.set_stored(3, 0.5, 0.25);
  expected.decay(0.99);
  CHECK(agent.replica(0).digest() == expected.digest());
  CHECK(agent.replica(1).digest() == fresh);  // blocked: nothing applied
  REQUIRE(log.updates.size() == 1);
  CHECK(agent.rejected() == 0);
  // An entry naming a UAV this process does not host is another process's: skipped.
  CHECK(agent.index_of(2) == -1);
  CHECK(agent.index_of(1) == 1);
  CHECK(agent.rejected() == 0);
}

TEST_CASE("an agent's uplink says up to which step its replica holds the map, and a snapshot starts from there",
          "[protocol][agent]") {
  Rig rig;
  rig.agent.on_frame(0, frame(1, true));
  rig.deliver(downlink(1, {{3, 0.5, 0.25}}));
  rig.pump();
  rig.agent.on_frame(0, frame(2, false));  // blocked: step 2's change is not for it
  Down blocked = downlink(2, {{4, 0.25, 0.25}});
  blocked.downlink.has_ack = blocked.downlink.has_delta = false;
  rig.agent.on_downlink(0, blocked.downlink);
  rig.pump();
  rig.agent.on_frame(0, frame(3, true));  // back in range
  rig.pump();
  REQUIRE(rig.log.uplinks.size() == 2);
  CHECK(rig.log.uplinks[0].synced == 0);
  CHECK(rig.log.uplinks[1].synced == 1);  // steps 2's change missed
  // A snapshot from a later step than the replica holds cannot be taken: counted, not applied.
  rig.agent.on_snapshot({0, 3, {0}, 2, {0.98, 0.98}, {1 / 0.98, 1 / 0.98}, {{4, 0.25, 0.25}}});
  rig.agent.on_downlink(0, downlink(3, {}, 0, true).downlink);
  rig.pump();
  CHECK(rig.log.updates.size() == 1);  // step 1's delta only
  // Step 4's snapshot from step 1 is: the replica is then the map.
  rig.agent.on_frame(0, frame(4, true));
  rig.agent.on_snapshot({0, 4, {0}, 1, {0.5, 0.5}, {2.0, 2.0}, {{4, 0.25, 0.25}, {6, 0.125, 0.5}}});
  rig.agent.on_downlink(0, downlink(4, {}, 0, true).downlink);
  rig.pump();
  auto expected = rig.fresh_map();
  expected.set_stored(3, 0.5, 0.25);
  expected.set_stored(4, 0.25, 0.25);
  expected.set_stored(6, 0.125, 0.5);
  expected.set_scales({0.5, 0.5}, {2.0, 2.0});
  CHECK(rig.agent.replica(0).digest() == expected.digest());
  rig.agent.on_frame(0, frame(5, true));
  rig.pump();
  CHECK(rig.log.uplinks.back().synced == 4);
}

TEST_CASE("an agent counts a lost map change and goes on", "[protocol][agent]") {
  Rig rig;
  rig.agent.on_frame(0, frame(1, true));
  rig.agent.on_downlink(0, downlink(1, {{3, 0.5, 0.25}}).downlink);  // step 1's delta is lost ...
  rig.pump();
  CHECK(rig.log.actions.size() == 1);  // ... but not known lost yet: the UAV waits
  rig.agent.on_frame(0, frame(2, true));
  rig.deliver(downlink(2, {{4, 0.25, 0.5}}, 0, false, true));  // ... until step 2's comes
  rig.pump();
  auto expected = rig.fresh_map();
  expected.set_stored(4, 0.25, 0.5);
  expected.decay(0.99);
  CHECK(rig.agent.replica(0).digest() == expected.digest());
  REQUIRE(rig.log.reports.size() == 1);
  CHECK(rig.log.reports[0].lost_downlinks == 1);
}

TEST_CASE("an agent buffers evidence without a link, sends it with the next uplink and drops what is acknowledged",
          "[protocol][agent]") {
  Rig rig;
  rig.agent.on_frame(0, frame(1, false, {record(3, 1, 0), record(4, 1, 0)}));
  rig.deliver(downlink(1, {}));
  rig.pump();
  CHECK(rig.log.uplinks.empty());
  CHECK(rig.agent.agent(0).pending().size() == 2);
  rig.agent.on_frame(0, frame(2, true, {record(5, 2, 0)}));
  rig.pump();
  REQUIRE(rig.log.uplinks.size() == 1);
  const auto& u = rig.log.uplinks[0];
  REQUIRE(u.records.size() == 3);
  CHECK(u.records[0].seq == 1);  // buffered first, oldest first, then this step's
  CHECK(u.records[1].seq == 2);
  CHECK(u.records[2].seq == 3);
  CHECK(u.records[2].cell == 5);
  rig.deliver(downlink(2, {}, 3));
  rig.pump();
  CHECK(rig.agent.agent(0).pending().size() == 0);
  CHECK(rig.agent.agent(0).records_buffered() == 2);
}

TEST_CASE("an agent holds an uplink no acknowledgement covered and resends it", "[protocol][agent]") {
  Rig rig;
  rig.agent.on_frame(0, frame(1, true, {record(3, 1, 0)}));
  rig.deliver(downlink(1, {}, 0));  // real time: the uplink came late, not acknowledged
  rig.pump();
  rig.agent.on_frame(0, frame(2, true, {record(4, 2, 0)}));
  rig.pump();
  REQUIRE(rig.log.uplinks.size() == 2);
  REQUIRE(rig.log.uplinks[1].records.size() == 2);
  CHECK(rig.log.uplinks[1].records[0].seq == 1);  // step 1's, again
  CHECK(rig.log.uplinks[1].records[1].seq == 2);
  rig.deliver(downlink(2, {}, 2));
  rig.pump();
  CHECK(rig.agent.agent(0).pending().size() == 0);
}

TEST_CASE("with latency an agent keeps sent records in flight and resends only the overdue", "[protocol][agent][channel]") {
  core::Scenario scenario = tiny();
  scenario.link.latency = 2;
  Rig rig(scenario);
  rig.agent.on_frame(0, frame(1, true, {record(3, 1, 0)}));
  rig.deliver(downlink(1, {}, 0));  // on its way: arrives at step 3
  rig.pump();
  rig.agent.on_frame(0, frame(2, true, {record(4, 2, 0)}));
  rig.deliver(downlink(2, {}, 0));
  rig.pump();
  rig.agent.on_frame(0, frame(3, true, {record(5, 3, 0)}));
  rig.pump();
  REQUIRE(rig.log.uplinks.size() == 3);
  CHECK(rig.log.uplinks[1].records.size() == 1);  // step 1's record is not sent again while in flight
  CHECK(rig.log.uplinks[1].records[0].seq == 2);
  CHECK(rig.log.uplinks[2].records[0].seq == 3);
  CHECK(rig.agent.agent(0).records_resent() == 0);
  // Step 3's acknowledgement should cover step 1's record (sent 2 steps before) and does not:
  // it is overdue, goes back on board in front, and is sent first at step 4.
  rig.deliver(downlink(3, {}, 0));
  rig.pump();
  rig.agent.on_frame(0, frame(4, true, {record(6, 4, 0)}));
  rig.pump();
  REQUIRE(rig.log.uplinks.size() == 4);
  REQUIRE(rig.log.uplinks[3].records.size() == 2);
  CHECK(rig.log.uplinks[3].records[0].seq == 1);
  CHECK(rig.log.uplinks[3].records[1].seq == 4);
  CHECK(rig.agent.agent(0).records_resent() == 1);
  CHECK(rig.agent.agent(0).records_buffered() == 1);
}

TEST_CASE("an agent sends at most the uplink budget, oldest first, and keeps the rest on board", "[protocol][agent][channel]") {
  core::Scenario scenario = tiny();
  scenario.link.uplink_budget = 2;
  Rig rig(scenario);
  rig.agent.on_frame(0, frame(1, true, {record(3, 1, 0), record(4, 1, 0), record(5, 1, 0)}));
  rig.pump();
  REQUIRE(rig.log.uplinks.size() == 1);
  REQUIRE(rig.log.uplinks[0].records.size() == 2);
  CHECK(rig.log.uplinks[0].records[1].seq == 2);
  CHECK(rig.agent.agent(0).pending().size() == 1);  // seq 3, kept on board
  rig.deliver(downlink(1, {}, 2));
  rig.pump();
  rig.agent.on_frame(0, frame(2, true, {record(6, 2, 0), record(7, 2, 0)}));
  rig.pump();
  REQUIRE(rig.log.uplinks.size() == 2);
  REQUIRE(rig.log.uplinks[1].records.size() == 2);
  CHECK(rig.log.uplinks[1].records[0].seq == 3);  // the one kept, then this step's first
  CHECK(rig.log.uplinks[1].records[1].seq == 4);
  CHECK(rig.agent.agent(0).pending().size() == 1);
  CHECK(rig.agent.agent(0).records_buffered() == 2);
}

TEST_CASE("a restarted agent numbers its records after what the ground station has fused", "[protocol][agent]") {
  Rig rig;
  rig.agent.on_frame(0, frame(1, true, {record(3, 1, 0)}, 57));
  rig.pump();
  REQUIRE(rig.log.uplinks.size() == 1);
  CHECK(rig.log.uplinks[0].records[0].seq == 58);
}

TEST_CASE("an agent refuses bad frames, downlinks, snapshots and starts, and counts them", "[protocol][agent]") {
  Rig rig;
  rig.agent.on_frame(0, frame(1, true, {record(144, 1, 0)}));          // a reading off the grid
  rig.agent.on_frame(0, frame(1, true, {record(3, 1, 0, 0.9, 0.9)}));  // not a mass
  rig.deliver(downlink(1, {{-1, 0.5, 0.25}}));
  rig.agent.on_snapshot({0, 2, {0}, 0, {1.0, 1.0}, {1.0, 1.0}, {{144, 0.5, 0.25}}});  // a cell off the grid
  auto bad_start = start(rig.scenario, 1);
  bad_start.start_cells[1] = 1 << 30;
  rig.agent.on_start(bad_start);
  rig.agent.on_start(start(rig.scenario, 2));  // the run has episodes 0 and 1
  CHECK(rig.log.refusals == 6);
  CHECK(rig.agent.rejected() == 6);
  rig.pump();
  CHECK(rig.log.uplinks.empty());
}

TEST_CASE("an agent refuses a step past the horizon and skips lost downlinks at once", "[protocol][agent][fuzz]") {
  // Found by fuzz/fuzz_messages.cpp: a frame of step 2147483647 made the
  // replica's catch-up skip two billion lost downlinks one at a time.
  Rig rig;
  rig.agent.on_frame(0, frame(INT_MAX, true));
  rig.agent.on_downlink(0, downlink(INT_MAX, {}).downlink);
  rig.agent.on_map_delta(downlink(INT_MAX, {}).delta);
  rig.agent.on_snapshot({0, rig.scenario.horizon + 1, {0}, 0, {1.0, 1.0}, {1.0, 1.0}, {}});
  CHECK(rig.agent.rejected() == 4);
  // Steps 1..5 of 6 lost: skipped together, counted one each.
  for (int t = 1; t <= 6; ++t) rig.agent.on_frame(0, frame(t, true));
  rig.deliver(downlink(6, {}, 0, false, true));
  rig.pump();
  REQUIRE(rig.log.reports.size() == 1);
  CHECK(rig.log.reports[0].lost_downlinks == 5);
}

TEST_CASE("an agent finishes an episode on board before it takes the next one's frames", "[protocol][agent]") {
  Rig rig;
  rig.agent.on_frame(0, frame(1, true));
  rig.agent.on_frame(0, frame(1, true, {}, 0, 1));  // episode 1's first frame, early
  rig.agent.on_start(start(rig.scenario, 1));
  rig.pump();
  // Episode 0's last downlink is lost: the next episode's frame, with its start
  // known, ends episode 0 on board.
  REQUIRE(rig.log.reports.size() == 1);
  CHECK(rig.log.reports[0].episode == 0);
  CHECK(rig.agent.episode() == 1);
  rig.pump();  // episode 1's frame is taken now
  REQUIRE(rig.log.uplinks.size() == 2);
  CHECK(rig.log.uplinks[1].episode == 1);
  CHECK(rig.log.uplinks[1].t == 1);
}

// ---------------------------------------------------------------------------
// The simulator's side.

#include "sim/sim_protocol.hpp"

namespace {

msg::Sender process(std::uint8_t id) {
  msg::Sender s{};
  s[0] = id;
  return s;
}

// What the simulator sent, and whom its writers reach.
struct SimLog final : sim::SimOutbox {
  std::vector<msg::EpisodeStart> starts;
  std::vector<msg::SensorFrame> frames;
  std::vector<msg::TickClose> closes;
  std::vector<msg::Downlink> downlinks;
  std::vector<msg::MapDelta> deltas;
  std::vector<std::string> notes;
  std::set<std::pair<int, msg::Sender>> agents_reached;
  std::set<msg::Sender> grounds_reached;
  void episode_start(const msg::EpisodeStart& s) override { starts.push_back(s); }
  void frame(const msg::SensorFrame& f) override { frames.push_back(f); }
  void tick_close(const msg::TickClose& c) override { closes.push_back(c); }
  void downlink(const msg::Downlink& d) override { downlinks.push_back(d); }
  void map_delta(const msg::MapDelta& d) override { deltas.push_back(d); }
  bool reaches_agent(int uav, const msg::Sender& p) const override { return agents_reached.count({uav, p}) > 0; }
  bool reaches_ground(const msg::Sender& p) const override { return grounds_reached.count(p) > 0; }
  void note(const std::string& event) override { notes.push_back(event); }
};

const msg::Sender kGround = process(1), kAgent = process(2), kOther = process(3);

// A simulator of the tiny scenario without blocked zones (every UAV linked),
// joined by one ground station and one agent hosting both UAVs.
struct SimRig {
  core::Scenario scenario = core::load_scenario_file(SWARM_SOURCE_DIR "/scenarios/tiny.yaml", {"zones.count=0"});
  SimLog log;
  sim::Clock::time_point now = sim::Clock::now();
  sim::SimProtocol sim;
  explicit SimRig(bool realtime = false) : sim(scenario, std::chrono::milliseconds(2000), realtime, log) {
    log.grounds_reached.insert(kGround);
    log.agents_reached.insert({{0, kAgent}, {1, kAgent}});
    sim.on_join_hello({msg::kGroundStationRole, 0, 0, 10}, kGround);
    sim.on_join_hello({msg::kAgentRole, 0, 2, 11}, kAgent);
    REQUIRE(sim.joined());
    sim.start_episode(0, 7);
  }
  // Everything up to the close of the next step, every message from its host.
  void act_and_relay(std::vector<msg::Uplink> uplinks = {}) {
    sim.begin_actions(now);
    const int t = sim.step_now();
    for (int k = 0; k < 2; ++k) sim.on_action({0, k, t, core::kEast}, kAgent, now);
    sim.end_actions(now);
    sim.step();
    if (uplinks.empty())
      for (int k = 0; k < 2; ++k) uplinks.push_back({k, t, {}, 0});
    for (const auto& u : uplinks) sim.on_uplink(u, kAgent);
    sim.end_relay();
    sim.close_tick();
  }
  msg::Claims claims(std::vector<msg::Ack> acks) const { return {0, sim.step_now(), 0, 0, 0, {}, std::move(acks), {1.0, 1.0}, {}, {}}; }
};

}  // namespace

TEST_CASE("the simulator clamps a hello's UAV range, whatever it says", "[protocol][sim]") {
  // Item 7: a hello's range was not clamped: overflow, or a huge loop on a bad message.
  SimRig rig;
  CHECK(rig.sim.hosted_uavs({msg::kAgentRole, INT_MAX - 1, INT_MAX, 0}).empty());
  CHECK(rig.sim.hosted_uavs({msg::kAgentRole, INT_MIN, INT_MAX, 0}).empty());
  CHECK(rig.sim.hosted_uavs({msg::kAgentRole, -5, 7, 0}) == std::vector<int>{0, 1});
  CHECK(rig.sim.hosted_uavs({msg::kAgentRole, 1, INT_MAX, 0}) == std::vector<int>{1});
  CHECK(rig.sim.hosted_uavs({msg::kAgentRole, 0, -3, 0}).empty());
}

TEST_CASE("the simulator joins only processes its writers reach", "[protocol][sim]") {
  const auto scenario = core::load_scenario_file(SWARM_SOURCE_DIR "/scenarios/tiny.yaml");
  SimLog log;
  sim::SimProtocol sim(scenario, std::chrono::milliseconds(2000), false, log);
  sim.on_join_hello({msg::kGroundStationRole, 0, 0, 1}, kGround);
  sim.on_join_hello({msg::kAgentRole, 0, 2, 2}, kOther);  // a foreign participant: never matched
  sim.on_join_hello({msg::kAgentRole, 0, 1, 3}, kAgent);
  sim.on_join_hello({msg::kAgentRole, 1, 1, 4}, std::nullopt);  // its writer already gone
  log.grounds_reached.insert(kGround);
  log.agents_reached.insert({0, kAgent});
  CHECK_FALSE(sim.joined());  // nobody for UAV 1 that can hear us
  sim.on_join_hello({msg::kAgentRole, 1, 1, 5}, kAgent);
  log.agents_reached.insert({1, kAgent});
  CHECK(sim.joined());
}

TEST_CASE("the simulator takes actions and uplinks only from their UAV's host", "[protocol][sim]") {
  SimRig rig;
  rig.sim.begin_actions(rig.now);
  rig.sim.on_action({0, 0, 1, core::kNorth}, kOther, rig.now);  // a second agent for UAV 0: ignored
  CHECK_FALSE(rig.sim.actions_complete());
  rig.sim.on_action({0, 0, 1, core::kEast}, kAgent, rig.now);
  rig.sim.on_action({0, 1, 1, 99}, kAgent, rig.now);  // no such move: it stays
  CHECK(rig.sim.actions_complete());
  rig.sim.end_actions(rig.now);
  rig.sim.step();
  REQUIRE(rig.log.frames.size() == 2);
  rig.sim.on_uplink({0, 1, {record(5, 1, 1)}, 0}, kOther);
  rig.sim.on_uplink({0, 1, {record(6, 1, 1)}, 0}, kAgent);
  rig.sim.on_uplink({1, 1, {}, 0}, kAgent);
  CHECK(rig.sim.uplinks_complete());
  rig.sim.end_relay();
  rig.sim.close_tick();
  REQUIRE(rig.log.closes.size() == 1);
  REQUIRE(rig.log.closes[0].uplinks.size() == 2);
  CHECK(rig.log.closes[0].uplinks[0].records[0].cell == 6);
  rig.sim.on_claims(rig.claims({{0, 1}, {1, 0}}));
  rig.sim.finish_step();
  const auto report = rig.sim.episode_report();
  CHECK(report.ignored_actions == 1);
  CHECK(report.ignored_uplinks == 1);
}

TEST_CASE("the simulator gives an episode's uplink storage back when the next episode starts", "[protocol][sim]") {
  // Kept from episode to episode, each uplink slot stayed at the largest
  // uplink it had held, and in real time the simulator's resident size crept
  // up for minutes (BENCHMARKS.md, the soak).
#ifdef SWARM_ASAN
  SUCCEED("glibc's heap figures (mallinfo2) do not see ASan's allocator");
#else
  const auto in_use = [] {
    const struct mallinfo2 m = mallinfo2();
    return static_cast<long long>(m.uordblks + m.hblkhd);
  };
  SimRig rig;
  msg::Uplink large{0, 1, std::vector<evidence::EvidenceRecord>(50000, record(5, 1, 1)), 0};
  rig.act_and_relay({large, {1, 1, {}, 0}});
  REQUIRE(rig.log.closes.at(0).uplinks.at(0).records.size() == 50000);
  large = {};
  std::vector<msg::TickClose>().swap(rig.log.closes);  // only the simulator's own copy is left
  const long long before = in_use();
  rig.sim.start_episode(1, 8);
  const long long freed = before - in_use();
  CHECK(freed >= static_cast<long long>(50000 * sizeof(evidence::EvidenceRecord)));
#endif
}

TEST_CASE("the simulator forwards every acknowledgement the ground station gives, linked or not", "[protocol][sim]") {
  SimRig rig;
  rig.act_and_relay();
  rig.sim.on_claims(rig.claims({{0, 4}, {1, 9}}));
  CHECK(rig.sim.claims_complete());
  rig.sim.finish_step();
  REQUIRE(rig.log.downlinks.size() == 2);
  CHECK(rig.log.downlinks[1].acked == 9);
  rig.act_and_relay();
  CHECK(rig.log.frames.back().acked == 9);  // a restarted agent numbers from here
  CHECK(rig.sim.acked()[0] == 4);
}

TEST_CASE("the simulator sends the map's change once a step, for the live UAVs the channel reaches", "[protocol][sim]") {
  SimRig rig;
  rig.act_and_relay();
  auto claims = rig.claims({{0, 0}, {1, 0}});
  claims.changed = {{3, 0.5, 0.25}, {9, 0.125, 0.5}};
  rig.sim.on_claims(claims);
  rig.sim.finish_step();
  REQUIRE(rig.log.deltas.size() == 1);
  CHECK(rig.log.deltas[0].recipients == std::vector<std::int32_t>{0, 1});
  CHECK(rig.log.deltas[0].changed.size() == 2);
  CHECK(rig.log.deltas[0].changed[1].cell == 9);
  REQUIRE(rig.log.downlinks.size() == 2);
  CHECK((rig.log.downlinks[0].has_delta && rig.log.downlinks[1].has_delta));
  // Step 2: UAV 1 sends no action and is lost; the delta is for UAV 0 alone.
  rig.sim.begin_actions(rig.now);
  rig.sim.on_action({0, 0, 2, core::kEast}, kAgent, rig.now);
  rig.sim.end_actions(rig.now);
  rig.sim.step();
  rig.sim.on_uplink({0, 2, {}, 0}, kAgent);
  rig.sim.end_relay();
  rig.sim.close_tick();
  CHECK_FALSE(rig.sim.on_snapshot(0, 1));  // a stale snapshot is not relayed
  CHECK(rig.sim.on_snapshot(0, 2));
  CHECK_FALSE(rig.sim.on_snapshot(0, 2));  // nor a second one for the step (a ground station answering again)
  rig.sim.on_claims(rig.claims({{0, 0}, {1, 0}}));
  rig.sim.finish_step();
  REQUIRE(rig.log.deltas.size() == 2);
  CHECK(rig.log.deltas[1].recipients == std::vector<std::int32_t>{0});
  REQUIRE(rig.log.downlinks.size() == 3);
  CHECK(rig.log.downlinks[2].uav == 0);
}

TEST_CASE("the simulator relays a late uplink only if its UAV was linked when it was sent", "[protocol][sim]") {
  SimRig rig(true);
  rig.act_and_relay({{0, 1, {record(5, 1, 1)}, 0}});  // UAV 1's uplink is late
  CHECK(rig.log.closes.back().uplinks.size() == 1);
  rig.sim.on_claims(rig.claims({{0, 1}, {1, 0}}));
  rig.sim.finish_step();
  // Step 2: UAV 1's uplink of step 1 arrives with its own of step 2.
  rig.act_and_relay({{1, 1, {record(7, 1, 1)}, 0}, {1, 2, {record(8, 2, 2)}, 0}, {0, 2, {}, 0}, {0, 3, {}, 0}});
  const auto& close = rig.log.closes.back();
  REQUIRE(close.uplinks.size() == 3);  // step 3 is not yet: refused
  CHECK(close.uplinks[0].t == 1);
  rig.sim.on_claims(rig.claims({{0, 1}, {1, 2}}));
  rig.sim.finish_step();
  CHECK(rig.sim.episode_report().late_uplinks == 1);
}

TEST_CASE("in lockstep an agent that misses its action is lost, and rejoins once a new one can hear us",
          "[protocol][sim]") {
  SimRig rig;
  rig.sim.begin_actions(rig.now);
  rig.sim.on_action({0, 0, 1, core::kEast}, kAgent, rig.now);  // UAV 1's agent died
  rig.sim.end_actions(rig.now);
  CHECK(rig.sim.alive()[1] == 0);
  rig.sim.step();
  CHECK(rig.log.frames.size() == 1);  // a lost UAV gets no frame
  rig.sim.on_uplink({0, 1, {}, 0}, kAgent);
  CHECK(rig.sim.uplinks_complete());
  rig.sim.end_relay();
  rig.sim.close_tick();
  CHECK(rig.log.closes.back().linked_uavs == std::vector<std::int32_t>{0});
  rig.sim.on_claims(rig.claims({{0, 0}, {1, 0}}));
  rig.sim.finish_step();
  // A restarted agent says hello for UAV 1; it rejoins once our writers reach it.
  rig.sim.on_hello({msg::kAgentRole, 1, 1, 12}, kOther);
  rig.sim.begin_actions(rig.now);
  CHECK(rig.sim.alive()[1] == 0);
  rig.log.agents_reached.insert({1, kOther});
  rig.sim.on_action({0, 0, 2, core::kEast}, kAgent, rig.now);
  rig.sim.end_actions(rig.now);
  rig.sim.step();
  rig.sim.on_uplink({0, 2, {}, 0}, kAgent);
  rig.sim.end_relay();
  rig.sim.close_tick();
  rig.sim.on_claims(rig.claims({{0, 0}, {1, 0}}));
  rig.sim.finish_step();
  rig.sim.begin_actions(rig.now);
  CHECK(rig.sim.alive()[1] == 1);
  rig.sim.on_action({0, 1, 3, core::kWest}, kAgent, rig.now);  // the dead host's: not its host any more
  rig.sim.on_action({0, 1, 3, core::kWest}, kOther, rig.now);
  rig.sim.on_action({0, 0, 3, core::kWest}, kAgent, rig.now);
  CHECK(rig.sim.actions_complete());
  const auto report = rig.sim.episode_report();
  CHECK(report.events.find("UAV 1 lost at step 1") != std::string::npos);
  CHECK(report.events.find("UAV 1 rejoined at step 3") != std::string::npos);
  CHECK(report.ignored_actions == 1);
}

TEST_CASE("in real time a missing action is a deadline miss, and only an agent silent for the timeout is lost",
          "[protocol][sim]") {
  SimRig rig(true);
  rig.sim.begin_actions(rig.now);
  rig.sim.on_action({0, 0, 1, core::kEast}, kAgent, rig.now);
  rig.sim.end_actions(rig.now + std::chrono::milliseconds(100));
  CHECK(rig.sim.alive()[1] == 1);
  CHECK(rig.sim.deadline_misses() == 1);
  rig.sim.step();
  rig.sim.on_uplink({0, 1, {}, 0}, kAgent);
  rig.sim.on_uplink({1, 1, {}, 0}, kAgent);
  rig.sim.end_relay();
  rig.sim.close_tick();
  rig.sim.on_claims(rig.claims({{0, 0}, {1, 0}}));
  rig.sim.finish_step();
  rig.sim.begin_actions(rig.now);
  rig.sim.on_action({0, 0, 2, core::kEast}, kAgent, rig.now + std::chrono::milliseconds(2500));
  rig.sim.end_actions(rig.now + std::chrono::milliseconds(2500));  // UAV 1 silent for 2.5 s > 2 s
  CHECK(rig.sim.alive()[0] == 1);
  CHECK(rig.sim.alive()[1] == 0);
}

TEST_CASE("the simulator sends the open tick again to a restarted ground station once it can hear us",
          "[protocol][sim]") {
  SimRig rig;
  rig.act_and_relay({{0, 1, {record(5, 1, 1)}, 0}, {1, 1, {}, 0}});
  REQUIRE(rig.log.closes.size() == 1);
  const msg::Sender restarted = process(9);
  rig.sim.on_hello({msg::kGroundStationRole, 0, 0, 13}, restarted);
  rig.sim.resend_to_new_ground();
  CHECK(rig.log.closes.size() == 1);  // it cannot hear us yet
  rig.log.grounds_reached.insert(restarted);
  rig.sim.resend_to_new_ground();
  REQUIRE(rig.log.closes.size() == 2);
  CHECK(rig.log.closes[1].t == 1);
  CHECK(rig.log.closes[1].uplinks.size() == 2);  // the same bundle
  CHECK(rig.log.closes[1].uplinks[0].records[0].seq == 1);
  rig.sim.resend_to_new_ground();
  CHECK(rig.log.closes.size() == 2);  // once
  // Claims of another step, or a second answer, change nothing.
  rig.sim.on_claims({0, 5, 0, 0, 0, {}, {{0, 99}}, {1.0, 1.0}, {}, {}});
  CHECK_FALSE(rig.sim.claims_complete());
  rig.sim.on_claims(rig.claims({{0, 1}, {1, 0}}));
  rig.sim.on_claims(rig.claims({{0, 77}, {1, 0}}));
  rig.sim.finish_step();
  CHECK(rig.sim.acked()[0] == 1);
  rig.sim.close_episode();
  rig.sim.on_ground_report(1);
  CHECK_FALSE(rig.sim.ground_reported());
  rig.sim.on_ground_report(0);
  CHECK(rig.sim.ground_reported());
}
