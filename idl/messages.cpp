#include "idl/messages.hpp"

#include "idl/dds.hpp"
#include "idl/evidence_msg.hpp"
#include "idl/topics.hpp"

namespace swarm::dds {

static_assert(static_cast<int>(msg::kSimulatorRole) == kSimulatorRole &&
                  static_cast<int>(msg::kGroundStationRole) == kGroundStationRole &&
                  static_cast<int>(msg::kAgentRole) == kAgentRole,
              "the plain roles are the topics' roles");

namespace {

template <class T, class Sequence>
void assign(std::vector<T>& out, const Sequence& s) {
  out.assign(s._buffer, s._buffer + s._length);
}

template <class T, class Sequence>
std::vector<T> copy(const Sequence& s) {
  return std::vector<T>(s._buffer, s._buffer + s._length);
}

template <class Sequence>
void assign_records(std::vector<evidence::EvidenceRecord>& out, const Sequence& s) {
  out.resize(s._length);
  for (std::uint32_t i = 0; i < s._length; ++i) out[i] = to_record(s._buffer[i]);
}

template <class Sequence>
void assign_cells(std::vector<msg::StoredCell>& out, const Sequence& s) {
  out.resize(s._length);
  for (std::uint32_t i = 0; i < s._length; ++i) out[i] = {s._buffer[i].cell, s._buffer[i].t, s._buffer[i].n};
}

void encode_records(const std::vector<evidence::EvidenceRecord>& in, std::vector<swarm_EvidenceMsg>& out) {
  out.clear();
  for (const auto& r : in) out.push_back(to_message(r));
}

void encode_cells(const std::vector<msg::StoredCell>& in, std::vector<swarm_StoredCell>& out) {
  out.clear();
  for (const auto& c : in) out.push_back({c.cell, c.t, c.n});
}

}  // namespace

msg::Hello from_dds(const swarm_Hello& h) { return {h.role, h.uav, h.uav_count, h.pid}; }

msg::EpisodeStart from_dds(const swarm_EpisodeStart& s) {
  return {s.episode, s.seed, copy<std::uint8_t>(s.blocked), copy<std::int32_t>(s.start_cells)};
}

msg::SensorFrame from_dds(const swarm_SensorFrame& f) {
  msg::SensorFrame out{f.episode, f.uav, f.t, f.cell, f.linked, f.acked, {}};
  assign_records(out.readings, f.readings);
  return out;
}

msg::Action from_dds(const swarm_Action& a) { return {a.episode, a.uav, a.t, a.move}; }

msg::Snapshot from_dds(const swarm_BeliefSnapshot& s) {
  msg::Snapshot out{s.episode, s.t, copy<std::int32_t>(s.recipients), s.since, {s.scale_t, s.scale_n},
                    {s.inverse_scale_t, s.inverse_scale_n}, {}};
  assign_cells(out.cells, s.cells);
  return out;
}

msg::Downlink from_dds(const swarm_Downlink& d, std::int32_t episode, std::int32_t t) {
  return {episode, t, d.uav, d.reward, d.done, d.success, d.has_ack, d.acked, d.has_delta, d.snapshot};
}

void from_dds(const swarm_Uplink& u, msg::Uplink& out) {
  out.uav = u.uav;
  out.t = u.t;
  out.episode = u.episode;
  out.synced = u.synced;
  assign(out.given_up, u.given_up);
  assign_records(out.records, u.records);
}

void from_dds(const swarm_TickClose& c, msg::TickClose& out) {
  out.episode = c.episode;
  out.t = c.t;
  out.episode_over = c.episode_over;
  out.snapshot_since = c.snapshot_since;
  assign(out.linked_uavs, c.linked_uavs);
  assign(out.linked_cells, c.linked_cells);
  out.uplinks.resize(c.uplinks._length);
  for (std::uint32_t i = 0; i < c.uplinks._length; ++i) from_dds(c.uplinks._buffer[i], out.uplinks[i]);
}

void from_dds(const swarm_Claims& c, msg::Claims& out) {
  out.episode = c.episode;
  out.t = c.t;
  out.evidence_gain = c.evidence_gain;
  out.conflicts = c.conflicts;
  out.synced = c.synced;
  out.ageing = {c.ageing_t, c.ageing_n};
  assign(out.cells, c.cells);
  assign(out.observed, c.observed);
  out.acks.resize(c.acks._length);
  for (std::uint32_t i = 0; i < c.acks._length; ++i) out.acks[i] = {c.acks._buffer[i].uav, c.acks._buffer[i].upto};
  assign_cells(out.changed, c.changed);
}

void from_dds(const swarm_MapDelta& d, msg::MapDelta& out) {
  out.episode = d.episode;
  out.t = d.t;
  out.ageing = {d.ageing_t, d.ageing_n};
  assign(out.recipients, d.recipients);
  assign_cells(out.changed, d.changed);
}

swarm_Hello to_dds(const msg::Hello& h) { return {h.role, h.uav, h.uav_count, h.pid}; }

swarm_StepReport to_dds(const msg::StepReport& r) {
  return {r.episode, r.t, r.reward, r.verified, r.false_claims, r.done, r.success};
}

const swarm_TickClose& Encoder::tick_close(const msg::TickClose& c) {
  close_uavs_ = c.linked_uavs;
  close_cells_ = c.linked_cells;
  close_records_.resize(c.uplinks.size());
  close_given_up_.resize(c.uplinks.size());
  close_uplinks_.assign(c.uplinks.size(), swarm_Uplink{});
  for (std::size_t i = 0; i < c.uplinks.size(); ++i) {
    encode_records(c.uplinks[i].records, close_records_[i]);
    close_given_up_[i] = c.uplinks[i].given_up;
    close_uplinks_[i] = {c.episode, c.uplinks[i].uav, c.uplinks[i].t, {}, c.uplinks[i].synced, {}};
    borrow(close_uplinks_[i].records, close_records_[i]);
    borrow(close_uplinks_[i].given_up, close_given_up_[i]);
  }
  close_ = {c.episode, c.t, {}, {}, {}, c.episode_over, c.snapshot_since};
  borrow(close_.linked_uavs, close_uavs_);
  borrow(close_.linked_cells, close_cells_);
  borrow(close_.uplinks, close_uplinks_);
  return close_;
}

const swarm_Claims& Encoder::claims(const msg::Claims& c) {
  claims_cells_ = c.cells;
  claims_observed_ = c.observed;
  claims_acks_.clear();
  for (const auto& a : c.acks) claims_acks_.push_back({a.uav, a.upto});
  encode_cells(c.changed, claims_changed_);
  claims_ = {c.episode, c.t, c.evidence_gain, c.conflicts, c.synced, {}, {}, {}, c.ageing.t, c.ageing.n, {}};
  borrow(claims_.cells, claims_cells_);
  borrow(claims_.observed, claims_observed_);
  borrow(claims_.acks, claims_acks_);
  borrow(claims_.changed, claims_changed_);
  return claims_;
}

const swarm_MapDelta& Encoder::map_delta(const msg::MapDelta& d) {
  delta_recipients_ = d.recipients;
  encode_cells(d.changed, delta_changed_);
  delta_ = {d.episode, d.t, d.ageing.t, d.ageing.n, {}, {}};
  borrow(delta_.recipients, delta_recipients_);
  borrow(delta_.changed, delta_changed_);
  return delta_;
}

const swarm_BeliefSnapshot& Encoder::snapshot(const msg::Snapshot& s) {
  snapshot_recipients_ = s.recipients;
  encode_cells(s.cells, snapshot_cells_);
  snapshot_ = {};
  snapshot_.episode = s.episode;
  snapshot_.t = s.t;
  snapshot_.since = s.since;
  snapshot_.scale_t = s.scale.t;
  snapshot_.scale_n = s.scale.n;
  snapshot_.inverse_scale_t = s.inverse_scale.t;
  snapshot_.inverse_scale_n = s.inverse_scale.n;
  borrow(snapshot_.recipients, snapshot_recipients_);
  borrow(snapshot_.cells, snapshot_cells_);
  return snapshot_;
}

void SensorBundler::clear() { size_ = 0; }

void SensorBundler::add(const msg::SensorFrame& f) {
  if (size_ == frames_.size()) frames_.emplace_back(), records_.emplace_back();
  encode_records(f.readings, records_[size_]);
  frames_[size_] = {f.episode, f.uav, f.t, f.cell, f.linked, f.acked, {}};
  ++size_;
}

const swarm_SensorBundle& SensorBundler::sample() {
  for (std::size_t i = 0; i < size_; ++i) borrow(frames_[i].readings, records_[i]);
  bundle_ = {};
  if (size_ > 0) bundle_.episode = frames_[0].episode, bundle_.t = frames_[0].t;
  bundle_.frames._buffer = frames_.data();
  bundle_.frames._length = bundle_.frames._maximum = static_cast<std::uint32_t>(size_);
  bundle_.frames._release = false;
  return bundle_;
}

void UplinkBundler::clear() { size_ = 0; }

void UplinkBundler::add(const msg::Uplink& u) {
  if (size_ == uplinks_.size()) uplinks_.emplace_back(), records_.emplace_back(), given_up_.emplace_back();
  encode_records(u.records, records_[size_]);
  given_up_[size_] = u.given_up;
  uplinks_[size_] = {u.episode, u.uav, u.t, {}, u.synced, {}};
  ++size_;
}

const swarm_UplinkBundle& UplinkBundler::sample() {
  for (std::size_t i = 0; i < size_; ++i) {
    borrow(uplinks_[i].records, records_[i]);
    borrow(uplinks_[i].given_up, given_up_[i]);
  }
  bundle_ = {};
  bundle_.uplinks._buffer = uplinks_.data();
  bundle_.uplinks._length = bundle_.uplinks._maximum = static_cast<std::uint32_t>(size_);
  bundle_.uplinks._release = false;
  return bundle_;
}

void DownlinkBundler::add(const msg::Downlink& d) {
  swarm_Downlink out{};
  out.uav = d.uav;
  out.reward = d.reward;
  out.done = d.done;
  out.success = d.success;
  out.has_ack = d.has_ack;
  out.acked = d.acked;
  out.has_delta = d.has_delta;
  out.snapshot = d.snapshot;
  if (downlinks_.empty()) bundle_.episode = d.episode, bundle_.t = d.t;
  downlinks_.push_back(out);
}

const swarm_DownlinkBundle& DownlinkBundler::sample() {
  borrow(bundle_.downlinks, downlinks_);
  return bundle_;
}

const swarm_ActionBundle& ActionBundler::sample() {
  borrow(bundle_.actions, actions_);
  return bundle_;
}

}  // namespace swarm::dds
