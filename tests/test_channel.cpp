// The channel of docs/model.md §4: burst loss, range, latency, the uplink
// budget and the bounded buffer, on hand-worked settings.
#include <catch2/catch.hpp>

#include <cmath>

#include "agents/agent.hpp"
#include "agents/evidence_buffer.hpp"
#include "agents/given_up.hpp"
#include "core/scenario.hpp"
#include "env_fixtures.hpp"
#include "sim/channel.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using swarm::evidence::EvidenceRecord;
namespace test = swarm::test;

namespace {

swarm::core::Scenario one_link(const swarm::core::LinkConfig& link) {
  swarm::core::Scenario s;
  s.uav_count = 1;
  s.link = link;
  return s;
}

EvidenceRecord record(int cell, int t_obs) {
  EvidenceRecord r;
  r.cell = cell;
  r.t_obs = t_obs;
  r.evidence = {0.0, 0.5, 0.5};
  return r;
}

// The corridor without its zone: one UAV at (3, 5), linked wherever it flies
// unless the channel says otherwise.
swarm::core::Scenario open_corridor() {
  auto s = test::corridor_scenario();
  s.zone_count = 0;
  return s;
}

swarm::sim::World open_world(const swarm::core::Scenario& s) { return swarm::sim::make_world(s, {}, {{11, 11}}, {{3, 5}}); }

int cell_of(const swarm::sim::Env& env, int x, int y) { return env.world().grid.flat({x, y}); }

}  // namespace

TEST_CASE("Gilbert-Elliott: the stationary loss rate and burst lengths", "[channel]") {
  swarm::core::LinkConfig link;
  link.burst_enter = 0.05;
  link.burst_leave = 0.2;
  link.loss_good = 0.0;
  link.loss_bad = 1.0;
  const swarm::sim::BurstProcess hand{0.05, 0.2, 0.1, 0.8};
  CHECK_THAT(hand.stationary_bad(), WithinAbs(0.2, 1e-15));
  CHECK_THAT(hand.stationary_loss(), WithinAbs(0.8 * 0.1 + 0.2 * 0.8, 1e-15));
  CHECK_THAT(hand.mean_bad_run(), WithinAbs(5.0, 1e-15));

  swarm::sim::Channel channel(one_link(link));
  channel.reset(11);
  const int steps = 200000;
  int lost = 0, bad = 0, runs = 0, run = 0;
  long long run_steps = 0;
  for (int t = 1; t <= steps; ++t) {
    const bool through = channel.link(0, {0, 0}, true);
    lost += through ? 0 : 1;
    bad += channel.in_bad_state(0) ? 1 : 0;
    CHECK(through == !channel.in_bad_state(0));  // loss 0 when good, 1 when bad
    if (!through) ++run;
    if (through && run > 0) ++runs, run_steps += run, run = 0;
  }
  // Steps are correlated (λ = 1 − enter − leave = 0.75): the loss rate's
  // standard error is √(0.2·0.8·(1+λ)/(1−λ)/n) ≈ 0.0024; 5 of them allowed.
  CHECK_THAT(static_cast<double>(lost) / steps, WithinAbs(0.2, 0.012));
  CHECK(lost == bad);
  // Bad runs are geometric with mean 1/leave = 5 (sd 4.5; ~8000 runs).
  CHECK_THAT(static_cast<double>(run_steps) / runs, WithinAbs(5.0, 0.25));

  // Loss in both states: the long-run rate is π_good·loss_good + π_bad·loss_bad.
  link.loss_good = 0.1;
  link.loss_bad = 0.8;
  swarm::sim::Channel mixed(one_link(link));
  mixed.reset(12);
  lost = 0;
  for (int t = 1; t <= steps; ++t) lost += mixed.link(0, {0, 0}, true) ? 0 : 1;
  CHECK_THAT(static_cast<double>(lost) / steps, WithinAbs(0.24, 0.012));
}

TEST_CASE("A blocked cell has no link whatever the channel", "[channel]") {
  swarm::core::LinkConfig link;
  link.burst_enter = 0.5;
  link.loss_good = 0.0;
  link.loss_bad = 0.0;  // the burst process runs but loses nothing
  swarm::sim::Channel channel(one_link(link));
  channel.reset(3);
  for (int t = 0; t < 100; ++t) {
    CHECK_FALSE(channel.link(0, {0, 0}, false));
    CHECK(channel.link(0, {0, 0}, true));
  }
}

TEST_CASE("The path-loss curve: threshold and Rayleigh fading", "[channel]") {
  swarm::core::LinkConfig link;
  link.range_radius = 30;
  link.range_exponent = 2;
  link.range = swarm::core::RangeModel::kNone;
  CHECK(swarm::sim::delivery_probability(link, 1e6) == 1.0);
  link.range = swarm::core::RangeModel::kThreshold;
  CHECK(swarm::sim::delivery_probability(link, 30.0) == 1.0);
  CHECK(swarm::sim::delivery_probability(link, 30.000001) == 0.0);
  link.range = swarm::core::RangeModel::kRayleigh;
  CHECK(swarm::sim::delivery_probability(link, 0.0) == 1.0);
  CHECK_THAT(swarm::sim::delivery_probability(link, 30.0), WithinAbs(std::exp(-1.0), 1e-15));
  CHECK_THAT(swarm::sim::delivery_probability(link, 15.0), WithinAbs(std::exp(-0.25), 1e-15));
  link.range_exponent = 3;
  CHECK_THAT(swarm::sim::delivery_probability(link, 60.0), WithinAbs(std::exp(-8.0), 1e-15));

  // The station defaults to the grid's centre; distance is Euclidean in cells.
  auto s = one_link(link);
  swarm::sim::Channel centred(s);
  CHECK(centred.station_x() == 24.5);
  CHECK_THAT(centred.distance({0, 0}), WithinAbs(std::hypot(24.5, 24.5), 1e-12));
  s.link.station_x = 0;
  s.link.station_y = 10;
  swarm::sim::Channel placed(s);
  CHECK_THAT(placed.distance({3, 14}), WithinAbs(5.0, 1e-12));

  // Drawn: at 30 cells with n = 2 an exchange gets through e^-1 of the time.
  s.link.range_exponent = 2;
  swarm::sim::Channel fading(s);
  fading.reset(5);
  const int steps = 100000;
  int through = 0;
  for (int t = 0; t < steps; ++t) through += fading.link(0, {30, 10}, true) ? 1 : 0;
  CHECK_THAT(static_cast<double>(through) / steps, WithinAbs(std::exp(-1.0), 0.008));  // 5 standard errors
}

TEST_CASE("Latency: uplinks arrive in the order sent, within latency .. latency + jitter", "[channel]") {
  swarm::core::LinkConfig link;
  link.latency = 2;
  link.jitter = 4;
  swarm::sim::Channel channel(one_link(link));
  channel.reset(8);
  int last = 0;
  int seen[7] = {};
  for (int t = 1; t <= 5000; ++t) {
    const int arrival = channel.arrival(0, t);
    CHECK(arrival >= t + 2);
    CHECK(arrival <= t + 6);
    CHECK(arrival >= last);  // never overtakes the uplink before it
    ++seen[arrival - t];
    last = arrival;
  }
  for (int d = 2; d <= 6; ++d) CHECK(seen[d] > 0);
  // Without jitter every uplink takes exactly the latency.
  link.jitter = 0;
  swarm::sim::Channel fixed(one_link(link));
  fixed.reset(8);
  for (int t = 1; t <= 50; ++t) CHECK(fixed.arrival(0, t) == t + 2);
}

TEST_CASE("A delayed uplink is fused when it arrives, weighted by its age (hand-worked)", "[channel][env]") {
  auto s = open_corridor();
  s.link.latency = 2;
  swarm::sim::Env env(s);
  env.reset(1, open_world(s));
  const double decay = 0.995, eta = 0.05, miss = 0.9;
  const int here = cell_of(env, 3, 5);
  // t = 1, 2: the UAV hovers at (3, 5), linked; its misses are on their way.
  for (int t = 1; t <= 2; ++t) {
    env.step({test::kStay});
    REQUIRE(env.linked(0));
    REQUIRE(env.onboard(0).freshness == 0);
    REQUIRE(env.in_flight(0) == static_cast<std::size_t>(t));
    REQUIRE(env.belief().at(here).u == 1.0);
  }
  // t = 3: the record of t = 1 arrives, two steps old: ψ = e^{−2η}.
  env.step({test::kStay});
  const double first = miss * std::exp(-2 * eta) * decay;
  REQUIRE_THAT(env.belief().at(here).n, WithinAbs(first, 1e-12));
  // t = 4: the record of t = 2, also two steps old, on the decayed cell.
  env.step({test::kStay});
  const double second = 1 - (1 - first) * (1 - miss * std::exp(-2 * eta));
  REQUIRE_THAT(env.belief().at(here).n, WithinAbs(second * decay, 1e-12));
  const auto& m = env.metrics();
  CHECK(m.records_delayed == 4);
  CHECK(m.delay_steps == 8);
  CHECK(m.records_synced == 2);  // fused after their step
  CHECK(m.outage_steps == 0);
  CHECK(env.in_flight(0) == 2);
}

TEST_CASE("The uplink budget drains a known buffer oldest first", "[channel][env]") {
  auto s = test::corridor_scenario();
  s.link.uplink_budget = 3;
  swarm::agents::Agent agent(s, false);
  agent.reset(0, std::vector<std::uint8_t>(144, 0));
  for (int t = 1; t <= 7; ++t) {
    const EvidenceRecord r = record(t, t);
    agent.keep(&r, 1);
  }
  const EvidenceRecord fresh[2] = {record(100, 8), record(101, 8)};
  std::vector<int> sent;
  const auto send = [&](const EvidenceRecord& r) { sent.push_back(r.cell); };
  CHECK(agent.uplink(fresh, 2, send) == 3);
  CHECK(sent == std::vector<int>{1, 2, 3});
  CHECK(agent.pending().size() == 6);  // 4 .. 7 and this step's two behind them
  CHECK(agent.records_buffered() == 9);
  sent.clear();
  CHECK(agent.uplink(nullptr, 0, send) == 3);
  CHECK(sent == std::vector<int>{4, 5, 6});
  sent.clear();
  CHECK(agent.uplink(nullptr, 0, send) == 3);
  CHECK(sent == std::vector<int>{7, 100, 101});
  CHECK(agent.pending().empty());

  // Through the environment: three records buffered in the zone drain two a
  // step on leaving it, this step's readings behind them, each weighted by
  // its age when it is fused.
  s.link.uplink_budget = 2;
  swarm::sim::Env env(s);
  env.reset(1, test::corridor_world(s));
  for (int t = 1; t <= 6; ++t) env.step({test::kEast});  // (4,5) .. (6,5) blocked, (7,5) .. (9,5) not
  CHECK(env.onboard(0).buffer.empty());
  const double decay = 0.995, eta = 0.05, miss = 0.9;
  // cell, step fused, age when fused
  const int expected[6][3] = {{4, 4, 3}, {5, 4, 2}, {6, 5, 2}, {7, 5, 1}, {8, 6, 1}, {9, 6, 0}};
  for (const auto& [x, fused, age] : expected) {
    const double n = miss * std::exp(-eta * age) * std::pow(decay, 6 - fused + 1);
    INFO("cell (" << x << ", 5)");
    CHECK_THAT(env.belief().at(cell_of(env, x, 5)).n, WithinAbs(n, 1e-12));
  }
  CHECK(env.metrics().records_buffered == 3 + 2);  // the zone's three, and two readings the budget held back
}

TEST_CASE("A full buffer drops the oldest or refuses the newest; a resent record goes in front", "[channel][buffer]") {
  swarm::agents::EvidenceBuffer oldest;
  oldest.configure(3, 3);
  for (int i = 1; i <= 3; ++i) CHECK_FALSE(oldest.push(record(i, i)));
  const auto given_up = oldest.push(record(4, 4));
  REQUIRE(given_up);
  CHECK(given_up->cell == 1);  // the oldest, handed back: a numbered one is named to the ground station
  CHECK(oldest[0].cell == 2);
  CHECK(oldest[2].cell == 4);
  const auto front = oldest.push_front(record(0, 0));  // full: the record put in front is the oldest, so it goes
  REQUIRE(front);
  CHECK(front->cell == 0);
  CHECK(oldest[0].cell == 2);

  swarm::agents::EvidenceBuffer newest;
  newest.configure(3, 3, true);
  for (int i = 1; i <= 3; ++i) CHECK_FALSE(newest.push(record(i, i)));
  const auto refused = newest.push(record(4, 4));
  REQUIRE(refused);
  CHECK(refused->cell == 4);
  CHECK(newest.size() == 3);
  CHECK(newest[2].cell == 3);
  const auto made_room = newest.push_front(record(0, 0));  // the newest (3) makes room
  REQUIRE(made_room);
  CHECK(made_room->cell == 3);
  CHECK(newest[0].cell == 0);
  CHECK(newest[2].cell == 2);

  swarm::agents::EvidenceBuffer unlimited;
  unlimited.configure(0, 1);
  CHECK_FALSE(unlimited.push(record(5, 5)));
  CHECK_FALSE(unlimited.push_front(record(4, 4)));
  CHECK_FALSE(unlimited.push_front(record(3, 3)));  // grows
  CHECK(unlimited.size() == 3);
  CHECK(unlimited[0].cell == 3);
  CHECK(unlimited[2].cell == 5);
}

TEST_CASE("Given-up seqs are kept as merged ascending ranges until an acknowledgement passes them",
          "[channel][buffer]") {
  swarm::agents::GivenUp g;
  for (const std::uint64_t seq : {7, 3, 5, 4, 9, 8, 12, 4}) g.add(seq);  // 4 twice
  CHECK(g.pairs() == std::vector<std::uint64_t>{3, 5, 7, 9, 12, 12});
  g.add(6);  // joins 3..5 and 7..9
  g.add(2);
  CHECK(g.pairs() == std::vector<std::uint64_t>{2, 9, 12, 12});
  g.forget_through(4);
  CHECK(g.pairs() == std::vector<std::uint64_t>{5, 9, 12, 12});
  g.forget_through(9);
  CHECK(g.pairs() == std::vector<std::uint64_t>{12, 12});
  g.forget_through(20);
  CHECK(g.pairs().empty());
}

TEST_CASE("Out of range: no link, the freshness index grows, evidence waits on board", "[channel][env]") {
  auto s = open_corridor();
  s.link.range = swarm::core::RangeModel::kThreshold;
  s.link.range_radius = 4;
  s.link.station_x = 0;
  s.link.station_y = 5;
  swarm::sim::Env env(s);
  env.reset(1, open_world(s));
  env.step({test::kEast});  // (4, 5): 4 cells from the station
  CHECK(env.linked(0));
  for (int t = 2; t <= 4; ++t) {
    env.step({test::kEast});  // (5, 5) .. (7, 5): out of range
    CHECK_FALSE(env.linked(0));
    CHECK(env.onboard(0).freshness == t - 1);
  }
  CHECK(env.onboard(0).buffer.size() == 3);
  CHECK(env.metrics().outage_steps == 3);
  CHECK(env.metrics().blocked_steps == 0);
  for (int t = 0; t < 4; ++t) env.step({3});  // west, back to (3, 5)
  CHECK(env.linked(0));  // (4, 5) again at t = 7, then (3, 5)
  CHECK(env.onboard(0).buffer.empty());
  CHECK(env.metrics().records_synced == 5);  // t = 2 .. 6, out of range
  CHECK(env.metrics().outage_steps == 5);
}

TEST_CASE("Channel keys: defaults, values and what is refused", "[channel][scenario]") {
  using swarm::core::parse_scenario;
  const auto d = parse_scenario("", "empty.yaml");
  CHECK(d.link.range == swarm::core::RangeModel::kNone);
  CHECK_FALSE(d.link.gates());
  CHECK_FALSE(d.link.delays());
  CHECK(d.link.uplink_budget == 0);
  CHECK(d.buffer_drop == swarm::core::BufferDrop::kOldest);
  CHECK(std::isnan(d.link.station_x));
  const auto s = parse_scenario(
      "link:\n  station: {x: -3.5, y: centre}\n  range: {model: rayleigh, radius: 20, exponent: 3.5}\n"
      "  burst: {enter: 0.1, leave: 0.4, loss_good: 0.01, loss_bad: 0.9}\n  latency: {steps: 3, jitter: 2}\n"
      "  uplink_budget: 50\ncomms: {buffer_drop: newest}\n",
      "x.yaml");
  CHECK(s.link.station_x == -3.5);
  CHECK(std::isnan(s.link.station_y));
  CHECK(s.link.range == swarm::core::RangeModel::kRayleigh);
  CHECK(s.link.range_exponent == 3.5);
  CHECK(s.link.loss_bad == 0.9);
  CHECK(s.link.max_delay() == 5);
  CHECK(s.link.uplink_budget == 50);
  CHECK(s.buffer_drop == swarm::core::BufferDrop::kNewest);
  const std::string yaml = swarm::core::to_yaml(s);
  CHECK(swarm::core::to_yaml(parse_scenario(yaml, "resolved.yaml")) == yaml);

  const auto error_of = [](const std::string& text) {
    try {
      parse_scenario(text, "t.yaml");
    } catch (const swarm::core::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK_THAT(error_of("link: {range: {model: laser}}\n"),
             Contains("key 'link.range.model': 'laser' is not a range model; allowed: none, threshold or rayleigh"));
  CHECK_THAT(error_of("link: {burst: {leave: 0}}\n"),
             Contains("key 'link.burst.leave': value 0 is out of range; allowed: a number in (0, 1]"));
  CHECK_THAT(error_of("link: {station: {x: middle}}\n"),
             Contains("key 'link.station.x': 'middle' is not centre or a finite number"));
  CHECK_THAT(error_of("link: {latency: {steps: -1}}\n"), Contains("key 'link.latency.steps': value -1 is out of range"));
  CHECK_THAT(error_of("link: {range: {radius: 0}}\n"), Contains("key 'link.range.radius'"));
  CHECK_THAT(error_of("comms: {buffer_drop: random}\n"),
             Contains("'random' is not a drop policy; allowed: oldest or newest"));
}
