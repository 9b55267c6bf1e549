// swarm-gs: the ground-station process, a thin adapter between the topics and
// gs::StationProtocol (ground_station/station_protocol.hpp), which holds the
// only global belief map and fuses each delivered record exactly once.
//
// With --journal FILE it writes every tick close to FILE before processing it,
// and a ground station started again on the same FILE replays it and goes on
// where the dead one stopped (ground_station/journal.hpp).
//
//   swarm-gs [--domain D] [--journal FILE] [--secure DIR]
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "ground_station/journal.hpp"
#include "ground_station/station_protocol.hpp"
#include "idl/messages.hpp"
#include "idl/process.hpp"

namespace {

using namespace swarm;
using std::chrono::milliseconds;

// The adapter between gs::StationProtocol and the topics.
class GroundStationProcess final : public gs::StationOutbox {
 public:
  GroundStationProcess(dds::Node& node, const dds::PublishedScenario& published, const std::string& journal_path)
      : scenario_(published.scenario), journal_(open_journal(journal_path)), waitset_(node.participant()),
        protocol_(scenario_, published.episodes, journal_.get(), *this) {
    const auto& t = node.topics();
    claims_writer_ = node.writer(t.claims, dds::kGroundPartition, dds::step_qos());
    snapshot_writer_ = node.writer(t.snapshot, dds::kGroundPartition, dds::step_qos());
    report_writer_ = node.writer(t.episode_report, "", dds::durable_qos());
    hello_writer_ = node.writer(t.hello, "", dds::durable_qos());
    close_reader_ = node.reader(t.tick_close, dds::kGroundPartition, dds::step_qos());
    foreign_reader_ = node.reader(t.uplink, dds::kGroundPartition, dds::step_qos());
    waitset_.attach(close_reader_);
    waitset_.attach(foreign_reader_);
    if (journal_ && protocol_.episode() >= 0)
      std::fprintf(stderr, "swarm-gs: recovered from %s: episode %d, %d ticks replayed%s\n", journal_->path().c_str(),
                   protocol_.episode(), protocol_.tick(), protocol_.reported() ? ", the episode over" : "");
  }

  int run() {
    dds::wait_for(waitset_, [] {}, [&] { return claims_writer_.matched() >= 1; }, milliseconds(30000),
                  "swarm-sim to subscribe");
    protocol_.resume();
    hello_writer_.write(swarm_Hello{dds::kGroundStationRole, 0, 0, static_cast<std::int32_t>(getpid())});
    while (!protocol_.finished()) {
      waitset_.wait(milliseconds(100));
      close_reader_.take_each([&](const swarm_TickClose& c) {
        dds::from_dds(c, close_);
        protocol_.on_tick_close(close_);
      });
      foreign_reader_.take_each([&](const swarm_UplinkBundle& b) {
        for (std::uint32_t i = 0; i < b.uplinks._length; ++i) {
          dds::from_dds(b.uplinks._buffer[i], foreign_);
          protocol_.on_foreign_uplink(foreign_);
        }
      });
      if (claims_writer_.matched() == 0 && !protocol_.finished()) {  // nothing would ever come again
        std::fprintf(stderr, "swarm-gs: the simulator left before the run was over (in episode %d); exiting\n",
                     protocol_.episode());
        return 1;
      }
    }
    const dds_return_t flushed = dds_wait_for_acks(report_writer_.get(), DDS_SECS(5));
    if (flushed != DDS_RETCODE_OK)
      std::fprintf(stderr, "swarm-gs: note: the last episode report was not acknowledged before exit (%s)\n",
                   dds_strretcode(flushed));
    return 0;
  }

 private:
  static std::unique_ptr<gs::Journal> open_journal(const std::string& path) {
    if (path.empty()) return nullptr;
    auto journal = std::make_unique<gs::Journal>(path);
    const auto& note = journal->recovered().note;
    if (!note.empty()) std::fprintf(stderr, "swarm-gs: journal %s: %s\n", path.c_str(), note.c_str());
    return journal;
  }

  void claims(const msg::Claims& claims) override { claims_writer_.write(encoder_.claims(claims)); }

  void snapshot(const msg::Snapshot& snapshot) override { snapshot_writer_.write(encoder_.snapshot(snapshot)); }

  void report(const gs::StationReport& r) override {
    swarm_EpisodeReport report{};
    report.role = dds::kGroundStationRole;
    report.episode = r.episode;
    report.digest = r.digest;
    report.records_synced = r.synced;
    report.conflicts = r.conflicts;
    report.rejected = r.rejected;
    report.duplicates = r.duplicates;
    report.fused = r.fused;
    report.given_up = r.given_up;
    report.out_of_sequence = r.out_of_sequence;
    report.acked = r.acked;
    report.samples_written = dds::take_samples_written();
    std::vector<double> reliability = r.reliability;
    dds::borrow(report.reliability, reliability);
    report.events = const_cast<char*>("");
    report_writer_.write(report);
    dds::release_free_heap();
  }

  void processed(int episode, int t, const evidence::BeliefMap& map) override {
    if (trace_.enabled()) trace_.write(episode, t, -1, map.digest());
  }

  void refused(const char* what, int t) override { std::fprintf(stderr, "swarm-gs: rejected %s for step %d\n", what, t); }

  core::Scenario scenario_;
  std::unique_ptr<gs::Journal> journal_;
  dds::WaitSet waitset_;
  dds::Encoder encoder_;
  msg::TickClose close_;  // the last taken, its storage reused
  msg::Uplink foreign_;
  dds::MapTrace trace_{"gs"};
  dds::Writer<swarm_Claims> claims_writer_;
  dds::Writer<swarm_BeliefSnapshot> snapshot_writer_;
  dds::Writer<swarm_EpisodeReport> report_writer_;
  dds::Writer<swarm_Hello> hello_writer_;
  dds::Reader<swarm_TickClose> close_reader_;
  dds::Reader<swarm_UplinkBundle> foreign_reader_;
  gs::StationProtocol protocol_;  // last: built once the writers it sends on exist
};

}  // namespace

int main(int argc, char** argv) {
  return swarm::dds::guarded_main("swarm-gs", [&] {
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (!args.empty() && args[0] == "--help") {
      std::puts("usage: swarm-gs [--domain D] [--journal FILE] [--secure DIR] [--interface NAME --peers A,B,... [--participants N]] "
                "[--wire-loss PERMILLE]");
      return 0;
    }
    const std::string journal = swarm::dds::option(args, "--journal", "");
    swarm::dds::network_if_asked(args);
    swarm::dds::secure_if_asked(args, "ground-station");
    swarm::dds::Node node(static_cast<int>(swarm::dds::integer_option(args, "--domain", 0, 0, 232)));
    swarm::dds::reuse_heap_for_large_samples();
    const auto published = swarm::dds::await_scenario(node, std::chrono::milliseconds(30000));
    return GroundStationProcess(node, published, journal).run();
  });
}
