// swarm-agent: the on-board process of one or more UAVs, a thin adapter
// between the topics and agents::AgentProtocol (agents/agent_protocol.hpp),
// which keeps each UAV's buffer, freshness index and replica of the belief and
// builds its observation; this process runs its policy.
//
//   swarm-agent --uav K|A-B [--policy SPEC] [--domain D] [--decision-delay-ms T]
#include <unistd.h>

#include <random>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "agents/agent_protocol.hpp"
#include "core/rng.hpp"
#include "idl/messages.hpp"
#include "idl/process.hpp"
#include "idl/security.hpp"
#include "policies/policy.hpp"

namespace {

using namespace swarm;
using std::chrono::milliseconds;

// One hosted UAV's policy and its partition's readers: the simulator sends
// the bundles of this process on its first UAV's partition, and on another's
// when that UAV has a host of its own (a process started for it alone).
struct UavEnds {
  int id;
  std::unique_ptr<policies::Policy> policy;
  dds::Reader<swarm_SensorBundle> frames;
  dds::Reader<swarm_DownlinkBundle> downlinks;
  std::vector<std::pair<int, std::string>> commands{};  // policy commands waiting for a tick
};

// The adapter between agents::AgentProtocol and the topics; it owns the policies.
class AgentProcess final : public agents::AgentOutbox {
 public:
  AgentProcess(dds::Node& node, const dds::PublishedScenario& published, int first, int count,
               const std::string& policy, milliseconds decision_delay, milliseconds decision_jitter)
      : scenario_(published.scenario), first_(first), count_(count), decision_delay_(decision_delay),
        decision_jitter_(decision_jitter), jitter_rng_(static_cast<std::uint32_t>(first) + 1),
        waitset_(node.participant()), trace_("agent-" + std::to_string(first)),
        protocol_(scenario_, published.episodes, first, count, *this) {
    const auto& t = node.topics();
    action_writer_ = node.writer(t.action, "", dds::action_qos());
    hello_writer_ = node.writer(t.hello, "", dds::durable_qos());
    report_writer_ = node.writer(t.episode_report, "", dds::durable_qos());
    start_reader_ = node.reader(t.episode_start, "", dds::durable_qos());
    command_reader_ = node.reader(t.policy_command, "", dds::durable_qos());
    policy_ack_writer_ = node.writer(t.policy_ack, "", dds::durable_qos());
    uplink_writer_ = node.writer(t.uplink, dds::kAirPartition, dds::step_qos());
    delta_reader_ = node.reader(t.map_delta, dds::kMapPartition, dds::step_qos());
    snapshot_reader_ = node.reader(t.snapshot, dds::kMapPartition, dds::step_qos());
    waitset_.attach(command_reader_);
    waitset_.attach(start_reader_);
    waitset_.attach(delta_reader_);
    waitset_.attach(snapshot_reader_);
    for (int k = first; k < first + count; ++k) {
      const std::string partition = dds::uav_partition(k);
      uavs_.push_back(UavEnds{k, policies::make_policy(policy, scenario_, k),
                              node.reader(t.sensor, partition, dds::step_qos()),
                              node.reader(t.downlink, partition, dds::step_qos())});
      auto& u = uavs_.back();
      waitset_.attach(u.frames);
      waitset_.attach(u.downlinks);
    }
  }

  int run() {
    dds::wait_for(
        waitset_, [] {},
        [&] {
          // Our readers too: a frame written before they match would be lost.
          for (const auto& u : uavs_)
            if (u.frames.matched() < 1 || u.downlinks.matched() < 1) return false;
          return uplink_writer_.matched() >= 1 && delta_reader_.matched() >= 1 && snapshot_reader_.matched() >= 1 &&
                 action_writer_.matched() >= 1;
        },
        milliseconds(30000), "swarm-sim to subscribe");
    hello_writer_.write(swarm_Hello{dds::kAgentRole, first_, count_, static_cast<std::int32_t>(getpid())});
    while (!protocol_.run_over()) {
      waitset_.wait(milliseconds(100));
      pump();
      // Nothing would ever come again: say so rather than wait forever.
      if (action_writer_.matched() == 0 && !protocol_.run_over()) {
        std::fprintf(stderr, "swarm-agent: the simulator left before the run was over (in episode %d); exiting\n",
                     protocol_.episode());
        return 1;
      }
    }
    const dds_return_t flushed = dds_wait_for_acks(report_writer_.get(), DDS_SECS(5));
    if (flushed != DDS_RETCODE_OK)
      std::fprintf(stderr, "swarm-agent: note: the last episode report was not acknowledged before exit (%s)\n",
                   dds_strretcode(flushed));
    return 0;
  }

 private:
  // Everything that came, to the protocol. A UAV's own topics are taken only
  // in an episode: until the first start is known they wait in their readers.
  void pump() {
    start_reader_.take_each([&](const swarm_EpisodeStart& s) { protocol_.on_start(dds::from_dds(s)); });
    command_reader_.take_each([&](const swarm_PolicyCommand& c) {
      for (auto& u : uavs_)
        if (u.id == c.uav) u.commands.push_back({c.id, c.policy});
    });
    if (protocol_.in_episode()) {
      delta_reader_.take_each([&](const swarm_MapDelta& d) {
        dds::from_dds(d, delta_);
        protocol_.on_map_delta(delta_);
      });
      snapshot_reader_.take_each([&](const swarm_BeliefSnapshot& s) { protocol_.on_snapshot(dds::from_dds(s)); });
      for (auto& u : uavs_) {
        u.downlinks.take_each([&](const swarm_DownlinkBundle& b) {
          for (std::uint32_t j = 0; j < b.downlinks._length; ++j) {
            const int i = protocol_.index_of(b.downlinks._buffer[j].uav);
            if (i >= 0) protocol_.on_downlink(i, dds::from_dds(b.downlinks._buffer[j], b.episode, b.t));
          }
        });
        u.frames.take_each([&](const swarm_SensorBundle& b) {
          for (std::uint32_t j = 0; j < b.frames._length; ++j) {
            const int i = protocol_.index_of(b.frames._buffer[j].uav);
            if (i >= 0) protocol_.on_frame(i, dds::from_dds(b.frames._buffer[j]));
          }
        });
      }
      for (int i = 0; i < count_; ++i) protocol_.advance(i);
    }
    protocol_.settle();  // a new episode's first actions are decided here
    send_bundles();
  }

  // What the UAVs sent in this pass, one message each way: the uplinks first
  // (the simulator relays them in this step), then the actions of the next.
  void send_bundles() {
    if (!uplinks_.empty()) uplink_writer_.write(uplinks_.sample());
    uplinks_.clear();
    if (!actions_.empty()) action_writer_.write(actions_.sample());
    actions_.clear();
  }

  UavEnds& ends(int uav) { return uavs_[static_cast<std::size_t>(uav - first_)]; }

  void uplink(const msg::Uplink& uplink) override { uplinks_.add(uplink); }

  void episode_started(int uav, std::uint64_t seed) override {
    ends(uav).policy->reset(core::derive_seed(seed, core::Stream::kPolicy, static_cast<std::uint64_t>(uav)));
  }

  // The policy decides. A slow on-board computer: a fixed delay, plus a
  // uniform jitter (seeded per process, so a run's delays repeat) that varies
  // which steps are late.
  void act(int uav, int t, const agents::ObservationView& observation) override {
    auto& u = ends(uav);
    if (!u.commands.empty()) apply_commands(u, t);
    const int move = u.policy->act(observation);
    milliseconds delay = decision_delay_;
    if (decision_jitter_.count() > 0) delay += milliseconds(jitter_rng_() % (decision_jitter_.count() + 1));
    if (delay.count() > 0) std::this_thread::sleep_for(delay);
    actions_.add(msg::Action{protocol_.episode(), uav, t, move});
  }

  // A policy command takes effect at a tick boundary, just before a decision.
  // A policy that cannot be made leaves the old one in place.
  void apply_commands(UavEnds& u, int t) {
    for (const auto& [id, spec] : u.commands) {
      swarm_PolicyAck ack{};
      ack.uav = u.id;
      ack.id = id;
      std::string message;
      try {
        auto next = policies::make_policy(spec, scenario_, u.id);
        next->reset(core::derive_seed(protocol_.episode_seed() + static_cast<std::uint64_t>(t), core::Stream::kPolicy,
                                      static_cast<std::uint64_t>(u.id)));
        u.policy = std::move(next);
        ack.ok = true;
        message = "policy " + spec + " in force from step " + std::to_string(t) + " of episode " +
                  std::to_string(protocol_.episode());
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

  void report(const agents::AgentReport& r) override {
    if (r.lost_downlinks > 0)
      std::fprintf(stderr,
                   "swarm-agent: episode %d: %lld downlinks or snapshots lost (this agent was slower than the writers' "
                   "history of %d); its replicas waited for the next snapshot\n",
                   r.episode, r.lost_downlinks, dds::kWriterDepth);
    swarm_EpisodeReport report{};
    report.role = dds::kAgentRole;
    report.episode = r.episode;
    report.records_buffered = r.buffered;
    report.records_dropped = r.dropped;
    report.records_resent = r.resent;
    report.verified = r.uavs;  // how many UAVs this report covers
    report.samples_written = dds::take_samples_written();
    report_writer_.write(report);
    dds::release_free_heap();
  }

  void replica_updated(int episode, int t, int uav, const evidence::BeliefMap& replica) override {
    if (trace_.enabled()) trace_.write(episode, t, uav, replica.digest());
  }

  void refused(const char* what, int t) override {
    std::fprintf(stderr, "swarm-agent: rejected %s for step %d: a cell outside the grid, a bad mass or a bad length\n",
                 what, t);
  }

  core::Scenario scenario_;
  int first_, count_;
  milliseconds decision_delay_, decision_jitter_;
  std::minstd_rand jitter_rng_;
  dds::WaitSet waitset_;
  dds::MapTrace trace_;  // SWARM_TRACE_MAPS: each replica's digest a step, for tests
  dds::UplinkBundler uplinks_;
  dds::ActionBundler actions_;
  msg::MapDelta delta_;  // the last taken, its storage reused
  std::vector<UavEnds> uavs_;
  dds::Writer<swarm_UplinkBundle> uplink_writer_;
  dds::Reader<swarm_MapDelta> delta_reader_;
  dds::Reader<swarm_BeliefSnapshot> snapshot_reader_;
  dds::Writer<swarm_ActionBundle> action_writer_;
  dds::Writer<swarm_Hello> hello_writer_;
  dds::Writer<swarm_EpisodeReport> report_writer_;
  dds::Reader<swarm_EpisodeStart> start_reader_;
  dds::Reader<swarm_PolicyCommand> command_reader_;
  dds::Writer<swarm_PolicyAck> policy_ack_writer_;
  agents::AgentProtocol protocol_;  // last: the ends it sends on are built before it acts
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
      std::puts("usage: swarm-agent --uav K|A-B [--policy least-visited|coverage-greedy|lawnmower|random|torch:PATH|torch-argmax:PATH] [--domain D] "
                "[--decision-delay-ms T] [--decision-jitter-ms J] [--secure DIR] "
                "[--interface NAME --peers A,B,... [--participants N]] [--wire-loss PERMILLE]");
      return 0;
    }
    const std::string uav = swarm::dds::option(args, "--uav", "");
    if (uav.empty()) throw std::invalid_argument("--uav K|A-B is required");
    const milliseconds delay(swarm::dds::integer_option(args, "--decision-delay-ms", 0, 0, 600000));
    const milliseconds jitter(swarm::dds::integer_option(args, "--decision-jitter-ms", 0, 0, 600000));
    const std::string policy = swarm::dds::option(args, "--policy", "coverage-greedy");
    // The identity of the process whose first UAV is K (parse_range checks the rest).
    swarm::dds::network_if_asked(args);
    swarm::dds::secure_if_asked(args, swarm::dds::agent_identity(std::atoi(uav.c_str())));
    swarm::dds::Node node(static_cast<int>(swarm::dds::integer_option(args, "--domain", 0, 0, 232)));
    swarm::dds::reuse_heap_for_large_samples();
    const auto published = swarm::dds::await_scenario(node, std::chrono::milliseconds(30000));
    const auto [first, count] = parse_range(uav, published.scenario.uav_count);
    return AgentProcess(node, published, first, count, policy, delay, jitter).run();
  });
}
