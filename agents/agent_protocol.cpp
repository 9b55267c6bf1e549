#include "agents/agent_protocol.hpp"

#include <algorithm>
#include <stdexcept>

#include "evidence/ageing.hpp"

namespace swarm::agents {

// A replica of the ground station's map, held by one hosted UAV or shared by
// several. A replica that holds every change up to the step its UAV has
// applied is the ground station's map of that step, bit for bit, so all such
// replicas of one step are the same map: the process keeps one, applies each
// step's change to it once, and writes its belief planes once (at K = 64 on
// large.yaml, 32 UAVs a process, applying the change to every UAV's own
// replica was most of an agent's time). A shared replica is never changed:
// a UAV that must change it (a change or snapshot the others do not take)
// copies it first.
struct AgentProtocol::Replica {
  evidence::BeliefMap map;
  int whole_at = -1;  // the ground station's map of this step; −1: not known to be one
  long long revision = 0;                // counts the changes, for the planes
  std::vector<float> planes{};           // written for revision planes_revision
  long long planes_revision = -1;
};

// One hosted UAV: its logic, its replica of the global map as last received,
// and what it holds between messages.
struct AgentProtocol::Hosted {
  int id;
  Agent agent;
  std::shared_ptr<Replica> replica;
  int cell = 0;
  int waiting_for = 0;  // the step whose downlink is awaited, 0 when acting
  int last_frame = 0;   // the step of the last frame taken
  int applied = 0;      // the last step whose downlink the replica has had
  int synced = 0;       // the replica holds every change of the map up to this step (told in uplinks)
  bool linked = true;
  std::uint64_t next_seq = 1;  // seq of the next record recorded
  bool done = false;
  // Records sent and not yet acknowledged, oldest first, each with the step
  // it was sent at. The channel may take up to link.latency + jitter steps to
  // deliver them; one an acknowledgement has not covered by then (a late
  // uplink, in real time) is put back on board to be sent again.
  std::vector<evidence::EvidenceRecord> in_flight{};
  std::vector<int> sent_at{};
  std::map<int, msg::Downlink> downs{};  // by step: a downlink may overtake its step's frame
  std::vector<msg::SensorFrame> held{};  // frames taken, in order, not yet acted on
};

namespace {

// How many of `records` (oldest first) an acknowledgement up to `acked` covers.
template <class Records>
std::size_t acknowledged(const Records& records, std::uint64_t acked) {
  std::size_t covered = 0;
  while (covered < records.size() && records[covered].seq <= acked) ++covered;
  return covered;
}

}  // namespace

AgentProtocol::AgentProtocol(const core::Scenario& scenario, int episodes, int first, int count, AgentOutbox& out)
    : scenario_(scenario),
      prediction_(evidence::Prediction::of(scenario_)),
      episodes_(episodes),
      first_(first),
      count_(count),
      out_(out) {
  if (first < 0 || count < 1 || first + count > scenario.uav_count)
    throw std::invalid_argument("an agent hosts UAVs " + std::to_string(first) + " .. " +
                                std::to_string(first + count - 1) + ": outside 0 .. " +
                                std::to_string(scenario.uav_count - 1));
  const auto empty = empty_replica();
  for (int k = first; k < first + count; ++k) {
    uavs_.push_back(std::unique_ptr<Hosted>(new Hosted{k, Agent(scenario_, true), empty}));
    uavs_.back()->agent.share_global_planes();  // a replica's planes stay put until the next change
  }
}

AgentProtocol::~AgentProtocol() = default;

const evidence::BeliefMap& AgentProtocol::replica(int index) const {
  return uavs_.at(static_cast<std::size_t>(index))->replica->map;
}

int AgentProtocol::distinct_replicas() const {
  std::vector<const Replica*> held;
  for (const auto& u : uavs_) held.push_back(u->replica.get());
  std::sort(held.begin(), held.end());
  return static_cast<int>(std::unique(held.begin(), held.end()) - held.begin());
}

// A replica no UAV holds (the pool's own reference is its only one), or a new one.
std::shared_ptr<AgentProtocol::Replica> AgentProtocol::spare() {
  for (const auto& r : pool_)
    if (r.use_count() == 1) return r;
  const int cells = scenario_.grid_size * scenario_.grid_size;
  pool_.push_back(std::make_shared<Replica>(Replica{evidence::BeliefMap(cells, evidence::observed_model(scenario_))}));
  return pool_.back();
}

// A spare replica emptied: the ground station's map at step 0 (every UAV's
// at an episode's start).
std::shared_ptr<AgentProtocol::Replica> AgentProtocol::empty_replica() {
  const auto empty = spare();
  empty->map.reset();
  ++empty->revision;  // its planes, if any, were another map's
  empty->whole_at = 0;
  return empty;
}

// U's replica, its own to change: a copy if other UAVs hold it too.
evidence::BeliefMap& AgentProtocol::writable(Hosted& u) {
  if (u.replica.use_count() > 2) {  // the pool's, u's and another's
    const auto copy = spare();
    copy->map.copy_from(u.replica->map);
    u.replica = copy;
  }
  ++u.replica->revision;
  u.replica->whole_at = -1;  // until the caller says what it became
  return u.replica->map;
}

// Points u at a replica another hosted UAV holds that is the ground
// station's map of step t, if there is one.
bool AgentProtocol::share_whole(Hosted& u, int t) {
  for (const auto& r : pool_)
    if (r != u.replica && r->whole_at == t && r.use_count() > 1) {
      u.replica = r;
      return true;
    }
  return false;
}
const Agent& AgentProtocol::agent(int index) const { return uavs_.at(static_cast<std::size_t>(index))->agent; }

void AgentProtocol::on_start(const msg::EpisodeStart& s) {
  if (s.episode < 0 || s.episode >= episodes_) return refuse("an episode start outside the run", 0);
  const int cells = scenario_.grid_size * scenario_.grid_size;
  if (s.blocked.size() != static_cast<std::size_t>(cells) ||
      s.start_cells.size() != static_cast<std::size_t>(scenario_.uav_count))
    return refuse("an episode start", 0);
  for (const auto cell : s.start_cells)
    if (cell < 0 || cell >= cells) return refuse("an episode start", 0);
  starts_.push_back(s);
}

void AgentProtocol::on_downlink(int index, const msg::Downlink& d) {
  auto& u = *uavs_.at(static_cast<std::size_t>(index));
  if (d.episode != episode_ || d.t <= u.applied) return;
  if (d.t > scenario_.horizon) return refuse("a downlink", d.t);
  u.downs[d.t] = d;
}

void AgentProtocol::on_map_delta(const msg::MapDelta& d) {
  if (d.episode != episode_ || d.t <= oldest_applied()) return;
  if (d.t > scenario_.horizon) return refuse("a map delta", d.t);
  const auto factor = [](double f) { return f >= 0.0 && f <= 1.0; };  // false for NaN too
  if (!factor(d.ageing.t) || !factor(d.ageing.n)) return refuse("a map delta", d.t);
  const int cells = scenario_.grid_size * scenario_.grid_size;
  for (const auto& c : d.changed)
    if (c.cell < 0 || c.cell >= cells) return refuse("a map delta", d.t);
  deltas_[d.t] = d;
}

void AgentProtocol::on_snapshot(const msg::Snapshot& s) {
  if (s.episode != episode_ || s.t <= oldest_applied()) return;
  if (s.t > scenario_.horizon) return refuse("a snapshot", s.t);
  const int cells = scenario_.grid_size * scenario_.grid_size;
  if (s.since < 0 || s.since >= s.t || s.cells.size() > static_cast<std::size_t>(cells)) return refuse("a snapshot", s.t);
  for (const auto& c : s.cells)
    if (c.cell < 0 || c.cell >= cells) return refuse("a snapshot", s.t);
  snapshots_[s.t] = s;
}

int AgentProtocol::index_of(int uav) const { return uav >= first_ && uav < first_ + count_ ? uav - first_ : -1; }

// The step every hosted UAV's replica has reached: what is older is needed by none.
int AgentProtocol::oldest_applied() const {
  int oldest = scenario_.horizon;
  for (const auto& u : uavs_) oldest = std::min(oldest, u->applied);
  return oldest;
}

void AgentProtocol::forget_applied() {
  const int oldest = oldest_applied();
  deltas_.erase(deltas_.begin(), deltas_.upper_bound(oldest));
  snapshots_.erase(snapshots_.begin(), snapshots_.upper_bound(oldest));
}

// Kept in step order: in real time a UAV's frames may come on two writers
// (its host's partition, then another's after it is taken over) and overtake.
void AgentProtocol::on_frame(int index, const msg::SensorFrame& f) {
  if (!valid_frame(f)) return refuse("a sensor frame", f.t);
  auto& held = uavs_.at(static_cast<std::size_t>(index))->held;
  const auto later = std::upper_bound(held.begin(), held.end(), f, [](const msg::SensorFrame& a, const msg::SensorFrame& b) {
    return a.episode < b.episode || (a.episode == b.episode && a.t < b.t);
  });
  held.insert(later, f);
}

void AgentProtocol::advance(int index) {
  if (episode_ < 0) return;
  auto& u = *uavs_.at(static_cast<std::size_t>(index));
  // Frames of a later episode wait until this one is finished on board.
  while (!u.held.empty() && u.held.front().episode <= episode_) {
    const msg::SensorFrame frame = std::move(u.held.front());
    u.held.erase(u.held.begin());
    if (frame.episode < episode_) continue;
    apply_downlinks(u);  // what has come, before the next step's frame
    // Real time: a frame of a later step while this step's downlink is still
    // awaited: the UAV goes on (it stayed); the downlink is applied when it comes.
    if (u.waiting_for > 0 && frame.t > u.waiting_for) u.waiting_for = 0;
    take_frame(u, frame);
  }
  apply_downlinks(u);
  if (u.waiting_for == 0 || u.applied < u.waiting_for) return;
  if (!u.done) act(u, u.waiting_for + 1);
  u.waiting_for = 0;
}

void AgentProtocol::settle() {
  forget_applied();
  if (episode_ >= 0 && !reported_ && all_done()) publish_report();
  // A frame of a later episode whose start is known means the simulator has
  // moved on: this episode is over on board too (a late joiner may have
  // started a stale one; a slow agent misses only the last downlink).
  int newest_frame = -1;
  for (const auto& u : uavs_)
    for (const auto& f : u->held) newest_frame = std::max(newest_frame, f.episode);
  const auto known = std::any_of(starts_.begin(), starts_.end(),
                                 [&](const msg::EpisodeStart& s) { return s.episode == newest_frame; });
  if (episode_ >= 0 && newest_frame > episode_ && known) {
    if (!reported_) publish_report();
    starts_.erase(std::remove_if(starts_.begin(), starts_.end(),
                                 [&](const msg::EpisodeStart& s) { return s.episode < newest_frame; }),
                  starts_.end());
  }
  // A late joiner goes straight to the current episode.
  if (episode_ < 0 && starts_.size() > 1) starts_.erase(starts_.begin(), starts_.end() - 1);
  // The next episode starts only once this one is finished on board.
  while ((episode_ < 0 || reported_) && !starts_.empty()) {
    const msg::EpisodeStart next = std::move(starts_.front());
    starts_.erase(starts_.begin());
    if (next.episode > episode_) start_episode(next);
  }
}

void AgentProtocol::start_episode(const msg::EpisodeStart& s) {
  episode_ = s.episode;
  episode_seed_ = s.seed;
  reported_ = false;
  deltas_.clear();
  snapshots_.clear();
  for (auto& u : uavs_) u->replica.reset();  // every replica free again: the new episode's map is empty
  for (auto& r : pool_) r->whole_at = -1;
  const auto empty = empty_replica();
  for (auto& u : uavs_) {
    u->cell = s.start_cells.at(static_cast<std::size_t>(u->id));
    u->agent.reset(u->cell, s.blocked);
    u->replica = empty;
    out_.episode_started(u->id, s.seed);
    u->next_seq = 1;
    u->linked = true;
    u->downs.clear();
    u->in_flight.clear();
    u->sent_at.clear();
    u->waiting_for = 0;
    u->last_frame = u->applied = u->synced = 0;
    u->done = false;
    act(*u, 1);
  }
}

// Brings the replica up to date with the downlinks (and the map's changes
// and snapshots they call for) that have come, strictly in step order and
// each only after its step's frame: a delta applied out of order, or onto a
// replica that was to be replaced by a snapshot, would leave it wrong until
// the UAV next re-entered coverage. One writer sends each of a UAV's
// downlinks, the map's changes and the snapshots, each in order, so a later
// one come while an earlier is missing means the earlier was lost (a reader
// slower than the writer's history): it is skipped rather than waited for,
// and counted.
void AgentProtocol::apply_downlinks(Hosted& u) {
  // Whether step t's entry of `store` is lost (a later one came), or not come yet.
  const auto lost = [](const auto& store, int t) { return store.upper_bound(t) != store.end(); };
  while (u.applied < u.last_frame) {
    const int t = u.applied + 1;
    const auto down = u.downs.find(t);
    if (down == u.downs.end()) {
      const auto later = u.downs.upper_bound(t);
      if (later == u.downs.end()) return;  // not come yet
      // Steps t .. next − 1 were lost: skipped at once, not a step at a time.
      const int next = std::min(later->first, u.last_frame + 1);
      lost_downlinks_ += next - t;
      u.applied = next - 1;
      continue;
    }
    // The simulator says whether a snapshot or the delta is for this UAV, so
    // agent, simulator and ground station cannot disagree about it.
    const msg::Downlink& d = down->second;
    bool snapshot_applied = false;
    const msg::MapDelta* delta = nullptr;
    if (d.snapshot) {
      const auto s = snapshots_.find(t);
      if (s == snapshots_.end() && !lost(snapshots_, t)) return;  // not come yet
      snapshot_applied = s != snapshots_.end() && apply_snapshot(u, s->second);
      if (!snapshot_applied) ++lost_downlinks_;  // lost: the replica waits for the next snapshot
    } else if (d.has_delta) {
      const auto found = deltas_.find(t);
      if (found == deltas_.end() && !lost(deltas_, t)) return;  // not come yet
      if (found == deltas_.end()) ++lost_downlinks_;  // lost: the replica stays behind until a snapshot
      else delta = &found->second;
    }
    finish_step(u, t, d, delta, snapshot_applied);
    u.applied = t;
    u.downs.erase(u.downs.begin(), u.downs.upper_bound(t));
  }
}

// A snapshot holds the cells changed after step `since`: onto an empty map
// (since 0), or onto a replica that holds the map up to `since` at least
// (what its uplink said); one that does not cannot take it.
bool AgentProtocol::apply_snapshot(Hosted& u, const msg::Snapshot& s) {
  if (s.since > u.synced) return false;
  evidence::BeliefMap& map = writable(u);
  if (s.since == 0) map.reset();
  for (const auto& c : s.cells) map.set_stored(c.cell, c.t, c.n);
  map.set_scales(s.scale, s.inverse_scale);
  return true;
}

bool AgentProtocol::valid_frame(const msg::SensorFrame& f) const {
  const int cells = scenario_.grid_size * scenario_.grid_size;
  // A step past the horizon would make the replica's catch-up walk billions of steps.
  if (f.cell < 0 || f.cell >= cells || f.t < 1 || f.t > scenario_.horizon) return false;
  for (const auto& r : f.readings)
    if (r.cell < 0 || r.cell >= cells || !evidence::is_valid_mass(r.evidence)) return false;
  return true;
}

void AgentProtocol::refuse(const char* what, int t) {
  ++rejected_;
  out_.refused(what, t);
}

// §5.2–4 on board: the frame of step t brings the UAV's position, link and readings.
void AgentProtocol::take_frame(Hosted& u, const msg::SensorFrame& f) {
  // Only a restarted agent numbers below what the ground station has fused:
  // it goes on from there.
  if (f.acked >= u.next_seq) u.next_seq = f.acked + 1;
  u.cell = f.cell;
  u.linked = f.linked;
  u.agent.update_link(f.linked, u.replica->map);
  fresh_.clear();
  for (const auto& r : f.readings) {
    fresh_.push_back(r);
    fresh_.back().seq = u.next_seq++;
  }
  if (f.linked) {
    send_uplink(u, f.t);
  } else {
    u.agent.keep(fresh_.data(), fresh_.size());
  }
  u.agent.end_step();
  u.waiting_for = f.t;
  u.last_frame = f.t;
}

// Records sent by step t − (link.latency + jitter) that the acknowledgement
// of step t does not cover: the channel has had time to deliver them, so the
// uplink came late (in real time) or was lost; they go back on board, in
// front of the buffer, to be sent again, and count as buffered, as the ground
// station counts them synchronised when it fuses them late. In lockstep every
// uplink is fused by its arrival step, so nothing is sent twice.
void AgentProtocol::resend_overdue(Hosted& u, int t) {
  const int due = t - scenario_.link.max_delay();
  std::size_t overdue = 0;
  while (overdue < u.sent_at.size() && u.sent_at[overdue] <= due) ++overdue;
  if (overdue == 0) return;
  u.agent.resend(u.in_flight.data(), overdue);
  u.in_flight.erase(u.in_flight.begin(), u.in_flight.begin() + static_cast<std::ptrdiff_t>(overdue));
  u.sent_at.erase(u.sent_at.begin(), u.sent_at.begin() + static_cast<std::ptrdiff_t>(overdue));
}

// This step's uplink: buffered records first, then this step's, each with
// its seq, as many as the uplink budget allows (Agent::uplink); what is sent
// is in flight until acknowledged. It names the seqs given up on board since
// the last acknowledgement, which the ground station is not to wait for.
void AgentProtocol::send_uplink(Hosted& u, int t) {
  msg::Uplink uplink{u.id, t, {}, episode_, u.synced};
  uplink.records.reserve(u.agent.pending().size() + fresh_.size());
  u.agent.uplink(fresh_.data(), fresh_.size(), [&](const evidence::EvidenceRecord& r) {
    uplink.records.push_back(r);
    u.in_flight.push_back(r);
    u.sent_at.push_back(t);
  });
  uplink.given_up = u.agent.given_up().pairs();
  out_.uplink(uplink);
}

// The downlink of step t: drop what the ack covers, send again what it
// should have covered (resend_overdue), and bring the replica up to date
// with the step's `delta` (when it is for this UAV and came) or its snapshot
// (`snapshot_applied`).
void AgentProtocol::finish_step(Hosted& u, int t, const msg::Downlink& down, const msg::MapDelta* delta,
                                bool snapshot_applied) {
  if (down.has_ack) {
    u.agent.delivered(acknowledged(u.agent.pending(), down.acked));
    u.agent.acknowledged_through(down.acked);
    const auto covered = static_cast<std::ptrdiff_t>(acknowledged(u.in_flight, down.acked));
    u.in_flight.erase(u.in_flight.begin(), u.in_flight.begin() + covered);
    u.sent_at.erase(u.sent_at.begin(), u.sent_at.begin() + covered);
    resend_overdue(u, t);
  }
  if (delta) {
    const bool whole = u.synced == t - 1;  // else a change before was missed: still behind
    if (!whole || !share_whole(u, t)) {
      evidence::BeliefMap& map = writable(u);
      for (const auto& c : delta->changed) map.set_stored(c.cell, c.t, c.n);
      map.age(delta->ageing);
      map.predict(prediction_);
      if (whole) u.replica->whole_at = t;
    }
    if (whole) u.synced = t;
  }
  if (snapshot_applied) {
    u.synced = t;
    u.replica->whole_at = t;
    share_whole(u, t);  // another UAV's map of step t is this one: one copy is enough
  }
  if (delta || snapshot_applied) out_.replica_updated(episode_, t, u.id, u.replica->map);
  if (down.done) u.done = true;
}

// §5.9: observe; the process's policy decides and sends the action of step t.
void AgentProtocol::act(Hosted& u, int t) {
  u.agent.observe(u.cell, t - 1, [&] { return belief_planes(u); });
  out_.act(u.id, t, u.agent.observation().view());
}

// The replica's belief planes, written once for each change of it: UAVs
// that share a replica share its planes (at K = 64 on large.yaml, 32 UAVs a
// process, writing them for every UAV was a third of an agent's time).
const float* AgentProtocol::belief_planes(Hosted& u) {
  Replica& r = *u.replica;
  if (r.planes_revision != r.revision) {
    r.planes.resize(static_cast<std::size_t>(r.map.planes()) * static_cast<std::size_t>(r.map.cells()));
    r.map.write_planes(r.planes.data());
    r.planes_revision = r.revision;
  }
  return r.planes.data();
}

bool AgentProtocol::all_done() const {
  return std::all_of(uavs_.begin(), uavs_.end(), [](const auto& u) { return u->done; });
}

void AgentProtocol::publish_report() {
  AgentReport report;
  report.episode = episode_;
  for (const auto& u : uavs_) {
    report.buffered += u->agent.records_buffered();
    report.dropped += u->agent.records_dropped();
    report.resent += u->agent.records_resent();
  }
  report.uavs = count_;
  report.lost_downlinks = lost_downlinks_;
  lost_downlinks_ = 0;
  out_.report(report);
  reported_ = true;
}

}  // namespace swarm::agents
