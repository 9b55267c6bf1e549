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
  return {s.uav, s.t, {s.scale_t, s.scale_n}, {s.inverse_scale_t, s.inverse_scale_n}, copy<double>(s.stored_t),
          copy<double>(s.stored_n)};
}

msg::Downlink from_dds(const swarm_Downlink& d) {
  msg::Downlink out{d.episode, d.t, d.uav, d.reward, d.done, d.success, d.has_ack, d.acked, d.has_delta, d.snapshot,
                    {d.ageing_t, d.ageing_n}, {}};
  assign_cells(out.changed, d.changed);
  return out;
}

void from_dds(const swarm_Uplink& u, msg::Uplink& out) {
  out.uav = u.uav;
  out.t = u.t;
  out.episode = u.episode;
  assign_records(out.records, u.records);
}

void from_dds(const swarm_TickClose& c, msg::TickClose& out) {
  out.episode = c.episode;
  out.t = c.t;
  out.episode_over = c.episode_over;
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
  out.acks.resize(c.acks._length);
  for (std::uint32_t i = 0; i < c.acks._length; ++i) out.acks[i] = {c.acks._buffer[i].uav, c.acks._buffer[i].upto};
  assign_cells(out.changed, c.changed);
}

swarm_Hello to_dds(const msg::Hello& h) { return {h.role, h.uav, h.uav_count, h.pid}; }

swarm_Action to_dds(const msg::Action& a) { return {a.episode, a.uav, a.t, a.move}; }

swarm_StepReport to_dds(const msg::StepReport& r) {
  return {r.episode, r.t, r.reward, r.verified, r.false_claims, r.done, r.success};
}

const swarm_SensorFrame& Encoder::frame(const msg::SensorFrame& f) {
  encode_records(f.readings, frame_records_);
  frame_ = {f.episode, f.uav, f.t, f.cell, f.linked, f.acked, {}};
  borrow(frame_.readings, frame_records_);
  return frame_;
}

const swarm_Uplink& Encoder::uplink(const msg::Uplink& u) {
  encode_records(u.records, uplink_records_);
  uplink_ = {u.episode, u.uav, u.t, {}};
  borrow(uplink_.records, uplink_records_);
  return uplink_;
}

const swarm_TickClose& Encoder::tick_close(const msg::TickClose& c) {
  close_uavs_ = c.linked_uavs;
  close_cells_ = c.linked_cells;
  close_records_.resize(c.uplinks.size());
  close_uplinks_.assign(c.uplinks.size(), swarm_Uplink{});
  for (std::size_t i = 0; i < c.uplinks.size(); ++i) {
    encode_records(c.uplinks[i].records, close_records_[i]);
    close_uplinks_[i] = {c.episode, c.uplinks[i].uav, c.uplinks[i].t, {}};
    borrow(close_uplinks_[i].records, close_records_[i]);
  }
  close_ = {c.episode, c.t, {}, {}, {}, c.episode_over};
  borrow(close_.linked_uavs, close_uavs_);
  borrow(close_.linked_cells, close_cells_);
  borrow(close_.uplinks, close_uplinks_);
  return close_;
}

const swarm_Claims& Encoder::claims(const msg::Claims& c) {
  claims_cells_ = c.cells;
  claims_acks_.clear();
  for (const auto& a : c.acks) claims_acks_.push_back({a.uav, a.upto});
  encode_cells(c.changed, claims_changed_);
  claims_ = {c.episode, c.t, c.evidence_gain, c.conflicts, c.synced, {}, {}, c.ageing.t, c.ageing.n, {}};
  borrow(claims_.cells, claims_cells_);
  borrow(claims_.acks, claims_acks_);
  borrow(claims_.changed, claims_changed_);
  return claims_;
}

const swarm_Downlink& Encoder::downlink(const msg::Downlink& d) {
  encode_cells(d.changed, downlink_changed_);
  downlink_ = {};
  downlink_.episode = d.episode;
  downlink_.t = d.t;
  downlink_.uav = d.uav;
  downlink_.reward = d.reward;
  downlink_.done = d.done;
  downlink_.success = d.success;
  downlink_.has_ack = d.has_ack;
  downlink_.acked = d.acked;
  downlink_.has_delta = d.has_delta;
  downlink_.snapshot = d.snapshot;
  downlink_.ageing_t = d.ageing.t;
  downlink_.ageing_n = d.ageing.n;
  borrow(downlink_.changed, downlink_changed_);
  return downlink_;
}

}  // namespace swarm::dds
