// swarm-gs: the ground-station process. Holds the only global belief map and
// fuses each delivered evidence record exactly once, in the canonical order of
// MODEL.md §5 (UAV by UAV, in the order recorded), whatever order the records
// arrive in. Rejects and counts records that must not reach the map.
//
//   swarm-gs [--domain D]
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "ground_station/ground_station.hpp"
#include "idl/process.hpp"

namespace {

using namespace swarm;
using std::chrono::milliseconds;

struct Record {
  std::uint64_t seq;
  gs::EvidenceRecord record;
};
struct UplinkCopy {
  int uav;
  std::uint64_t last_seq;  // highest seq the message carried, kept or not
  std::vector<Record> records;
};
struct Close {
  std::vector<int> uavs, cells;         // linked UAVs and positions: claims, acks
  std::vector<int> uplink_uavs;         // uplinks relayed for the step
  std::vector<std::uint64_t> last_seq;  // and the highest seq of each
};

class GroundStationProcess {
 public:
  GroundStationProcess(dds::Node& node, const dds::PublishedScenario& published)
      : node_(node),
        scenario_(published.scenario),
        episodes_(published.episodes),
        ground_(scenario_),
        waitset_(node.participant()) {
    const auto& t = node.topics();
    claims_writer_ = node.writer(t.claims, dds::kGroundPartition, dds::step_qos());
    ack_writer_ = node.writer(t.ack, dds::kGroundPartition, dds::step_qos());
    delta_writer_ = node.writer(t.delta, dds::kGroundPartition, dds::step_qos());
    snapshot_writer_ = node.writer(t.snapshot, dds::kGroundPartition, dds::step_qos());
    report_writer_ = node.writer(t.episode_report, "", dds::durable_qos());
    hello_writer_ = node.writer(t.hello, "", dds::durable_qos());
    uplink_reader_ = node.reader(t.uplink, dds::kGroundPartition, dds::step_qos());
    close_reader_ = node.reader(t.tick_close, dds::kGroundPartition, dds::step_qos());
    step_reader_ = node.reader(t.step_report, "", dds::step_qos());
    waitset_.attach(uplink_reader_);
    waitset_.attach(close_reader_);
    waitset_.attach(step_reader_);
    changed_stamp_.assign(scenario_.grid_size * scenario_.grid_size, 0);
  }

  int run() {
    dds::wait_for(waitset_, [] {}, [&] { return claims_writer_.matched() >= 1 && delta_writer_.matched() >= 1; },
                  milliseconds(30000), "swarm-sim to subscribe");
    swarm_Hello hello{dds::kGroundStationRole, 0, 0, static_cast<std::int32_t>(getpid())};
    hello_writer_.write(hello);
    while (finished_episodes_ < episodes_) {
      waitset_.wait(milliseconds(100));
      pump();
    }
    dds_wait_for_acks(report_writer_.get(), DDS_SECS(5));
    return 0;
  }

 private:
  void pump() {
    // Messages name their episode: the first of a new one starts it, whatever
    // topic it came on (topics are not ordered with respect to each other).
    uplink_reader_.take_each([&](const swarm_Uplink& u) {
      if (u.episode > episode_) start_episode(u.episode);
      if (u.episode == episode_) receive(u);
    });
    close_reader_.take_each([&](const swarm_TickClose& c) {
      if (c.episode > episode_) start_episode(c.episode);
      if (c.episode != episode_) return;
      closes_[c.t] = Close{{c.linked_uavs._buffer, c.linked_uavs._buffer + c.linked_uavs._length},
                           {c.linked_cells._buffer, c.linked_cells._buffer + c.linked_cells._length},
                           {c.uplink_uavs._buffer, c.uplink_uavs._buffer + c.uplink_uavs._length},
                           {c.last_seq._buffer, c.last_seq._buffer + c.last_seq._length}};
    });
    while (ready(tick_ + 1)) process_tick(++tick_);
    step_reader_.take_each([&](const swarm_StepReport& r) {
      if (r.done && r.episode == episode_ && !reported_) publish_report();
    });
  }

  void start_episode(int episode) {
    if (episode_ >= 0 && !reported_) publish_report();  // the last episode ended
    episode_ = episode;
    reported_ = false;
    ground_.reset();
    tick_ = 0;
    fused_upto_.assign(scenario_.uav_count, 0);
    linked_before_.assign(scenario_.uav_count, 1);  // every UAV starts in range with the fresh map
    pending_.clear();
    closes_.clear();
    rejected_ = duplicates_ = fused_ = 0;
  }

  bool valid_record(const swarm_EvidenceMsg& r) const {
    const gs::Mass m{r.e.t, r.e.n, r.e.u};
    return r.cell >= 0 && r.cell < scenario_.grid_size * scenario_.grid_size && r.t_obs >= 1 &&
           gs::is_valid_mass(m);
  }

  // Checks and keeps an uplink until its step is processed; what must not
  // reach the map is counted here.
  void receive(const swarm_Uplink& u) {
    if (u.uav < 0 || u.uav >= scenario_.uav_count) {
      rejected_ += u.records._length;
      return;
    }
    UplinkCopy copy{u.uav, 0, {}};
    for (std::uint32_t i = 0; i < u.records._length; ++i) {
      const auto& r = u.records._buffer[i];
      copy.last_seq = std::max<std::uint64_t>(copy.last_seq, r.seq);
      if (!valid_record(r) || r.t_obs > std::max(u.t, tick_ + 1)) {
        ++rejected_;
        continue;
      }
      if (r.seq <= fused_upto_[u.uav]) {
        ++duplicates_;
        continue;
      }
      copy.records.push_back({r.seq, {r.cell, r.t_obs, {r.e.t, r.e.n, r.e.u}}});
    }
    // An uplink for a step already processed joins the next step.
    pending_[std::max(u.t, tick_ + 1)].push_back(std::move(copy));
  }

  bool ready(int t) const {
    const auto close = closes_.find(t);
    if (close == closes_.end()) return false;
    // Each linked UAV's uplink as the simulator relayed it, recognised by its
    // highest seq: a foreign message for the same UAV and step does not count.
    const auto uplinks = pending_.find(t);
    const Close& c = close->second;
    for (std::size_t i = 0; i < c.uplink_uavs.size(); ++i) {
      bool have = false;
      if (uplinks != pending_.end())
        for (const auto& u : uplinks->second) have = have || (u.uav == c.uplink_uavs[i] && u.last_seq == c.last_seq[i]);
      if (!have) return false;
    }
    return true;
  }

  void process_tick(int t) {
    const Close close = closes_[t];
    const auto& uavs = close.uavs;
    const auto& cells = close.cells;
    auto& uplinks = pending_[t];
    ++stamp_;
    changed_.clear();
    ground_.begin_step();
    // Canonical order: UAV by UAV, each one's uplinks as they came, records as
    // recorded. Only uplinks the simulator relayed for this step are fused.
    std::vector<int> senders = close.uplink_uavs;
    std::sort(senders.begin(), senders.end());
    senders.erase(std::unique(senders.begin(), senders.end()), senders.end());
    for (int uav : senders)
      for (const auto& u : uplinks)
        if (u.uav == uav) fuse(u);
    std::vector<core::Cell> positions;
    const core::Grid grid(scenario_.grid_size);
    for (int cell : cells) positions.push_back(grid.cell(cell));
    claimed_.clear();
    ground_.claim(positions.data(), positions.size(), [&](int cell) {
      claimed_.push_back(cell);
      mark_changed(cell);
    });
    publish_delta(t);
    ground_.decay();
    publish_claims(t);
    std::vector<std::uint8_t> linked(scenario_.uav_count, 0);
    for (int uav : uavs) {
      linked[uav] = 1;
      ack_writer_.write(swarm_Ack{episode_, uav, t, fused_upto_[uav]});
      // Back in range (or back from a lost agent): it missed deltas.
      if (!linked_before_[uav]) publish_snapshot(uav, t);
    }
    linked_before_ = linked;
    pending_.erase(t);
    closes_.erase(t);
  }

  void fuse(const UplinkCopy& u) {
    for (const auto& r : u.records) {
      if (r.seq <= fused_upto_[u.uav]) {  // the same record delivered twice
        ++duplicates_;
        continue;
      }
      ground_.deliver(r.record, tick_);
      fused_upto_[u.uav] = r.seq;
      ++fused_;
      mark_changed(r.record.cell);
    }
  }

  void mark_changed(int cell) {
    if (changed_stamp_[cell] == stamp_) return;
    changed_stamp_[cell] = stamp_;
    changed_.push_back(cell);
  }

  void publish_delta(int t) {
    std::vector<swarm_StoredCell> cells;
    const auto& map = ground_.map();
    for (int cell : changed_) cells.push_back({cell, map.stored_t(cell), map.stored_n(cell)});
    swarm_BeliefDelta delta{};
    delta.t = t;
    delta.decay = scenario_.belief_decay;
    dds::borrow(delta.cells, cells);
    delta_writer_.write(delta);
  }

  void publish_claims(int t) {
    swarm_Claims claims{};
    claims.episode = episode_;
    claims.t = t;
    claims.evidence_gain = ground_.evidence_gain();
    claims.conflicts = ground_.conflicts();
    claims.synced = ground_.synced();
    dds::borrow(claims.cells, claimed_);
    claims_writer_.write(claims);
  }

  void publish_snapshot(int uav, int t) {
    const auto& map = ground_.map();
    std::vector<double> stored_t(map.cells()), stored_n(map.cells());
    for (int c = 0; c < map.cells(); ++c) stored_t[c] = map.stored_t(c), stored_n[c] = map.stored_n(c);
    swarm_BeliefSnapshot snapshot{};
    snapshot.uav = uav;
    snapshot.t = t;
    snapshot.scale = map.scale();
    snapshot.inverse_scale = map.inverse_scale();
    dds::borrow(snapshot.stored_t, stored_t);
    dds::borrow(snapshot.stored_n, stored_n);
    snapshot_writer_.write(snapshot);
  }

  void publish_report() {
    swarm_EpisodeReport report{};
    report.role = dds::kGroundStationRole;
    report.episode = episode_;
    report.digest = ground_.map().digest();
    report.records_synced = ground_.synced();
    report.conflicts = ground_.conflicts();
    report.rejected = rejected_;
    report.duplicates = duplicates_;
    report.fused = fused_;
    for (const auto upto : fused_upto_) report.acked += static_cast<long long>(upto);
    report.events = const_cast<char*>("");
    report_writer_.write(report);
    reported_ = true;
    ++finished_episodes_;
  }

  dds::Node& node_;
  core::Scenario scenario_;
  int episodes_;
  gs::GroundStation ground_;
  dds::WaitSet waitset_;
  int episode_ = -1;
  bool reported_ = false;
  int tick_ = 0;
  int finished_episodes_ = 0;
  std::vector<std::uint64_t> fused_upto_;
  std::vector<std::uint8_t> linked_before_;
  std::map<int, std::vector<UplinkCopy>> pending_;
  std::map<int, Close> closes_;
  std::vector<std::uint64_t> changed_stamp_;
  std::uint64_t stamp_ = 0;
  std::vector<int> changed_;
  std::vector<std::int32_t> claimed_;
  long long rejected_ = 0, duplicates_ = 0, fused_ = 0;
  dds::Writer<swarm_Claims> claims_writer_;
  dds::Writer<swarm_Ack> ack_writer_;
  dds::Writer<swarm_BeliefDelta> delta_writer_;
  dds::Writer<swarm_BeliefSnapshot> snapshot_writer_;
  dds::Writer<swarm_EpisodeReport> report_writer_;
  dds::Writer<swarm_Hello> hello_writer_;
  dds::Reader<swarm_Uplink> uplink_reader_;
  dds::Reader<swarm_TickClose> close_reader_;
  dds::Reader<swarm_StepReport> step_reader_;
};

}  // namespace

int main(int argc, char** argv) {
  return swarm::dds::guarded_main("swarm-gs", [&] {
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (!args.empty() && args[0] == "--help") {
      std::puts("usage: swarm-gs [--domain D]");
      return 0;
    }
    swarm::dds::Node node(std::stoi(swarm::dds::option(args, "--domain", "0")));
    const auto published = swarm::dds::await_scenario(node, std::chrono::milliseconds(30000));
    return GroundStationProcess(node, published).run();
  });
}
