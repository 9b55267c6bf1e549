#include "ground_station/station_protocol.hpp"

#include <algorithm>

namespace swarm::gs {

StationProtocol::StationProtocol(const core::Scenario& scenario, int episodes, Journal* journal, StationOutbox& out)
    : scenario_(scenario), episodes_(episodes), journal_(journal), out_(out), ground_(scenario_) {
  changed_tick_.assign(static_cast<std::size_t>(scenario_.grid_size) * scenario_.grid_size, 0);
  fused_upto_.assign(static_cast<std::size_t>(scenario_.uav_count), 0);  // read before the first episode too
  linked_before_.assign(static_cast<std::size_t>(scenario_.uav_count), 1);
  linked_now_.assign(static_cast<std::size_t>(scenario_.uav_count), 0);
  if (journal_) recover();
}

// Replays the journal: the episode it was in, every tick it had processed.
void StationProtocol::recover() {
  const auto& r = journal_->recovered();
  if (r.episode < 0) return;
  reset_episode(r.episode);
  for (const auto& tick : r.ticks) {
    if (tick.t != tick_ + 1) break;  // written only in order; anything else is not ours
    process_tick(tick, false);
  }
  // Its report may have died with it: resume() publishes it again, which
  // counts the episode finished (once: see publish_report).
  if (r.episode_over) reported_ = true;
}

void StationProtocol::resume() {
  if (tick_ > 0) answer_again();    // the tick the dead ground station may not have answered
  if (reported_) publish_report();  // its report may have died with it
}

void StationProtocol::on_tick_close(const msg::TickClose& c) {
  // An episode outside the run (a forged or broken close) would end the run
  // early or overflow the count of finished episodes.
  if (c.episode < 0 || c.episode >= episodes_) {
    ++rejected_;
    return out_.refused("a tick close of an episode outside the run", c.t);
  }
  if (c.episode > episode_) start_episode(c.episode);
  if (c.episode != episode_) return;
  if (c.episode_over) {
    if (!reported_) end_episode();
  } else if (c.t == tick_ + 1 && valid_close(c)) {
    process_tick(c, true);
  } else if (c.t == tick_ && tick_ > 0) {
    answer_again();  // re-sent to a restarted station
  }
}

void StationProtocol::on_foreign_uplink(const msg::Uplink& uplink) { screen(uplink, false); }

void StationProtocol::start_episode(int episode) {
  if (episode_ >= 0 && !reported_) end_episode();  // the last episode ended
  if (journal_) journal_->start_episode(episode);
  reset_episode(episode);
}

void StationProtocol::reset_episode(int episode) {
  episode_ = episode;
  finished_episodes_ = std::max(finished_episodes_, episode);  // the earlier ones were reported
  reported_ = false;
  ground_.reset();
  tick_ = 0;
  fused_upto_.assign(static_cast<std::size_t>(scenario_.uav_count), 0);
  linked_before_.assign(static_cast<std::size_t>(scenario_.uav_count), 1);  // every UAV starts in range
  snapshot_uavs_.clear();
  std::fill(changed_tick_.begin(), changed_tick_.end(), 0);
  folded_tick_ = 0;
  rejected_ = duplicates_ = fused_ = given_up_ = out_of_sequence_ = 0;
}

void StationProtocol::end_episode() {
  if (journal_) journal_->episode_over(episode_);
  publish_report();
}

// A tick close names linked UAVs and their cells: both must be in range.
bool StationProtocol::valid_close(const msg::TickClose& c) {
  bool ok = c.linked_uavs.size() == c.linked_cells.size();
  for (std::size_t i = 0; ok && i < c.linked_uavs.size(); ++i)
    ok = c.linked_uavs[i] >= 0 && c.linked_uavs[i] < scenario_.uav_count && c.linked_cells[i] >= 0 &&
         c.linked_cells[i] < scenario_.grid_size * scenario_.grid_size;
  if (!ok) {
    ++rejected_;
    out_.refused("a malformed tick close", c.t);
  }
  return ok;
}

// A record's seq counts its UAV's readings from 1 (docs/dds.md, "Exactly
// once"): by `step` it cannot exceed `step` times the most cells a sensor
// covers (the step being processed, or the next for a foreign uplink; not the
// uplink's own t, which a forger sets too). Its t_obs is at most `t`.
// A higher one (forged, or a broken agent's) would make every genuine record
// after it look like a duplicate, and overflow the acknowledged sum.
bool StationProtocol::valid_record(const evidence::EvidenceRecord& r, int t, int step) const {
  return r.cell >= 0 && r.cell < scenario_.grid_size * scenario_.grid_size && r.t_obs >= 1 && r.t_obs <= t &&
         r.seq >= 1 && r.seq <= most_seq(step) && evidence::is_valid_mass(r.evidence);
}

// The highest seq a UAV can have reached by `step`: `step` times the most
// cells its sensor covers.
std::uint64_t StationProtocol::most_seq(int step) const {
  const auto side = static_cast<std::uint64_t>(2 * scenario_.sensor.radius + 1);
  return static_cast<std::uint64_t>(std::max(step, 0)) * side * side;
}

// An uplink's given-up seqs: [first, last] pairs, ascending, each within
// what the UAV can have recorded by `step` (as a record's seq).
bool StationProtocol::valid_given_up(const std::vector<std::uint64_t>& pairs, int step) const {
  const std::uint64_t most = most_seq(step);
  if (pairs.size() % 2 != 0) return false;
  for (std::size_t i = 0; i < pairs.size(); i += 2)
    if (pairs[i] < 1 || pairs[i] > pairs[i + 1] || pairs[i + 1] > most || (i > 0 && pairs[i] <= pairs[i - 1] + 1))
      return false;
  return true;
}

// Checks every record of an uplink; fuses the new valid ones when `fuse`,
// each UAV's in seq order without a hole (docs/dds.md, "Exactly once"): the
// acknowledgement says "every record up to here", so a record after a
// missing seq waits (it is refused and comes again, as the agent sends again
// what is not acknowledged in time), unless the uplink says that seq was
// given up on board. An uplink lost on the way (in real time a writer's
// bounded history can overwrite it under datagram loss) so never costs a
// record that the acknowledgement covers.
void StationProtocol::screen(const msg::Uplink& u, bool fuse) {
  const int step = fuse ? tick_ : tick_ + 1;
  if (u.uav < 0 || u.uav >= scenario_.uav_count) {
    rejected_ += static_cast<long long>(u.records.size());
    return;
  }
  if (!valid_given_up(u.given_up, step)) {
    rejected_ += static_cast<long long>(u.records.size());
    return out_.refused("an uplink with malformed given-up seqs", u.t);
  }
  auto& upto = fused_upto_[static_cast<std::size_t>(u.uav)];
  std::size_t range = 0;
  const auto step_over_given_up = [&] {
    for (; range < u.given_up.size() && u.given_up[range] <= upto + 1; range += 2)
      if (u.given_up[range + 1] > upto) {
        given_up_ += static_cast<long long>(u.given_up[range + 1] - upto);
        upto = u.given_up[range + 1];
      }
  };
  if (fuse) step_over_given_up();
  for (const auto& r : u.records) {
    if (!valid_record(r, std::max(tick_, u.t), step)) {
      ++rejected_;
    } else if (r.seq <= upto) {
      ++duplicates_;  // the same record delivered twice
    } else if (!fuse) {
      // foreign: checked and counted, never fused
    } else if (r.seq != upto + 1) {
      ++out_of_sequence_;  // a seq before it is missing: it waits to come again
    } else {
      ground_.deliver(r, tick_, u.uav);
      upto = r.seq;
      ++fused_;
      mark_changed(r.cell);  // its own cell: MARL-DSC's map changes there even when the DS map cannot
      if (ground_.propagating())
        for (const int cell : ground_.propagated_cells()) mark_changed(cell);  // a propagated hit's too
      step_over_given_up();
    }
  }
}

// One tick: journaled first (a restarted station replays it), then fused; its
// claims and snapshots are sent when `publish` (not while replaying).
void StationProtocol::process_tick(const msg::TickClose& c, bool publish) {
  if (publish && journal_) journal_->append(c);
  ++tick_;
  changed_.clear();
  ground_.begin_step();
  // Canonical order: UAV by UAV, each one's uplinks as they came, records as recorded.
  for (int uav = 0; uav < scenario_.uav_count; ++uav)
    for (const auto& u : c.uplinks)
      if (u.uav == uav) screen(u, true);
  const core::Grid grid(scenario_.grid_size);
  positions_.clear();
  for (const auto cell : c.linked_cells) positions_.push_back(grid.cell(cell));
  claims_.cells.clear();
  claims_.observed.clear();
  ground_.claim(positions_.data(), positions_.size(), [&](int cell, int observed) {
    claims_.cells.push_back(cell);
    claims_.observed.push_back(observed);
    mark_changed(cell);
  });
  claims_.changed.clear();
  const auto& map = ground_.observed();  // the map the UAVs replicate
  for (int cell : changed_) claims_.changed.push_back({cell, map.stored_t(cell), map.stored_n(cell)});
  const auto folds = map.folds();
  ground_.age();
  // A plane's scale folded into its cells (BeliefMap::age) changes every
  // stored value: a snapshot from before that tick must hold every cell.
  if (map.folds() != folds) folded_tick_ = tick_;
  claims_.episode = episode_;
  claims_.t = tick_;
  claims_.evidence_gain = ground_.evidence_gain();
  claims_.conflicts = ground_.conflicts();
  claims_.synced = ground_.synced();
  claims_.ageing = ground_.observed_ageing();
  // Every UAV's acknowledgement, linked or not: a late uplink fused while its
  // UAV is blocked or lost raises fused_upto_, and the simulator must know it
  // (it tells only linked UAVs, as the channel allows); else an agent
  // restarted then would number from a stale count, its first records would
  // look like duplicates, and the next acknowledgement would drop them unfused.
  claims_.acks.clear();
  for (int uav = 0; uav < scenario_.uav_count; ++uav)
    claims_.acks.push_back({uav, fused_upto_[static_cast<std::size_t>(uav)]});
  std::fill(linked_now_.begin(), linked_now_.end(), 0);
  for (const int uav : c.linked_uavs) linked_now_[static_cast<std::size_t>(uav)] = 1;
  snapshot_uavs_.clear();
  for (int uav = 0; uav < scenario_.uav_count; ++uav)
    if (linked_now_[uav] && !linked_before_[uav]) snapshot_uavs_.push_back(uav);  // it missed deltas
  std::swap(linked_before_, linked_now_);
  if (!snapshot_uavs_.empty()) take_snapshot(c.snapshot_since);
  if (publish) {
    answer_again();
    out_.processed(episode_, tick_, ground_.observed());
  }
}

// The claims and snapshots of the last tick processed: sent after it, and
// again when a restarted station recovers it or the simulator re-sends it (the
// simulator takes the first for each step and ignores the rest).
void StationProtocol::answer_again() {
  out_.claims(claims_);
  if (!snapshot_uavs_.empty()) out_.snapshot(snapshot_);
}

// The snapshot for the UAVs back in range: every cell changed after `since`,
// the step up to which their replicas hold the map (the simulator gives the
// least their uplinks said), with the scales. Cells unchanged since keep
// their stored values (ageing only moves the scales), so the replicas become
// the map bit for bit; since 0, every cell changed this episode onto an empty
// map. Unless the scale folded after `since`, it is a few steps' changes,
// not the whole map (256 KiB a snapshot on large.yaml).
void StationProtocol::take_snapshot(int since) {
  since = std::clamp(since, 0, tick_ - 1);
  if (folded_tick_ > since) since = 0;
  const auto& map = ground_.observed();
  snapshot_.episode = episode_;
  snapshot_.t = tick_;
  snapshot_.recipients = snapshot_uavs_;
  snapshot_.since = since;
  snapshot_.scale = map.scale();
  snapshot_.inverse_scale = map.inverse_scale();
  snapshot_.cells.clear();
  // A map carried forward by the targets' motion changes every cell every
  // step: the snapshot is the whole map, onto an empty one.
  if (ground_.predicting()) snapshot_.since = 0;
  for (int cell = 0; cell < map.cells(); ++cell)
    if (ground_.predicting() || changed_tick_[static_cast<std::size_t>(cell)] > since)
      snapshot_.cells.push_back({cell, map.stored_t(cell), map.stored_n(cell)});
}

void StationProtocol::mark_changed(int cell) {
  auto& changed_at = changed_tick_[static_cast<std::size_t>(cell)];
  if (changed_at == tick_) return;  // listed already this tick
  changed_at = tick_;
  changed_.push_back(cell);
}

void StationProtocol::publish_report() {
  StationReport report;
  report.episode = episode_;
  report.digest = ground_.map().digest();
  report.synced = ground_.synced();
  report.conflicts = ground_.conflicts();
  report.rejected = rejected_;
  report.duplicates = duplicates_;
  report.fused = fused_;
  report.given_up = given_up_;
  report.out_of_sequence = out_of_sequence_;
  for (const auto upto : fused_upto_) report.acked += static_cast<long long>(upto);  // each ≤ horizon × coverage
  if (scenario_.reliability.discount) report.reliability = ground_.reliability();
  out_.report(report);
  reported_ = true;
  // Episodes 0 .. episode_ are finished, however often this one is reported: a
  // ground station rebuilt on a journal that ends an episode reports it again,
  // and counting that twice made it leave one episode early, the simulator
  // waiting 30 s for claims that never came (dds.ground_station_restart, when
  // a kill fell between an episode's end and the next one's first tick).
  finished_episodes_ = std::max(finished_episodes_, episode_ + 1);
}

}  // namespace swarm::gs
