// swarm-agent: the on-board process of one or more UAVs. Keeps each UAV's
// buffer until the ground station acknowledges it, its freshness index, its
// own copy of the belief, builds its observation and runs its policy.
//
//   swarm-agent --uav K|A-B [--policy random|greedy] [--domain D] [--decision-delay-ms T]
#include <unistd.h>

#include <algorithm>
#include <random>
#include <cstdio>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "agents/agent.hpp"
#include "core/rng.hpp"
#include "ground_station/ground_station.hpp"
#include "idl/evidence_msg.hpp"
#include "idl/process.hpp"
#include "idl/security.hpp"
#include "policies/policy.hpp"

namespace {

using namespace swarm;
using std::chrono::milliseconds;

// A sensor frame as received, kept until its episode is the agent's.
struct Frame {
  int episode, t, cell;
  bool linked;
  std::uint64_t acked;
  std::vector<swarm_EvidenceMsg> readings;
};

// One hosted UAV: its logic, its replica of the global map as last received,
// and its ends of the partitioned topics.
struct Uav {
  int id;
  agents::Agent agent;
  gs::BeliefMap replica;
  std::unique_ptr<policies::Policy> policy;
  std::vector<float> planes;
  dds::Writer<swarm_Uplink> uplink;
  dds::Reader<swarm_SensorFrame> frames;
  dds::Reader<swarm_Downlink> downlinks;
  dds::Reader<swarm_BeliefSnapshot> snapshots;
  // Step state.
  int cell = 0;
  int waiting_for = 0;  // the step whose downlink is awaited, 0 when acting
  int last_frame = 0;   // the step of the last frame taken
  int applied = 0;      // the last step whose downlink the replica has had
  bool linked = true;
  std::uint64_t next_seq = 1;     // seq of the next record recorded
  bool done = false;
  // This step's readings, sent while linked and not yet acknowledged. In real
  // time an uplink can come late: then they are kept on board (and counted
  // as buffered) until an acknowledgement covers them.
  std::vector<gs::EvidenceRecord> in_flight{};
  // A downlink, kept by step: it may overtake the frame of its step.
  struct Down {
    bool done, has_ack, has_delta, snapshot;
    std::uint64_t acked;
    double decay;
    std::vector<swarm_StoredCell> changed;
  };
  std::map<int, Down> downs{};
  // A snapshot, kept by step until its downlink is applied: it may come
  // before its step's frame has been taken.
  struct Snapshot {
    double scale, inverse_scale;
    std::vector<double> stored_t, stored_n;
  };
  std::map<int, Snapshot> snaps{};
  std::vector<Frame> held{};
  std::vector<std::pair<int, std::string>> commands{};  // policy commands waiting for a tick
};

class AgentProcess {
 public:
  AgentProcess(dds::Node& node, const dds::PublishedScenario& published, int first, int count,
               const std::string& policy, milliseconds decision_delay, milliseconds decision_jitter)
      : node_(node), scenario_(published.scenario), episodes_(published.episodes), first_(first), count_(count),
        decision_delay_(decision_delay), decision_jitter_(decision_jitter), jitter_rng_(static_cast<std::uint32_t>(first) + 1),
        waitset_(node.participant()), trace_("agent-" + std::to_string(first)) {
    const auto& t = node.topics();
    action_writer_ = node.writer(t.action, "", dds::action_qos());
    hello_writer_ = node.writer(t.hello, "", dds::durable_qos());
    report_writer_ = node.writer(t.episode_report, "", dds::durable_qos());
    start_reader_ = node.reader(t.episode_start, "", dds::durable_qos());
    command_reader_ = node.reader(t.policy_command, "", dds::durable_qos());
    policy_ack_writer_ = node.writer(t.policy_ack, "", dds::durable_qos());
    waitset_.attach(command_reader_);
    waitset_.attach(start_reader_);
    const int cells = scenario_.grid_size * scenario_.grid_size;
    for (int k = first; k < first + count; ++k) {
      const std::string partition = dds::uav_partition(k);
      uavs_.push_back(std::unique_ptr<Uav>(new Uav{k, agents::Agent(scenario_, true),
                                                   gs::BeliefMap(cells, gs::belief_model(scenario_)),
                                                   policies::make_policy(policy, scenario_, k),
                                                   std::vector<float>(3 * cells),
                                                   node.writer(t.uplink, dds::kAirPartition, dds::step_qos()),
                                                   node.reader(t.sensor, partition, dds::step_qos()),
                                                   node.reader(t.downlink, partition, dds::step_qos()),
                                                   node.reader(t.snapshot, partition, dds::step_qos())}));
      auto& u = *uavs_.back();
      waitset_.attach(u.frames);
      waitset_.attach(u.downlinks);
      waitset_.attach(u.snapshots);
    }
  }

  int run() {
    dds::wait_for(
        waitset_, [] {},
        [&] {
          // Our readers too: a frame written before they match would be lost.
          for (const auto& u : uavs_)
            if (u->uplink.matched() < 1 || u->frames.matched() < 1 || u->downlinks.matched() < 1) return false;
          return action_writer_.matched() >= 1;
        },
        milliseconds(30000), "swarm-sim to subscribe");
    hello_writer_.write(swarm_Hello{dds::kAgentRole, first_, count_, static_cast<std::int32_t>(getpid())});
    while (!run_over()) {
      waitset_.wait(milliseconds(100));
      pump();
      // Nothing would ever come again: say so rather than wait forever.
      if (action_writer_.matched() == 0 && !run_over()) {
        std::fprintf(stderr, "swarm-agent: the simulator left before the run was over (in episode %d); exiting\n",
                     episode_);
        return 1;
      }
    }
    dds_wait_for_acks(report_writer_.get(), DDS_SECS(5));
    return 0;
  }

 private:
  // A copy of an EpisodeStart, kept until the episode before it is finished.
  struct Start {
    int episode;
    std::uint64_t seed;
    std::vector<std::uint8_t> blocked;
    std::vector<std::int32_t> start_cells;
  };

  void pump() {
    start_reader_.take_each([&](const swarm_EpisodeStart& s) {
      const int cells = scenario_.grid_size * scenario_.grid_size;
      if (s.blocked._length != static_cast<std::uint32_t>(cells) ||
          s.start_cells._length != static_cast<std::uint32_t>(scenario_.uav_count))
        return refuse("an episode start", 0);
      for (std::uint32_t i = 0; i < s.start_cells._length; ++i)
        if (s.start_cells._buffer[i] < 0 || s.start_cells._buffer[i] >= cells) return refuse("an episode start", 0);
      starts_.push_back({s.episode, s.seed, {s.blocked._buffer, s.blocked._buffer + s.blocked._length},
                         {s.start_cells._buffer, s.start_cells._buffer + s.start_cells._length}});
    });
    command_reader_.take_each([&](const swarm_PolicyCommand& c) {
      for (auto& u : uavs_)
        if (u->id == c.uav) u->commands.push_back({c.id, c.policy});
    });
    if (episode_ >= 0) {
      for (auto& u : uavs_) pump(*u);
      if (!reported_ && all_done()) publish_report();
    }
    // A frame of a later episode whose start is known means the simulator has
    // moved on: this episode is over on board too (a late joiner may have
    // started a stale one; a slow agent misses only the last downlink).
    int newest_frame = -1;
    for (const auto& u : uavs_)
      for (const auto& f : u->held) newest_frame = std::max(newest_frame, f.episode);
    const bool known = std::any_of(starts_.begin(), starts_.end(), [&](const Start& s) { return s.episode == newest_frame; });
    if (episode_ >= 0 && newest_frame > episode_ && known) {
      if (!reported_) publish_report();
      starts_.erase(std::remove_if(starts_.begin(), starts_.end(), [&](const Start& s) { return s.episode < newest_frame; }),
                    starts_.end());
    }
    // A late joiner goes straight to the current episode.
    if (episode_ < 0 && starts_.size() > 1) starts_.erase(starts_.begin(), starts_.end() - 1);
    // The next episode starts only once this one is finished on board.
    while ((episode_ < 0 || reported_) && !starts_.empty()) {
      const Start next = starts_.front();
      starts_.erase(starts_.begin());
      if (next.episode > episode_) start_episode(next);
    }
  }

  void start_episode(const Start& s) {
    episode_ = s.episode;
    episode_seed_ = s.seed;
    reported_ = false;
    for (auto& u : uavs_) {
      const std::vector<std::uint8_t>& blocked = s.blocked;
      u->cell = s.start_cells.at(static_cast<std::size_t>(u->id));
      u->agent.reset(u->cell, blocked);
      u->replica.reset();
      u->policy->reset(core::derive_seed(s.seed, core::Stream::kPolicy, static_cast<std::uint64_t>(u->id)));
      u->next_seq = 1;
      u->linked = true;
      u->downs.clear();
      u->snaps.clear();
      u->last_frame = u->applied = 0;
      u->done = false;
      act(*u, 1);
    }
  }

  void pump(Uav& u) {
    const int cells = scenario_.grid_size * scenario_.grid_size;
    u.downlinks.take_each([&](const swarm_Downlink& d) {
      if (d.episode != episode_ || d.t <= u.applied) return;
      for (std::uint32_t i = 0; i < d.changed._length; ++i)
        if (d.changed._buffer[i].cell < 0 || d.changed._buffer[i].cell >= cells) return refuse("a downlink", d.t);
      u.downs[d.t] = {static_cast<bool>(d.done), static_cast<bool>(d.has_ack), static_cast<bool>(d.has_delta),
                      static_cast<bool>(d.snapshot), d.acked, d.decay,
                      {d.changed._buffer, d.changed._buffer + d.changed._length}};
    });
    u.snapshots.take_each([&](const swarm_BeliefSnapshot& s) {
      if (s.t <= u.applied) return;
      if (s.stored_t._length != static_cast<std::uint32_t>(cells) || s.stored_n._length != static_cast<std::uint32_t>(cells))
        return refuse("a snapshot", s.t);
      u.snaps[s.t] = {s.scale, s.inverse_scale, {s.stored_t._buffer, s.stored_t._buffer + cells},
                      {s.stored_n._buffer, s.stored_n._buffer + cells}};
    });
    u.frames.take_each([&](const swarm_SensorFrame& f) {
      Frame frame{f.episode, f.t, f.cell, static_cast<bool>(f.linked), f.acked,
                  {f.readings._buffer, f.readings._buffer + f.readings._length}};
      if (!valid_frame(frame)) return refuse("a sensor frame", f.t);
      u.held.push_back(std::move(frame));
    });
    // Frames of a later episode wait until this one is finished on board.
    while (!u.held.empty() && u.held.front().episode <= episode_) {
      const Frame frame = std::move(u.held.front());
      u.held.erase(u.held.begin());
      if (frame.episode < episode_) continue;
      apply_downlinks(u);  // what has come, before the next step's frame
      // Real time: a frame of a later step while this step's downlink is still
      // awaited: the UAV goes on (it stayed); the downlink is applied when it comes.
      if (u.waiting_for > 0 && frame.t > u.waiting_for) u.waiting_for = 0;
      on_frame(u, frame);
    }
    apply_downlinks(u);
    if (u.waiting_for == 0 || u.applied < u.waiting_for) return;
    if (!u.done) act(u, u.waiting_for + 1);
    u.waiting_for = 0;
  }

  // Brings the replica up to date with the downlinks (and snapshots) that
  // have come, strictly in step order and each only after its step's frame:
  // a delta applied out of order, or onto a replica that was to be replaced
  // by a snapshot, would leave it wrong until the UAV next re-entered
  // coverage. One writer sends a UAV's downlinks and one its snapshots, each
  // in order, so a later one come while an earlier is missing means the
  // earlier was lost (a reader slower than the writer's history): it is
  // skipped rather than waited for, and counted.
  void apply_downlinks(Uav& u) {
    while (u.applied < u.last_frame) {
      const int t = u.applied + 1;
      const auto down = u.downs.find(t);
      if (down == u.downs.end()) {
        if (u.downs.upper_bound(t) == u.downs.end()) return;  // not come yet
        ++lost_downlinks_, u.applied = t;
        continue;
      }
      // The simulator says whether a snapshot follows, so agent, simulator
      // and ground station cannot disagree about it.
      bool snapshot = down->second.snapshot;
      if (snapshot) {
        const auto s = u.snaps.find(t);
        if (s == u.snaps.end() && u.snaps.upper_bound(t) == u.snaps.end()) return;  // not come yet
        if (s == u.snaps.end()) ++lost_downlinks_;  // lost: the replica waits for the next snapshot
        else
          u.replica.assign_stored(s->second.scale, s->second.inverse_scale, s->second.stored_t.data(),
                                  s->second.stored_n.data(), static_cast<int>(s->second.stored_t.size()));
        snapshot = s != u.snaps.end();
      }
      finish_step(u, t, down->second, down->second.snapshot, snapshot, t == u.last_frame);
      u.applied = t;
      u.downs.erase(u.downs.begin(), u.downs.upper_bound(t));
      u.snaps.erase(u.snaps.begin(), u.snaps.upper_bound(t));
    }
  }

  bool valid_frame(const Frame& f) const {
    const int cells = scenario_.grid_size * scenario_.grid_size;
    if (f.cell < 0 || f.cell >= cells || f.t < 1) return false;
    for (const auto& r : f.readings)
      if (r.cell < 0 || r.cell >= cells || !gs::is_valid_mass({r.e.t, r.e.n, r.e.u})) return false;
    return true;
  }

  void refuse(const char* what, int t) {
    ++rejected_;
    std::fprintf(stderr, "swarm-agent: rejected %s for step %d: a cell outside the grid or a bad mass\n", what, t);
  }

  // §5.2–4 on board: the frame of step t brings the UAV's position, link and readings.
  void on_frame(Uav& u, const Frame& f) {
    // Only a restarted agent numbers below what the ground station has fused:
    // it goes on from there.
    if (f.acked >= u.next_seq) u.next_seq = f.acked + 1;
    u.cell = f.cell;
    u.linked = f.linked;
    u.agent.update_link(f.linked, u.replica);
    fresh_.clear();
    for (const auto& r : f.readings) {
      fresh_.push_back(dds::to_record(r));
      fresh_.back().seq = u.next_seq++;
    }
    hold_unacknowledged(u);  // the previous step's downlink never came
    if (f.linked) {
      send_uplink(u, f.t);
      u.in_flight = fresh_;
    } else {
      u.agent.keep(fresh_.data(), fresh_.size());
    }
    u.agent.end_step(scenario_.belief_decay);
    u.waiting_for = f.t;
    u.last_frame = f.t;
  }

  // How many of `records` (oldest first) an acknowledgement up to `acked` covers.
  template <class Records>
  static std::size_t acknowledged(const Records& records, std::uint64_t acked) {
    std::size_t covered = 0;
    while (covered < records.size() && records[covered].seq <= acked) ++covered;
    return covered;
  }

  // Readings sent in an uplink that no acknowledgement covered by the end of
  // their step (a late uplink, in real time): kept on board with the
  // buffered ones, resent with the next uplink, and counted as buffered, as
  // the ground station counts them synchronised when it fuses them late. In
  // lockstep every uplink is fused in its step, so nothing is held.
  void hold_unacknowledged(Uav& u) {
    if (u.in_flight.empty()) return;
    u.agent.hold(u.in_flight.data(), u.in_flight.size());
    u.in_flight.clear();
  }

  // Buffered records first, then this step's, each with its seq.
  void send_uplink(Uav& u, int t) {
    records_.clear();
    auto add = [&](const gs::EvidenceRecord& r) { records_.push_back(dds::to_message(r)); };
    u.agent.pending().for_each(add);
    for (const auto& r : fresh_) add(r);
    swarm_Uplink msg{};
    msg.episode = episode_;
    msg.uav = u.id;
    msg.t = t;
    dds::borrow(msg.records, records_);
    u.uplink.write(msg);
  }

  // The downlink of step t: drop what the ack covers (a late uplink's
  // records wait for a later ack) and bring the replica up to date (a
  // snapshot, when `snapshot_expected`, replaces it: `snapshot_applied` says
  // whether it came). At the latest frame's step (`current`), this step's
  // readings no ack covered are held on board; a downlink applied late (in
  // real time, after the next frame) finds them held already.
  void finish_step(Uav& u, int t, const Uav::Down& down, bool snapshot_expected, bool snapshot_applied, bool current) {
    if (down.has_ack) {
      u.agent.delivered(acknowledged(u.agent.pending(), down.acked));
      u.in_flight.erase(u.in_flight.begin(),
                        u.in_flight.begin() + static_cast<std::ptrdiff_t>(acknowledged(u.in_flight, down.acked)));
    }
    if (current) hold_unacknowledged(u);
    if (down.has_delta && !snapshot_expected) {
      for (const auto& c : down.changed) u.replica.set_stored(c.cell, c.t, c.n);
      u.replica.decay(down.decay);
    }
    if ((down.has_delta && !snapshot_expected) || snapshot_applied) trace_.write(episode_, t, u.id, u.replica.digest());
    if (down.done) u.done = true;
  }

  // A policy command takes effect at a tick boundary, just before a decision.
  // A policy that cannot be made leaves the old one in place.
  void apply_commands(Uav& u, int t) {
    for (const auto& [id, spec] : u.commands) {
      swarm_PolicyAck ack{};
      ack.uav = u.id;
      ack.id = id;
      std::string message;
      try {
        auto next = policies::make_policy(spec, scenario_, u.id);
        next->reset(core::derive_seed(episode_seed_ + static_cast<std::uint64_t>(t), core::Stream::kPolicy,
                                      static_cast<std::uint64_t>(u.id)));
        u.policy = std::move(next);
        ack.ok = true;
        message = "policy " + spec + " in force from step " + std::to_string(t) + " of episode " +
                  std::to_string(episode_);
      } catch (const std::exception& e) {
        ack.ok = false;
        message = std::string("kept ") + u.policy->name() + ": " + e.what();
      }
      const std::string name = u.policy->name();
      ack.policy = const_cast<char*>(name.c_str());
      ack.message = const_cast<char*>(message.c_str());
      policy_ack_writer_.write(ack);
    }
    u.commands.clear();
  }

  // §5.9 and the policy: observe, decide, send the action of step t.
  void act(Uav& u, int t) {
    if (!u.commands.empty()) apply_commands(u, t);
    u.agent.observe(u.cell, t - 1, [&] {
      u.replica.write_planes(u.planes.data());
      return u.planes.data();
    });
    const int move = u.policy->act(u.agent.observation().view());
    // A slow on-board computer: a fixed delay, plus a uniform jitter (seeded
    // per process, so a run's delays repeat) that varies which steps are late.
    milliseconds delay = decision_delay_;
    if (decision_jitter_.count() > 0) delay += milliseconds(jitter_rng_() % (decision_jitter_.count() + 1));
    if (delay.count() > 0) std::this_thread::sleep_for(delay);
    action_writer_.write(swarm_Action{episode_, u.id, t, move});
  }

  // The last episode is finished and reported on board.
  bool run_over() const { return reported_ && episode_ == episodes_ - 1; }

  bool all_done() const {
    for (const auto& u : uavs_)
      if (!u->done) return false;
    return true;
  }

  void publish_report() {
    if (lost_downlinks_ > 0)
      std::fprintf(stderr,
                   "swarm-agent: episode %d: %lld downlinks or snapshots lost (this agent was slower than the writers' "
                   "history of %d); its replicas waited for the next snapshot\n",
                   episode_, lost_downlinks_, dds::kWriterDepth);
    lost_downlinks_ = 0;
    swarm_EpisodeReport report{};
    report.role = dds::kAgentRole;
    report.episode = episode_;
    for (const auto& u : uavs_) {
      report.records_buffered += u->agent.records_buffered();
      report.records_dropped += u->agent.records_dropped();
    }
    report.verified = count_;  // how many UAVs this report covers
    report_writer_.write(report);
    reported_ = true;
    ++finished_episodes_;
  }

  dds::Node& node_;
  core::Scenario scenario_;
  int episodes_;
  int first_, count_;
  milliseconds decision_delay_, decision_jitter_;
  std::minstd_rand jitter_rng_;
  dds::WaitSet waitset_;
  std::vector<std::unique_ptr<Uav>> uavs_;
  std::vector<Start> starts_;
  std::vector<gs::EvidenceRecord> fresh_;
  std::vector<swarm_EvidenceMsg> records_;
  int episode_ = -1;
  long long rejected_ = 0;
  long long lost_downlinks_ = 0;  // downlinks or snapshots skipped: a later one came first (see apply_downlinks)
  std::uint64_t episode_seed_ = 0;
  bool reported_ = false;
  int finished_episodes_ = 0;
  dds::Writer<swarm_Action> action_writer_;
  dds::Writer<swarm_Hello> hello_writer_;
  dds::Writer<swarm_EpisodeReport> report_writer_;
  dds::Reader<swarm_EpisodeStart> start_reader_;
  dds::Reader<swarm_PolicyCommand> command_reader_;
  dds::Writer<swarm_PolicyAck> policy_ack_writer_;
  dds::MapTrace trace_;  // SWARM_TRACE_MAPS: each replica's digest a step, for tests
};

// "3" or "0-15".
std::pair<int, int> parse_range(const std::string& text, int uav_count) {
  const auto dash = text.find('-');
  const std::string a = text.substr(0, dash), b = dash == std::string::npos ? a : text.substr(dash + 1);
  const bool digits = !a.empty() && !b.empty() && a.find_first_not_of("0123456789") == std::string::npos &&
                      b.find_first_not_of("0123456789") == std::string::npos && a.size() < 7 && b.size() < 7;
  const int first = digits ? std::stoi(a) : -1;
  const int last = digits ? std::stoi(b) : -1;
  if (first < 0 || last < first || last >= uav_count)
    throw std::invalid_argument("--uav " + text + ": expected K or A-B with 0 <= A <= B < " + std::to_string(uav_count));
  return {first, last - first + 1};
}

}  // namespace

int main(int argc, char** argv) {
  return swarm::dds::guarded_main("swarm-agent", [&] {
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (!args.empty() && args[0] == "--help") {
      std::puts("usage: swarm-agent --uav K|A-B [--policy random|greedy|torch:PATH|torch-argmax:PATH] [--domain D] "
                "[--decision-delay-ms T] [--decision-jitter-ms J] [--secure DIR]");
      return 0;
    }
    const std::string uav = swarm::dds::option(args, "--uav", "");
    if (uav.empty()) throw std::invalid_argument("--uav K|A-B is required");
    const milliseconds delay(swarm::dds::integer_option(args, "--decision-delay-ms", 0, 0, 600000));
    const milliseconds jitter(swarm::dds::integer_option(args, "--decision-jitter-ms", 0, 0, 600000));
    const std::string policy = swarm::dds::option(args, "--policy", "greedy");
    // The identity of the process whose first UAV is K (parse_range checks the rest).
    swarm::dds::secure_if_asked(args, swarm::dds::agent_identity(std::atoi(uav.c_str())));
    swarm::dds::Node node(static_cast<int>(swarm::dds::integer_option(args, "--domain", 0, 0, 232)));
    const auto published = swarm::dds::await_scenario(node, std::chrono::milliseconds(30000));
    const auto [first, count] = parse_range(uav, published.scenario.uav_count);
    return AgentProcess(node, published, first, count, policy, delay, jitter).run();
  });
}
