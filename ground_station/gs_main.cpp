// swarm-gs: the ground-station process. Holds the only global belief map and
// fuses each delivered evidence record exactly once, in the canonical order of
// docs/model.md §5 (UAV by UAV, in the order recorded). Rejects and counts records
// that must not reach the map.
//
// With --journal FILE it writes every tick close to FILE before processing it,
// and a ground station started again on the same FILE replays it and goes on
// where the dead one stopped (ground_station/journal.hpp).
//
//   swarm-gs [--domain D] [--journal FILE] [--secure DIR]
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "ground_station/ground_station.hpp"
#include "ground_station/journal.hpp"
#include "idl/evidence_msg.hpp"
#include "idl/process.hpp"

namespace {

using namespace swarm;
using std::chrono::milliseconds;

class GroundStationProcess {
 public:
  GroundStationProcess(dds::Node& node, const dds::PublishedScenario& published, const std::string& journal_path)
      : scenario_(published.scenario), episodes_(published.episodes), ground_(scenario_), waitset_(node.participant()) {
    const auto& t = node.topics();
    claims_writer_ = node.writer(t.claims, dds::kGroundPartition, dds::step_qos());
    snapshot_writer_ = node.writer(t.snapshot, dds::kGroundPartition, dds::step_qos());
    report_writer_ = node.writer(t.episode_report, "", dds::durable_qos());
    hello_writer_ = node.writer(t.hello, "", dds::durable_qos());
    close_reader_ = node.reader(t.tick_close, dds::kGroundPartition, dds::step_qos());
    foreign_reader_ = node.reader(t.uplink, dds::kGroundPartition, dds::step_qos());
    waitset_.attach(close_reader_);
    waitset_.attach(foreign_reader_);
    changed_stamp_.assign(scenario_.grid_size * scenario_.grid_size, 0);
    if (!journal_path.empty()) {
      journal_ = std::make_unique<gs::Journal>(journal_path);
      recover();
    }
  }

  int run() {
    dds::wait_for(waitset_, [] {}, [&] { return claims_writer_.matched() >= 1; }, milliseconds(30000),
                  "swarm-sim to subscribe");
    if (tick_ > 0) answer_again();  // the tick the dead ground station may not have answered
    if (reported_) publish_report();  // its report may have died with it
    hello_writer_.write(swarm_Hello{dds::kGroundStationRole, 0, 0, static_cast<std::int32_t>(getpid())});
    while (finished_episodes_ < episodes_) {
      waitset_.wait(milliseconds(100));
      close_reader_.take_each([&](const swarm_TickClose& c) {
        if (c.episode > episode_) start_episode(c.episode);
        if (c.episode != episode_) return;
        if (c.episode_over && !reported_) end_episode();
        else if (!c.episode_over && c.t == tick_ + 1 && valid_close(c)) process_tick(to_tick(c), true);
        else if (!c.episode_over && c.t == tick_ && tick_ > 0) answer_again();  // re-sent to a restarted station
      });
      // Uplinks reach the ground station only bundled in the simulator's tick
      // close; anything on the uplink topic itself is foreign: checked,
      // counted, never fused.
      foreign_reader_.take_each([&](const swarm_Uplink& u) { screen(to_uplink(u), false); });
      if (claims_writer_.matched() == 0 && finished_episodes_ < episodes_) {  // nothing would ever come again
        std::fprintf(stderr, "swarm-gs: the simulator left before the run was over (in episode %d); exiting\n",
                     episode_);
        return 1;
      }
    }
    dds_wait_for_acks(report_writer_.get(), DDS_SECS(5));
    return 0;
  }

 private:
  // Replays the journal: the episode it was in, every tick it had processed.
  void recover() {
    const auto& r = journal_->recovered();
    if (!r.note.empty()) std::fprintf(stderr, "swarm-gs: journal %s: %s\n", journal_->path().c_str(), r.note.c_str());
    if (r.episode < 0) return;
    reset_episode(r.episode);
    for (const auto& tick : r.ticks) {
      if (tick.t != tick_ + 1) break;  // written only in order; anything else is not ours
      process_tick(tick, false);
    }
    if (r.episode_over) reported_ = true, ++finished_episodes_;
    std::fprintf(stderr, "swarm-gs: recovered from %s: episode %d, %d ticks replayed%s\n", journal_->path().c_str(),
                 episode_, tick_, reported_ ? ", the episode over" : "");
  }

  void start_episode(int episode) {
    if (episode_ >= 0 && !reported_) end_episode();  // the last episode ended
    if (journal_) journal_->start_episode(episode);
    reset_episode(episode);
  }

  void reset_episode(int episode) {
    episode_ = episode;
    finished_episodes_ = std::max(finished_episodes_, episode);  // the earlier ones were reported
    reported_ = false;
    ground_.reset();
    tick_ = 0;
    fused_upto_.assign(scenario_.uav_count, 0);
    linked_before_.assign(scenario_.uav_count, 1);  // every UAV starts in range with the fresh map
    snapshot_uavs_.clear();
    rejected_ = duplicates_ = fused_ = 0;
  }

  void end_episode() {
    if (journal_) journal_->episode_over(episode_);
    publish_report();
  }

  static gs::JournalUplink to_uplink(const swarm_Uplink& u) {
    gs::JournalUplink out{u.uav, u.t, {}};
    for (std::uint32_t i = 0; i < u.records._length; ++i) out.records.push_back(dds::to_record(u.records._buffer[i]));
    return out;
  }

  static gs::JournalTick to_tick(const swarm_TickClose& c) {
    gs::JournalTick tick{c.episode, c.t, {c.linked_uavs._buffer, c.linked_uavs._buffer + c.linked_uavs._length},
                         {c.linked_cells._buffer, c.linked_cells._buffer + c.linked_cells._length}, {}};
    for (std::uint32_t i = 0; i < c.uplinks._length; ++i) tick.uplinks.push_back(to_uplink(c.uplinks._buffer[i]));
    return tick;
  }

  // A tick close names linked UAVs and their cells: both must be in range.
  bool valid_close(const swarm_TickClose& c) {
    bool ok = c.linked_uavs._length == c.linked_cells._length;
    for (std::uint32_t i = 0; ok && i < c.linked_uavs._length; ++i)
      ok = c.linked_uavs._buffer[i] >= 0 && c.linked_uavs._buffer[i] < scenario_.uav_count &&
           c.linked_cells._buffer[i] >= 0 && c.linked_cells._buffer[i] < scenario_.grid_size * scenario_.grid_size;
    if (!ok) {
      ++rejected_;
      std::fprintf(stderr, "swarm-gs: rejected a malformed tick close for step %d\n", c.t);
    }
    return ok;
  }

  bool valid_record(const gs::EvidenceRecord& r, int t) const {
    return r.cell >= 0 && r.cell < scenario_.grid_size * scenario_.grid_size && r.t_obs >= 1 && r.t_obs <= t &&
           gs::is_valid_mass(r.evidence);
  }

  // Checks every record of an uplink; fuses the new valid ones when `fuse`.
  void screen(const gs::JournalUplink& u, bool fuse) {
    if (u.uav < 0 || u.uav >= scenario_.uav_count) {
      rejected_ += static_cast<long long>(u.records.size());
      return;
    }
    for (const auto& r : u.records) {
      if (!valid_record(r, std::max(tick_, u.t))) {
        ++rejected_;
      } else if (r.seq <= fused_upto_[u.uav]) {
        ++duplicates_;  // the same record delivered twice
      } else if (fuse) {
        ground_.deliver(r, tick_);
        fused_upto_[u.uav] = r.seq;
        ++fused_;
        mark_changed(r.cell);
      }
    }
  }

  // One tick: journaled first (a restarted station replays it), then fused;
  // its claims and snapshots are sent when `publish` (not while replaying).
  void process_tick(const gs::JournalTick& c, bool publish) {
    if (publish && journal_) journal_->append(c);
    ++tick_;
    ++stamp_;
    changed_.clear();
    ground_.begin_step();
    // Canonical order: UAV by UAV, each one's uplinks as they came, records as
    // recorded.
    for (int uav = 0; uav < scenario_.uav_count; ++uav)
      for (const auto& u : c.uplinks)
        if (u.uav == uav) screen(u, true);
    const core::Grid grid(scenario_.grid_size);
    std::vector<core::Cell> positions;
    for (const auto cell : c.linked_cells) positions.push_back(grid.cell(cell));
    claimed_.clear();
    ground_.claim(positions.data(), positions.size(), [&](int cell) {
      claimed_.push_back(cell);
      mark_changed(cell);
    });
    changed_cells_.clear();
    const auto& map = ground_.map();
    for (int cell : changed_) changed_cells_.push_back({cell, map.stored_t(cell), map.stored_n(cell)});
    ground_.decay();
    // Every UAV's acknowledgement, linked or not: a late uplink fused while
    // its UAV is blocked or lost raises fused_upto_, and the simulator must
    // know it (it tells only linked UAVs, as the channel allows); else an
    // agent restarted then would number from a stale count, its first
    // records would look like duplicates, and the next acknowledgement would
    // drop them unfused.
    acks_.clear();
    std::vector<std::uint8_t> linked(scenario_.uav_count, 0);
    for (const int uav : c.linked_uavs) linked[uav] = 1;
    for (int uav = 0; uav < scenario_.uav_count; ++uav) acks_.push_back({uav, fused_upto_[uav]});
    snapshot_uavs_.clear();
    for (int uav = 0; uav < scenario_.uav_count; ++uav)
      if (linked[uav] && !linked_before_[uav]) snapshot_uavs_.push_back(uav);  // it missed deltas
    linked_before_ = linked;
    if (publish) {
      answer_again();
      trace_.write(episode_, tick_, -1, ground_.map().digest());
    }
  }

  // The claims and snapshots of the last tick processed: sent after it, and
  // again when a restarted station recovers it or the simulator re-sends it
  // (the simulator takes the first for each step and ignores the rest).
  void answer_again() {
    publish_claims(tick_);
    for (const int uav : snapshot_uavs_) publish_snapshot(uav, tick_);
  }

  void mark_changed(int cell) {
    if (changed_stamp_[cell] == stamp_) return;
    changed_stamp_[cell] = stamp_;
    changed_.push_back(cell);
  }

  void publish_claims(int t) {
    swarm_Claims claims{};
    claims.episode = episode_;
    claims.t = t;
    claims.evidence_gain = ground_.evidence_gain();
    claims.conflicts = ground_.conflicts();
    claims.synced = ground_.synced();
    claims.decay = scenario_.belief_decay;
    dds::borrow(claims.cells, claimed_);
    dds::borrow(claims.acks, acks_);
    dds::borrow(claims.changed, changed_cells_);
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
  std::vector<std::uint64_t> changed_stamp_;
  std::uint64_t stamp_ = 0;
  std::vector<int> changed_;
  std::vector<swarm_StoredCell> changed_cells_;
  std::vector<swarm_AckEntry> acks_;
  std::vector<std::int32_t> claimed_;
  std::vector<int> snapshot_uavs_;  // UAVs back in range at the last tick: they get the whole map
  std::unique_ptr<gs::Journal> journal_;
  dds::MapTrace trace_{"gs"};
  long long rejected_ = 0, duplicates_ = 0, fused_ = 0;
  dds::Writer<swarm_Claims> claims_writer_;
  dds::Writer<swarm_BeliefSnapshot> snapshot_writer_;
  dds::Writer<swarm_EpisodeReport> report_writer_;
  dds::Writer<swarm_Hello> hello_writer_;
  dds::Reader<swarm_TickClose> close_reader_;
  dds::Reader<swarm_Uplink> foreign_reader_;
};

}  // namespace

int main(int argc, char** argv) {
  return swarm::dds::guarded_main("swarm-gs", [&] {
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (!args.empty() && args[0] == "--help") {
      std::puts("usage: swarm-gs [--domain D] [--journal FILE] [--secure DIR]");
      return 0;
    }
    const std::string journal = swarm::dds::option(args, "--journal", "");
    swarm::dds::secure_if_asked(args, "ground-station");
    swarm::dds::Node node(static_cast<int>(swarm::dds::integer_option(args, "--domain", 0, 0, 232)));
    const auto published = swarm::dds::await_scenario(node, std::chrono::milliseconds(30000));
    return GroundStationProcess(node, published, journal).run();
  });
}
