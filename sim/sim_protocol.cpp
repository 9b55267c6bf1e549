#include "sim/sim_protocol.hpp"

#include <algorithm>
#include <utility>

namespace swarm::sim {

SimProtocol::SimProtocol(const core::Scenario& scenario, std::chrono::milliseconds agent_timeout, bool realtime,
                         SimOutbox& out)
    : scenario_(scenario), agent_timeout_(agent_timeout), realtime_(realtime), out_(out), sim_(scenario),
      view_(scenario) {
  const auto uavs = static_cast<std::size_t>(scenario.uav_count);
  actions_.assign(uavs, core::kStay);
  have_.assign(uavs, 0);
  synced_.assign(uavs, 0);
  alive_.assign(uavs, 1);
  last_heard_.assign(uavs, Clock::now());
  rejoiner_.assign(uavs, std::nullopt);
  host_.assign(uavs, std::nullopt);
  candidates_.assign(uavs, {});
  linked_now_.assign(uavs, 1);
  linked_before_.assign(uavs, 1);
  acked_.assign(uavs, 0);
  held_.resize(uavs);
}

std::vector<int> SimProtocol::hosted_uavs(const msg::Hello& h) const {
  const long long first = std::max<long long>(0, h.uav);
  const long long last = std::min<long long>(scenario_.uav_count, static_cast<long long>(h.uav) + h.uav_count);
  std::vector<int> out;
  for (long long k = first; k < last; ++k) out.push_back(static_cast<int>(k));
  return out;
}

void SimProtocol::on_join_hello(const msg::Hello& h, const MaybeSender& sender) {
  if (!sender) return;
  if (h.role == msg::kGroundStationRole) ground_candidates_.insert(*sender);
  if (h.role != msg::kAgentRole) return;
  note_first_uav(h, *sender);
  for (const int k : hosted_uavs(h)) candidates_[static_cast<std::size_t>(k)].insert(*sender);
}

// The first UAV a process said hello for: its bundles go on that UAV's
// partition for as long as it lives, whichever of its UAVs are alive, so that
// a UAV's messages always come on one writer, in order.
void SimProtocol::note_first_uav(const msg::Hello& h, const msg::Sender& sender) {
  const auto hosted = hosted_uavs(h);
  if (!hosted.empty()) first_uav_[sender] = hosted.front();
}

int SimProtocol::bundle_uav(int uav) const {
  const auto& host = host_[static_cast<std::size_t>(uav)];
  if (!host) return uav;
  const auto first = first_uav_.find(*host);
  return first == first_uav_.end() ? uav : first->second;
}

// A hello from a participant that never matches (a foreign one) is a
// candidate that never comes true; the real agent's still does.
bool SimProtocol::joined() {
  const auto ground = std::find_if(ground_candidates_.begin(), ground_candidates_.end(),
                                   [&](const msg::Sender& key) { return out_.reaches_ground(key); });
  if (ground == ground_candidates_.end()) return false;
  ground_ = *ground;
  for (int k = 0; k < scenario_.uav_count; ++k) {
    const auto& candidates = candidates_[static_cast<std::size_t>(k)];
    const auto ready = std::find_if(candidates.begin(), candidates.end(),
                                    [&](const msg::Sender& key) { return out_.reaches_agent(k, key); });
    if (ready == candidates.end()) return false;
    host_[static_cast<std::size_t>(k)] = *ready;
  }
  return true;
}

void SimProtocol::start_episode(int episode, std::uint64_t seed) {
  sim_.reset(seed);
  view_.start_episode(episode, seed);
  episode_ = episode;
  seed_ = seed;
  t_ = 0;
  release_uplink_storage();
  const auto uavs = static_cast<std::size_t>(scenario_.uav_count);
  linked_now_.assign(uavs, 1);  // every UAV starts in range
  acked_.assign(uavs, 0);       // the ground station starts a new count too
  link_history_.assign(uavs, std::vector<std::uint8_t>(static_cast<std::size_t>(scenario_.horizon) + 2, 0));
  if (scenario_.link.delays())
    arrival_history_.assign(uavs, std::vector<int>(static_cast<std::size_t>(scenario_.horizon) + 2, 0));
  held_.assign(uavs, {});  // what was in flight went with the episode
  // Every agent has the agent timeout from the start to act: with hundreds of
  // UAVs, joining takes longer than that, and counting from the simulator's
  // start lost every UAV at step 1 in real time (K = 256, issue 28).
  last_heard_.assign(uavs, Clock::now());
  deadline_misses_ = late_uplinks_ = 0;
  delayed_uplinks_ = records_delayed_ = delay_steps_ = 0;
  delay_ms_sum_ = delay_ms_max_ = 0;
  ground_reported_ = false;
  const auto& world = sim_.world();
  msg::EpisodeStart start{episode, seed, world.blocked, {}};
  for (const auto c : world.starts) start.start_cells.push_back(world.grid.flat(c));
  out_.episode_start(start);
}

void SimProtocol::on_hello(const msg::Hello& h, const MaybeSender& sender) {
  if (h.role == msg::kGroundStationRole && sender && sender != ground_) new_ground_ = sender;
  if (h.role != msg::kAgentRole) return;
  if (sender) note_first_uav(h, *sender);
  // A hello for a live UAV from another process is kept too: if the host has
  // died (in real time it is declared lost only after the agent timeout), its
  // UAV comes back with this process as soon as it is lost.
  for (const int k : hosted_uavs(h))
    if (!alive_[k] || sender != host_[k]) heard_from_lost(k, sender);
}

// A writer already gone (unknown sender) cannot take the UAV back.
void SimProtocol::heard_from_lost(int k, const MaybeSender& sender) {
  if (sender) rejoiner_[static_cast<std::size_t>(k)] = sender;
}

// A lost UAV comes back once the process that spoke for it can hear us.
// Counting matches is not enough: a killed agent's readers stay matched until
// its lease runs out, and a frame sent before the new reader is matched is lost.
bool SimProtocol::reaches_rejoiner(int k) const {
  const auto& key = rejoiner_[static_cast<std::size_t>(k)];
  if (!key || !out_.reaches_agent(k, *key)) return false;
  const auto first = first_uav_.find(*key);  // where its bundles will go
  return first == first_uav_.end() || out_.reaches_agent(first->second, *key);
}

// Whether a message about UAV k may be taken: only from the process that
// hosts it (said hello for it and was joined or rejoined as its agent). Any
// other participant's actions and uplinks for k are ignored and counted: a
// second agent for the same UAV, or, on a secured domain, an agent that names
// a UAV it does not host (docs/security.md). A sender no longer known (its
// writer gone before the take) cannot be checked and is taken.
bool SimProtocol::from_host(int k, const MaybeSender& sender, long long& ignored) const {
  const auto& host = host_[static_cast<std::size_t>(k)];
  if (!sender || !host || *sender == *host) return true;
  ++ignored;
  return false;
}

void SimProtocol::begin_actions(Clock::time_point now) {
  t_ = sim_.time() + 1;
  for (int k = 0; k < scenario_.uav_count; ++k) {
    actions_[k] = core::kStay;
    have_[k] = 0;
    if (!alive_[k] && reaches_rejoiner(k)) {
      alive_[k] = 1, have_[k] = 1;  // it acts from the next step
      host_[k] = rejoiner_[k];
      rejoiner_[k].reset();
      last_heard_[k] = now;
      view_.rejoined(k, acked_[k]);
      ++rejoins_;
      note("UAV " + std::to_string(k) + " rejoined at step " + std::to_string(t_));
    }
    if (!alive_[k]) have_[k] = 1;
  }
}

void SimProtocol::on_action(const msg::Action& a, const MaybeSender& sender, Clock::time_point now) {
  if (!valid_uav(a.uav) || a.episode != episode_) return;
  if (!alive_[a.uav]) return heard_from_lost(a.uav, sender);  // declared lost, yet it speaks
  if (!from_host(a.uav, sender, ignored_actions_)) return;
  last_heard_[a.uav] = now;
  if (a.t != t_ || have_[a.uav]) return;
  actions_[a.uav] = (a.move >= 0 && a.move < core::kActionCount) ? a.move : core::kStay;
  have_[a.uav] = 1;
}

bool SimProtocol::actions_complete() const {
  return std::all_of(have_.begin(), have_.end(), [](std::uint8_t have) { return have != 0; });
}

void SimProtocol::end_actions(Clock::time_point now) {
  std::string late;
  for (int k = 0; k < scenario_.uav_count; ++k) {
    if (have_[k]) continue;
    if (realtime_) {
      ++deadline_misses_;
      late += (late.empty() ? "" : ", ") + std::to_string(k);
    }
    if (!realtime_ || now - last_heard_[k] > agent_timeout_) lose(k, "no action");
  }
  if (!late.empty()) view_.note("step " + std::to_string(t_) + ": deadline missed by UAV " + late + " (it stays)");
}

void SimProtocol::lose(int k, const std::string& why) {
  alive_[k] = 0;
  // Another process that said hello for it while the run gathered (a spare)
  // takes it back as soon as it can hear us; a later hello replaces it.
  if (!rejoiner_[k])
    for (const auto& candidate : candidates_[static_cast<std::size_t>(k)])
      if (candidate != host_[k]) {
        rejoiner_[k] = candidate;
        break;
      }
  note("UAV " + std::to_string(k) + " lost at step " + std::to_string(t_) + ": " + why + " within " +
       std::to_string(agent_timeout_.count()) + " ms; it hovers");
}

void SimProtocol::step() {
  sim_.begin_step(actions_);
  linked_before_ = linked_now_;
  // A UAV whose agent is lost is out of the protocol: no uplink, no claims.
  for (int k = 0; k < scenario_.uav_count; ++k) {
    linked_now_[k] = sim_.linked(k) && alive_[k];
    link_history_[k][static_cast<std::size_t>(t_)] = linked_now_[k];
    if (scenario_.link.delays()) arrival_history_[k][static_cast<std::size_t>(t_)] = sim_.uplink_arrival(k);
  }
  for (int k = 0; k < scenario_.uav_count; ++k) {
    const auto& readings = sim_.sense(k);  // drawn for every UAV: the streams stay aligned
    if (!alive_[k]) continue;
    frame_.episode = episode_;
    frame_.uav = k;
    frame_.t = t_;
    frame_.cell = sim_.world().grid.flat(sim_.position(k));
    frame_.linked = sim_.linked(k);
    frame_.acked = acked_[k];
    frame_.readings.assign(readings.begin(), readings.end());  // seq 0: the agent numbers them
    out_.frame(frame_);
    view_.drew(k, readings.size());
  }
  // The relay of the step's uplinks begins with those the channel held for it.
  std::fill(have_.begin(), have_.end(), 0);
  std::fill(synced_.begin(), synced_.end(), 0);
  relayed_ = 0;
  relay_due(Clock::now());
}

void SimProtocol::on_uplink(const msg::Uplink& u, const MaybeSender& sender, Clock::time_point now) {
  // The link that counts is the one the UAV had when it sent (a late uplink
  // may arrive while the UAV is already in a blocked zone).
  if (!valid_uav(u.uav) || u.episode != episode_ || u.t < 1 || u.t > t_ || !link_history_[u.uav][u.t]) return;
  if (!alive_[u.uav]) heard_from_lost(u.uav, sender);  // lost for being late, yet it speaks
  if (!from_host(u.uav, sender, ignored_uplinks_)) return;
  if (u.t == t_) {
    have_[u.uav] = 1;
    synced_[u.uav] = std::clamp(u.synced, 0, t_ - 1);  // what a snapshot for it may start from
  } else {
    ++late_uplinks_;
  }
  auto& held = held_[static_cast<std::size_t>(u.uav)];
  const int arrival = scenario_.link.delays() ? arrival_history_[u.uav][static_cast<std::size_t>(u.t)] : u.t;
  if (arrival <= t_ && held.empty()) return relay(u);
  // A link delivers in order: behind the uplinks it holds already.
  held.push_back(Held{held.empty() ? arrival : std::max(arrival, held.back().arrival), now, u});
  ++delayed_uplinks_;
  records_delayed_ += static_cast<long long>(u.records.size());
  delay_steps_ += static_cast<long long>(held.back().arrival - u.t) * static_cast<long long>(u.records.size());
}

// The uplinks held for this step, UAV by UAV, each link's in the order sent.
void SimProtocol::relay_due(Clock::time_point now) {
  for (auto& held : held_)
    while (!held.empty() && held.front().arrival <= t_) {
      const double ms = std::chrono::duration<double, std::milli>(now - held.front().received).count();
      delay_ms_sum_ += ms;
      delay_ms_max_ = std::max(delay_ms_max_, ms);
      relay(held.front().uplink);
      held.pop_front();
    }
}

const std::vector<int>& SimProtocol::in_flight() {
  in_flight_.assign(held_.size(), 0);
  for (std::size_t k = 0; k < held_.size(); ++k)
    for (const auto& held : held_[k]) in_flight_[k] += static_cast<int>(held.uplink.records.size());
  return in_flight_;
}

void SimProtocol::relay(const msg::Uplink& u) {
  // Into the close's slots, reused from step to step (see relayed_).
  if (relayed_ == close_.uplinks.size()) {
    if (spare_uplinks_.empty()) {
      close_.uplinks.emplace_back();
    } else {
      close_.uplinks.push_back(std::move(spare_uplinks_.back()));
      spare_uplinks_.pop_back();
    }
  }
  auto& slot = close_.uplinks[relayed_++];
  slot.uav = u.uav;
  slot.t = u.t;
  slot.episode = episode_;
  slot.given_up.assign(u.given_up.begin(), u.given_up.end());
  slot.records.assign(u.records.begin(), u.records.end());
}

bool SimProtocol::uplinks_complete() const {
  for (int k = 0; k < scenario_.uav_count; ++k)
    if (linked_now_[k] && !have_[k]) return false;
  return true;
}

void SimProtocol::end_relay() {
  if (realtime_) return;
  for (int k = 0; k < scenario_.uav_count; ++k)
    if (linked_now_[k] && !have_[k]) {
      linked_now_[k] = 0;  // out of this step's close
      lose(k, "no uplink");
    }
}

// The uplink slots' storage goes with the episode that needed it. Kept from
// episode to episode, each slot stayed at the largest uplink it ever held (one
// after a long blockage or an agent's restart carries thousands of records),
// so in real time the simulator's resident size climbed for minutes, a little
// at each new largest, while nothing leaked (heaptrack; BENCHMARKS.md, the soak).
void SimProtocol::release_uplink_storage() {
  std::vector<msg::Uplink>().swap(close_.uplinks);
  std::vector<msg::Uplink>().swap(spare_uplinks_);
  relayed_ = 0;
}

// The close's uplink slots past those relayed this step wait in
// spare_uplinks_, storage and all, for a step with more.
void SimProtocol::shelve_uplinks() {
  while (close_.uplinks.size() > relayed_) {
    spare_uplinks_.push_back(std::move(close_.uplinks.back()));
    close_.uplinks.pop_back();
  }
}

void SimProtocol::close_tick() {
  shelve_uplinks();
  close_.episode = episode_;
  close_.t = t_;
  close_.episode_over = false;
  close_.linked_uavs.clear();
  close_.linked_cells.clear();
  close_.snapshot_since = t_;
  for (int k = 0; k < scenario_.uav_count; ++k)
    if (linked_now_[k]) {
      close_.linked_uavs.push_back(k);
      close_.linked_cells.push_back(sim_.world().grid.flat(sim_.position(k)));
      // A UAV back in range holds the map up to the step its uplink says (0
      // without one): the ground station's snapshot starts from the least.
      if (!linked_before_[k]) close_.snapshot_since = std::min(close_.snapshot_since, synced_[k]);
    }
  out_.tick_close(close_);
  closing_ = true;
  have_claims_ = false;
  snapshot_seen_ = false;
  evidence_gain_ = 0;
}

bool SimProtocol::on_snapshot(int episode, int t) {
  if (!closing_ || episode != episode_ || t != t_ || snapshot_seen_) return false;
  snapshot_seen_ = true;
  return true;
}

// The ground station snapshots its map once in a step in which UAVs come
// back in range (they missed deltas).
bool SimProtocol::snapshot_due() const {
  for (int k = 0; k < scenario_.uav_count; ++k)
    if (linked_now_[k] && !linked_before_[k]) return true;
  return false;
}

void SimProtocol::on_claims(const msg::Claims& c) {
  if (!closing_ || c.episode != episode_ || c.t != t_ || have_claims_) return;
  const int cells = scenario_.grid_size * scenario_.grid_size;
  // Each claim names the observation step it speaks for; one without (an
  // older ground station's) or outside 1..t is judged now.
  for (std::size_t i = 0; i < c.cells.size(); ++i) {
    const int cell = c.cells[i];
    if (cell < 0 || cell >= cells) continue;
    const int observed = i < c.observed.size() && c.observed[i] >= 1 && c.observed[i] <= t_ ? c.observed[i] : t_;
    view_.claimed(sim_, sim_.judge(cell, observed));
  }
  for (const auto& ack : c.acks)
    if (valid_uav(ack.uav)) acked_[ack.uav] = ack.upto;
  delta_.changed = c.changed;
  delta_.ageing = c.ageing;
  for (const auto& d : delta_.changed)
    if (d.cell >= 0 && d.cell < cells) view_.changed(d.cell, d.t, d.n);
  view_.age(c.ageing);
  view_.synced(c.synced);
  evidence_gain_ = c.evidence_gain;
  have_claims_ = true;
}

bool SimProtocol::claims_complete() const { return have_claims_ && (snapshot_seen_ || !snapshot_due()); }

// A restarted ground station recovers from its journal the ticks it had
// processed (ground_station/journal.hpp) and answers the last again; a tick
// close it never received is sent again once it can hear us.
void SimProtocol::resend_to_new_ground() {
  if (!new_ground_ || !out_.reaches_ground(*new_ground_)) return;
  ground_ = new_ground_;
  new_ground_.reset();
  ++rejoins_;
  out_.tick_close(close_);
  note("the ground station rejoined at " +
       (close_.episode_over ? "the end of episode " + std::to_string(episode_) : "step " + std::to_string(t_)) +
       "; its tick close was sent again");
}

// The map's change goes out once, for every live UAV the channel reaches
// (every live UAV with an ideal downlink): O(K) bytes a step, where a copy in
// each UAV's downlink made it O(K²). Then one downlink per live UAV: the
// step's outcome, the ack where the channel reaches it, and whether the delta
// (or, newly in range, the snapshot) is for it.
msg::StepReport SimProtocol::finish_step() {
  closing_ = false;
  const auto& r = sim_.finish_step(evidence_gain_);
  const msg::StepReport report{episode_, t_, r.reward, r.verified, r.false_claims, r.done, r.success};
  const bool gated = scenario_.downlink == core::Downlink::kGated;
  const auto reached = [&](int k) { return alive_[k] && (!gated || linked_now_[k]); };
  delta_.episode = episode_;
  delta_.t = t_;
  delta_.recipients.clear();
  for (int k = 0; k < scenario_.uav_count; ++k)
    if (reached(k)) delta_.recipients.push_back(k);
  if (!delta_.recipients.empty()) out_.map_delta(delta_);
  for (int k = 0; k < scenario_.uav_count; ++k) {
    if (!alive_[k]) continue;
    msg::Downlink& d = downlink_;
    d.episode = episode_;
    d.t = t_;
    d.uav = k;
    d.reward = report.reward;
    d.done = report.done;
    d.success = report.success;
    d.has_ack = linked_now_[k];
    d.acked = acked_[k];
    d.has_delta = reached(k);
    d.snapshot = linked_now_[k] && !linked_before_[k];  // as the ground station decides (snapshot_due)
    out_.downlink(d);
  }
  return report;
}

// The episode's end for the ground station, and its report waited for: a
// ground station killed then would otherwise never report the episode (the
// last of the run in particular), and a restarted one needs the end again.
void SimProtocol::close_episode() {
  close_.episode = episode_;
  close_.t = sim_.time() + 1;
  close_.episode_over = true;
  close_.linked_uavs.clear();
  close_.linked_cells.clear();
  close_.snapshot_since = 0;
  relayed_ = 0;
  shelve_uplinks();
  ground_reported_ = false;
  out_.tick_close(close_);
}

void SimProtocol::on_ground_report(int episode) { ground_reported_ = ground_reported_ || episode == episode_; }

SimReport SimProtocol::episode_report() {
  if (ignored_actions_ + ignored_uplinks_ > 0)
    note("ignored " + std::to_string(ignored_actions_) + " actions and " + std::to_string(ignored_uplinks_) +
         " uplinks from processes that do not host their UAV");
  SimReport report;
  report.episode = episode_;
  report.seed = seed_;
  report.digest = sim_.trajectory().value();
  report.metrics = sim_.metrics();
  report.events = std::exchange(events_, {});
  report.deadline_misses = deadline_misses_;
  report.late_uplinks = late_uplinks_;
  report.metrics.records_delayed = records_delayed_;
  report.metrics.delay_steps = delay_steps_;
  report.delayed_uplinks = delayed_uplinks_;
  report.delay_ms_sum = delay_ms_sum_;
  report.delay_ms_max = delay_ms_max_;
  report.ignored_actions = std::exchange(ignored_actions_, 0);
  report.ignored_uplinks = std::exchange(ignored_uplinks_, 0);
  report.rejoins = std::exchange(rejoins_, 0);
  report.target_starts = sim_.target_starts();
  report.target_moves = sim_.target_moves();
  report.claims = sim_.claims();
  return report;
}

void SimProtocol::note(const std::string& event) {
  out_.note(event);
  events_ += event + "\n";
  view_.note(event);
}

}  // namespace swarm::sim
