// swarm-sim: the simulator process. Owns ground truth and the clock, draws the
// sensors, and is the radio channel: it relays uplink and downlink traffic
// between partitions only while a UAV stands on an accessible cell. The
// protocol's state and rules are sim::SimProtocol (sim/sim_protocol.hpp); this
// file adapts it to the topics and runs each phase of a step with its deadline.
//
//   swarm-sim <scenario.yaml> [--set k=v ...] [--seed S] [--episodes N] [--domain D]
//             [--agent-timeout-ms T] [--mode lockstep|realtime] [--record FILE]

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "idl/messages.hpp"
#include "idl/process.hpp"
#include "idl/view_msg.hpp"
#include "sim/sim_protocol.hpp"

namespace {

using namespace swarm;
using std::chrono::milliseconds;
using sim::Clock;
constexpr milliseconds kStepTimeout{30000};
// Viewers get at most ~30 frames a second; a recording gets every step.
constexpr milliseconds kViewPeriod{33};

// Where a tick's time goes, from the simulator's side, phase by phase (a
// diagnostic: SWARM_SIM_PHASES=1 prints each episode's means on stderr).
enum Phase { kActions, kStep, kUplinks, kClaims, kFinish, kPhases };

class PhaseTimes {
 public:
  PhaseTimes() : shown_(std::getenv("SWARM_SIM_PHASES") != nullptr) {}
  bool shown() const { return shown_; }
  void begin() {
    if (shown_) mark_ = Clock::now();
  }
  void end_of(Phase phase) {
    if (!shown_) return;
    const auto now = Clock::now();
    seconds_[phase] += std::chrono::duration<double>(now - mark_).count();
    mark_ = now;
    if (phase == kFinish) ++ticks_;
  }
  // The episode's means in ms a tick, then a fresh count.
  void print(int episode) {
    static const char* const names[kPhases] = {"actions", "step and frames", "uplinks", "close and claims",
                                               "downlinks and report"};
    std::string line = "swarm-sim: phases of episode " + std::to_string(episode) + " (" + std::to_string(ticks_) +
                       " ticks, ms a tick):";
    for (int p = 0; p < kPhases; ++p) {
      char figure[64];
      std::snprintf(figure, sizeof figure, " %s %.3f%s", names[p], ticks_ ? 1e3 * seconds_[p] / static_cast<double>(ticks_) : 0.0,
                    p + 1 < kPhases ? "," : "");
      line += figure;
      seconds_[p] = 0;
    }
    ticks_ = 0;
    std::fprintf(stderr, "%s\n", line.c_str());
  }

 private:
  bool shown_;
  Clock::time_point mark_{};
  double seconds_[kPhases] = {};
  long long ticks_ = 0;
};

// The adapter between sim::SimProtocol and the topics: it runs each step's
// phases with their deadlines, each phase waiting on its own waitset.
class SimProcess final : public sim::SimOutbox {
 public:
  SimProcess(const core::Scenario& scenario, std::uint64_t seed, int episodes, int domain, milliseconds agent_timeout,
             bool realtime, const std::string& record_path)
      : scenario_(scenario), seed_(seed), episodes_(episodes), agent_timeout_(agent_timeout), realtime_(realtime),
        node_(domain), joining_(node_.participant()), acting_(node_.participant()), relaying_(node_.participant()),
        closing_(node_.participant()), ending_(node_.participant()),
        protocol_(scenario, agent_timeout, realtime, *this) {
    dds::reuse_heap_for_large_samples();
    if (!record_path.empty()) {
      record_.open(record_path, std::ios::trunc);
      if (!record_) throw std::runtime_error("--record " + record_path + ": cannot open it for writing");
    }
    period_ = realtime ? std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / scenario.dds_tick_hz))
                       : Clock::duration::zero();
    const auto& t = node_.topics();
    scenario_writer_ = node_.writer(t.scenario, "", dds::durable_qos());
    start_writer_ = node_.writer(t.episode_start, "", dds::durable_qos());
    report_writer_ = node_.writer(t.episode_report, "", dds::durable_qos());
    step_writer_ = node_.writer(t.step_report, "", dds::step_qos());
    view_writer_ = node_.writer(t.view, "", dds::view_qos());
    swaps_reader_ = node_.reader(t.policy_ack, "", dds::durable_qos());
    close_writer_ = node_.writer(t.tick_close, dds::kGroundPartition, dds::step_qos());
    for (int k = 0; k < scenario.uav_count; ++k) {
      const std::string partition = dds::uav_partition(k);
      sensor_writers_.push_back(node_.writer(t.sensor, partition, dds::step_qos()));
      downlink_writers_.push_back(node_.writer(t.downlink, partition, dds::step_qos()));
    }
    frame_bundles_.resize(static_cast<std::size_t>(scenario.uav_count));
    downlink_bundles_.resize(static_cast<std::size_t>(scenario.uav_count));
    delta_writer_ = node_.writer(t.map_delta, dds::kMapPartition, dds::step_qos());
    snapshot_relay_ = node_.writer(t.snapshot, dds::kMapPartition, dds::step_qos());
    uplink_reader_ = node_.reader(t.uplink, dds::kAirPartition, dds::step_qos());
    claims_reader_ = node_.reader(t.claims, dds::kGroundPartition, dds::step_qos());
    snapshot_reader_ = node_.reader(t.snapshot, dds::kGroundPartition, dds::step_qos());
    action_reader_ = node_.reader(t.action, "", dds::action_qos());
    hello_reader_ = node_.reader(t.hello, "", dds::durable_qos());
    ground_reports_ = node_.reader(t.episode_report, "", dds::durable_qos());
    // A waitset a phase, each on the readers that phase takes from: a sample
    // waiting in a reader the phase does not take (a late uplink while the
    // actions are collected) would keep a shared waitset triggered, and the
    // wait would return at once until the phase ends: a spin.
    joining_.attach(hello_reader_);
    acting_.attach(action_reader_);
    acting_.attach(snapshot_reader_);
    acting_.attach(hello_reader_);
    relaying_.attach(uplink_reader_);
    relaying_.attach(snapshot_reader_);
    closing_.attach(claims_reader_);
    closing_.attach(snapshot_reader_);
    closing_.attach(hello_reader_);
    ending_.attach(ground_reports_);
    ending_.attach(hello_reader_);
  }

  int run() {
    publish_scenario();
    dds::wait_for(
        joining_,
        [&] {
          hello_reader_.take_each([&](const swarm_Hello& h, const dds_sample_info_t& info) {
            protocol_.on_join_hello(dds::from_dds(h), hello_reader_.sender(info));
          });
        },
        [&] { return protocol_.joined(); }, kStepTimeout,
        "the ground station and agents for all " + std::to_string(scenario_.uav_count) + " UAVs to join");
    for (int e = 0; e < episodes_; ++e) run_episode(e, seed_ + static_cast<std::uint64_t>(e));
    flush();
    return 0;
  }

 private:
  void publish_scenario() {
    const std::string yaml = core::to_yaml(scenario_);
    swarm_ScenarioMsg msg{};
    msg.run_id = const_cast<char*>("swarm");
    msg.seed = seed_;
    msg.episodes = episodes_;
    msg.yaml = const_cast<char*>(yaml.c_str());
    scenario_writer_.write(msg);
  }

  void run_episode(int episode, std::uint64_t seed) {
    protocol_.start_episode(episode, seed);
    latencies_ms_.clear();
    auto tick_start = Clock::now() + period_;
    Clock::time_point first_step{};
    while (!protocol_.done()) {
      const int t = protocol_.time() + 1;
      // Lockstep waits for every live agent; real time takes what came by the tick.
      // Real time starts with the episode's first step: its actions are
      // waited for as in lockstep (up to the agent timeout), since an agent
      // process hosting a hundred UAVs needs more than a tick to set up an
      // episode; the clock then runs from there.
      const bool clocked = realtime_ && t > 1;
      phases_.begin();
      collect_actions(clocked ? tick_start : Clock::now() + agent_timeout_, clocked);
      phases_.end_of(kActions);
      if (realtime_ && t == 1) tick_start = Clock::now();
      const auto started = realtime_ ? tick_start : Clock::now();
      if (t == 1) first_step = started;
      protocol_.step();
      send_bundles(frame_bundles_, sensor_writers_);
      phases_.end_of(kStep);
      relay_uplinks(realtime_ ? started + period_ / 2 : Clock::now() + agent_timeout_);
      phases_.end_of(kUplinks);
      protocol_.close_tick();
      dds::wait_for(
          closing_,
          [&] {
            relay_snapshots();
            take_hellos();
            protocol_.resend_to_new_ground();
            claims_reader_.take_each([&](const swarm_Claims& c) {
              dds::from_dds(c, claims_);
              protocol_.on_claims(claims_);
            });
          },
          [&] { return protocol_.claims_complete(); }, kStepTimeout,
          "the ground station's claims and downlink of step " + std::to_string(t));
      phases_.end_of(kClaims);
      const msg::StepReport report = protocol_.finish_step();
      send_bundles(downlink_bundles_, downlink_writers_);
      step_writer_.write(dds::to_dds(report));
      publish_view(report.done);
      phases_.end_of(kFinish);
      latencies_ms_.push_back(std::chrono::duration<double, std::milli>(Clock::now() - started).count());
      tick_start += period_;
    }
    stepping_seconds_ = std::chrono::duration<double>(Clock::now() - first_step).count();
    protocol_.close_episode();
    dds::wait_for(
        ending_,
        [&] {
          ground_reports_.take_each([&](const swarm_EpisodeReport& r) {
            if (r.role != dds::kGroundStationRole) return;
            protocol_.on_ground_report(r.episode);
            relay_ground_report(r);
          });
          take_hellos();
          protocol_.resend_to_new_ground();
        },
        [&] { return protocol_.ground_reported(); }, kStepTimeout,
        "the ground station's report of episode " + std::to_string(episode));
    const sim::SimReport report = protocol_.episode_report();
    publish_report(report);
    if (phases_.shown()) phases_.print(episode);
    if (record_.is_open()) record_.flush();
    release_storage();
  }

  // What an episode's messages needed is given back at its end: the uplink
  // scratch and the encoder's copies (like the protocol's slots, see
  // SimProtocol::start_episode) would otherwise stay at the largest uplink
  // ever seen, and glibc keeps freed pages (a dead participant's proxies too,
  // freed by Cyclone within its 2 s lease) until asked. Without this the
  // resident size climbed for ~7 minutes of real time (BENCHMARKS.md, the
  // soak). Trimming a heap of this size takes ~0.2 ms, once an episode.
  void release_storage() {
    uplink_ = msg::Uplink{};
    claims_ = msg::Claims{};
    encoder_ = dds::Encoder{};
    for (auto& bundle : frame_bundles_) bundle = dds::SensorBundler{};
    for (auto& bundle : downlink_bundles_) bundle = dds::DownlinkBundler{};
    dds::release_free_heap();
  }

  // Actions for the next step until `deadline`; unless `clocked` (real time
  // after an episode's first step), or until every live agent's has come.
  void collect_actions(Clock::time_point deadline, bool clocked) {
    take_hellos();
    protocol_.begin_actions(Clock::now());
    dds::pump_until(
        acting_,
        [&] {
          relay_snapshots();
          take_hellos();
          action_reader_.take_each([&](const swarm_ActionBundle& b, const dds_sample_info_t& info) {
            const auto sender = action_reader_.sender(info);
            for (std::uint32_t i = 0; i < b.actions._length; ++i)
              protocol_.on_action(dds::from_dds(b.actions._buffer[i]), sender, Clock::now());
          });
        },
        [&] { return !clocked && protocol_.actions_complete(); }, deadline);  // real time waits for the tick
    protocol_.end_actions(Clock::now());
  }

  // The linked UAVs' uplinks of the step until `deadline`.
  void relay_uplinks(Clock::time_point deadline) {
    dds::pump_until(
        relaying_,
        [&] {
          relay_snapshots();
          uplink_reader_.take_each([&](const swarm_UplinkBundle& b, const dds_sample_info_t& info) {
            const auto sender = uplink_reader_.sender(info);
            for (std::uint32_t i = 0; i < b.uplinks._length; ++i) {
              dds::from_dds(b.uplinks._buffer[i], uplink_);
              protocol_.on_uplink(uplink_, sender);
            }
          });
        },
        [&] { return protocol_.uplinks_complete(); }, deadline);
    protocol_.end_relay();
  }

  // The ground station's report of an episode, written again by us, once:
  // `swarm run` sums an episode from its reports, and a ground station killed
  // (under --respawn) after reporting takes its durable report with it. Under
  // wire loss `swarm run` could have missed it, and then waited for it in
  // vain (scripts/gs_restart_loop.sh at 5% loss, the 54th run); we live
  // for the whole run. swarm run takes whichever copy comes first and
  // ignores the other; the copy counts no samples (they were counted once).
  void relay_ground_report(const swarm_EpisodeReport& r) {
    if (r.episode <= relayed_ground_report_) return;  // our own copy comes back to us too
    relayed_ground_report_ = r.episode;
    swarm_EpisodeReport copy = r;
    copy.samples_written = 0;
    report_writer_.write(copy);
  }

  void take_hellos() {
    hello_reader_.take_each([&](const swarm_Hello& h, const dds_sample_info_t& info) {
      protocol_.on_hello(dds::from_dds(h), hello_reader_.sender(info));
    });
  }

  // The ground station's snapshot of the step, relayed as received, once, to
  // the map partition: its recipients (the UAVs newly in range) take it.
  void relay_snapshots() {
    snapshot_reader_.take_each([&](const swarm_BeliefSnapshot& s) {
      if (protocol_.on_snapshot(s.episode, s.t)) snapshot_relay_.write(s);
    });
  }

  // Every bundle gathered this phase, one sample a process.
  template <class Bundler, class Writers>
  void send_bundles(std::vector<Bundler>& bundles, Writers& writers) {
    for (int g = 0; g < scenario_.uav_count; ++g) {
      auto& bundle = bundles[static_cast<std::size_t>(g)];
      if (bundle.empty()) continue;
      writers[static_cast<std::size_t>(g)].write(bundle.sample());
      bundle.clear();
    }
  }

  void episode_start(const msg::EpisodeStart& start) override {
    std::vector<std::uint8_t> blocked = start.blocked;
    std::vector<std::int32_t> cells = start.start_cells;
    swarm_EpisodeStart msg{};
    msg.episode = start.episode;
    msg.seed = start.seed;
    dds::borrow(msg.blocked, blocked);
    dds::borrow(msg.start_cells, cells);
    start_writer_.write(msg);
  }

  void frame(const msg::SensorFrame& f) override {
    frame_bundles_[static_cast<std::size_t>(protocol_.bundle_uav(f.uav))].add(f);
  }

  void tick_close(const msg::TickClose& c) override { close_writer_.write(encoder_.tick_close(c)); }

  void downlink(const msg::Downlink& d) override {
    downlink_bundles_[static_cast<std::size_t>(protocol_.bundle_uav(d.uav))].add(d);
  }

  void map_delta(const msg::MapDelta& d) override { delta_writer_.write(encoder_.map_delta(d)); }

  bool reaches_agent(int k, const msg::Sender& process) const override {
    const auto i = static_cast<std::size_t>(k);
    return sensor_writers_[i].reaches(process) && downlink_writers_[i].reaches(process) &&
           delta_writer_.reaches(process) && snapshot_relay_.reaches(process);
  }

  // Both ways: the close must reach the ground station, and its answer (the
  // claims, a snapshot) must reach us. A restarted station's answer written
  // before our readers had matched its writers was lost, and the simulator
  // waited 30 s for claims that never came (dds.ground_station_restart, once).
  bool reaches_ground(const msg::Sender& process) const override {
    return close_writer_.reaches(process) && claims_reader_.hears(process) && snapshot_reader_.hears(process);
  }

  void note(const std::string& event) override { std::fprintf(stderr, "swarm-sim: %s\n", event.c_str()); }

  // The step for viewers (sampled) and for the recording (every step).
  void publish_view(bool last) {
    auto& view = protocol_.view();
    swaps_reader_.take_each([&](const swarm_PolicyAck& a) {
      view.note("step " + std::to_string(protocol_.time()) + ": UAV " + std::to_string(a.uav) + " " +
                (a.ok ? "swapped its policy: " : "refused a policy swap: ") + a.message);
    });
    const auto now = Clock::now();
    const bool sample = last || now - last_view_ >= kViewPeriod;
    if (record_.is_open() || sample) {
      view::Frame& frame =
          view.frame(protocol_.simulator(), protocol_.alive(), protocol_.acked(), protocol_.in_flight(), realtime_,
                     protocol_.deadline_misses());
      frame.events = view.step_events();
      // Flushed a line at a time, so that a run stopped mid-episode leaves
      // whole frames behind.
      if (record_.is_open() && !(record_ << view::to_json(frame) << '\n' << std::flush))
        throw std::runtime_error("--record: cannot write the recording (disk full?)");
      if (sample) {
        frame.events = view.take_unsent_events();
        dds::write_view(view_writer_, frame);
        last_view_ = now;
      }
    }
    view.end_step();
  }

  void publish_report(const sim::SimReport& r) {
    const auto& m = r.metrics;
    swarm_EpisodeReport report{};
    report.role = dds::kSimulatorRole;
    report.episode = r.episode;
    report.seed = r.seed;
    report.digest = r.digest;
    report.episode_return = m.episode_return;
    report.success = m.success;
    report.verified = m.verified;
    report.length = m.length;
    report.false_claims = m.false_claims;
    report.blocked_steps = m.blocked_steps;
    report.peak_freshness = m.peak_freshness;
    report.mean_freshness = m.mean_freshness;
    report.events = const_cast<char*>(r.events.c_str());
    std::vector<double> sorted = latencies_ms_;
    std::sort(sorted.begin(), sorted.end());
    if (!sorted.empty()) {
      report.latency_p50_ms = sorted[sorted.size() / 2];
      report.latency_p99_ms = sorted[std::min(sorted.size() - 1, sorted.size() * 99 / 100)];
    }
    report.deadline_misses = r.deadline_misses;
    const long long wakeups =
        joining_.wakeups() + acting_.wakeups() + relaying_.wakeups() + closing_.wakeups() + ending_.wakeups();
    report.wakeups = wakeups - wakeups_reported_;
    wakeups_reported_ = wakeups;
    report.late_uplinks = r.late_uplinks;
    report.outage_steps = m.outage_steps;
    report.records_delayed = m.records_delayed;
    report.delay_steps = m.delay_steps;
    report.delayed_uplinks = r.delayed_uplinks;
    report.delay_ms_mean = r.delayed_uplinks > 0 ? r.delay_ms_sum / static_cast<double>(r.delayed_uplinks) : 0.0;
    report.delay_ms_max = r.delay_ms_max;
    report.seconds = stepping_seconds_;
    report.samples_written = dds::take_samples_written();
    std::vector<int32_t> starts(r.target_starts.begin(), r.target_starts.end()), moves;
    moves.reserve(3 * r.target_moves.size());
    for (const auto& move : r.target_moves) moves.insert(moves.end(), {move.t, move.target, move.cell});
    dds::borrow(report.target_starts, starts);
    dds::borrow(report.target_moves, moves);
    report.first_false_claim = m.first_false_claim;
    report.false_claims_exceeded = m.false_claims_exceeded;
    std::vector<int32_t> claims;
    claims.reserve(4 * r.claims.size());
    for (const auto& c : r.claims) claims.insert(claims.end(), {c.t, c.cell, c.observed, c.target});
    dds::borrow(report.claim_log, claims);
    report_writer_.write(report);
  }

  // Lets reliable writers deliver what is queued before the process exits:
  // waits, 2 s at most in all, for every reader to acknowledge what was
  // written. A writer whose readers have not is named: a reader that never
  // acknowledges (a stalled watcher, or a process that is gone) must not keep
  // the simulator from exiting.
  void flush() {
    const auto deadline = Clock::now() + std::chrono::seconds(2);
    const auto settle = [deadline](dds_entity_t writer, const std::string& what) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      const dds_return_t rc = dds_wait_for_acks(writer, DDS_MSECS(std::max<long long>(0, left.count())));
      if (rc != DDS_RETCODE_OK)
        std::fprintf(stderr, "swarm-sim: note: the %s were not all acknowledged before exit (%s): a reader "
                     "that does not acknowledge is attached\n", what.c_str(), dds_strretcode(rc));
    };
    settle(step_writer_.get(), "step reports");
    settle(report_writer_.get(), "episode reports");
    settle(close_writer_.get(), "tick closes");
    settle(start_writer_.get(), "episode starts");
    for (int k = 0; k < scenario_.uav_count; ++k) settle(downlink_writers_[k].get(), "downlinks of UAV " + std::to_string(k));
    settle(delta_writer_.get(), "map deltas");
    settle(snapshot_relay_.get(), "snapshots");
  }

  core::Scenario scenario_;
  std::uint64_t seed_;
  int episodes_;
  int relayed_ground_report_ = -1;
  milliseconds agent_timeout_;
  bool realtime_;
  Clock::duration period_;
  std::vector<double> latencies_ms_;
  PhaseTimes phases_;
  long long wakeups_reported_ = 0;  // the waits' returns up to the last episode report
  double stepping_seconds_ = 0;
  dds::Node node_;
  std::ofstream record_;
  Clock::time_point last_view_{};
  // joining, collect_actions, relay_uplinks, the claims, the episode's end
  dds::WaitSet joining_, acting_, relaying_, closing_, ending_;
  dds::Encoder encoder_;
  msg::Uplink uplink_;  // the last taken, its storage reused (every tick's messages)
  msg::Claims claims_;
  dds::Writer<swarm_ScenarioMsg> scenario_writer_;
  dds::Writer<swarm_EpisodeStart> start_writer_;
  dds::Writer<swarm_EpisodeReport> report_writer_;
  dds::Writer<swarm_StepReport> step_writer_;
  dds::Writer<swarm_ViewFrame> view_writer_;
  dds::Reader<swarm_PolicyAck> swaps_reader_;
  dds::Writer<swarm_TickClose> close_writer_;
  std::vector<dds::Writer<swarm_SensorBundle>> sensor_writers_;  // per UAV: the partition uav/k
  std::vector<dds::Writer<swarm_DownlinkBundle>> downlink_writers_;
  dds::Writer<swarm_MapDelta> delta_writer_;
  dds::Writer<swarm_BeliefSnapshot> snapshot_relay_;
  // The tick's bundles being gathered, by the UAV on whose partition each goes
  // (SimProtocol::bundle_uav: the first UAV its process said hello for).
  std::vector<dds::SensorBundler> frame_bundles_;
  std::vector<dds::DownlinkBundler> downlink_bundles_;
  dds::Reader<swarm_UplinkBundle> uplink_reader_;
  dds::Reader<swarm_Claims> claims_reader_;
  dds::Reader<swarm_BeliefSnapshot> snapshot_reader_;
  dds::Reader<swarm_ActionBundle> action_reader_;
  dds::Reader<swarm_Hello> hello_reader_;
  dds::Reader<swarm_EpisodeReport> ground_reports_;  // every process's; the ground station's end an episode
  sim::SimProtocol protocol_;  // last: it sends on the writers above
};

}  // namespace

int main(int argc, char** argv) {
  return swarm::dds::guarded_main("swarm-sim", [&] {
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty() || args[0] == "--help") {
      std::puts("usage: swarm-sim <scenario.yaml> [--set key=value ...] [--seed S] [--episodes N] [--domain D] "
                "[--agent-timeout-ms T] [--mode lockstep|realtime] [--record FILE] [--secure DIR] "
                "[--interface NAME --peers A,B,... [--participants N]] [--wire-loss PERMILLE]");
      return args.empty() ? 2 : 0;
    }
    std::vector<std::string> overrides;
    for (std::size_t i = 1; i + 1 < args.size(); ++i)
      if (args[i] == "--set") overrides.push_back(args[i + 1]);
    const auto scenario = swarm::core::load_scenario_file(args[0], overrides);
    using swarm::dds::integer_option;
    const std::string seed_text = swarm::dds::option(args, "--seed", std::to_string(scenario.seed));
    if (seed_text.empty() || seed_text.find_first_not_of("0123456789") != std::string::npos)
      throw std::invalid_argument("--seed '" + seed_text + "': expected a non-negative integer");
    const auto seed = std::stoull(seed_text);
    const int episodes = static_cast<int>(integer_option(args, "--episodes", 1, 1, 1000000));
    const int domain = static_cast<int>(integer_option(args, "--domain", scenario.dds_domain, 0, 232));
    const std::chrono::milliseconds agent_timeout(integer_option(args, "--agent-timeout-ms", 2000, 50, 600000));
    const std::string mode = swarm::dds::option(args, "--mode", "lockstep");
    if (mode != "lockstep" && mode != "realtime")
      throw std::invalid_argument("--mode " + mode + ": allowed: lockstep or realtime");
    const std::string record = swarm::dds::option(args, "--record", "");
    swarm::dds::network_if_asked(args);
    swarm::dds::secure_if_asked(args, "simulator");
    return SimProcess(scenario, seed, episodes, domain, agent_timeout, mode == "realtime", record).run();
  });
}
