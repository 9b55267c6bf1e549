#pragma once
// The protocol's plain messages (protocol/messages.hpp) to and from the
// topics' types: the one place the process mains translate.
//
// from_dds copies a received sample into a plain message (every tick's into
// one kept by the caller). An Encoder turns a plain message into a sample to
// write; the sample's sequences borrow the encoder's scratch storage, so it is
// valid until that encoder's next call of the same kind.
#include <cstdint>
#include <vector>

#include "protocol/messages.hpp"
#include "swarm.h"

namespace swarm::dds {

msg::Hello from_dds(const swarm_Hello& h);
msg::EpisodeStart from_dds(const swarm_EpisodeStart& s);
msg::SensorFrame from_dds(const swarm_SensorFrame& f);
msg::Action from_dds(const swarm_Action& a);
msg::Snapshot from_dds(const swarm_BeliefSnapshot& s);
// A downlink of a bundle, which gives its episode and step.
msg::Downlink from_dds(const swarm_Downlink& d, std::int32_t episode, std::int32_t t);

// Into an existing message, reusing its storage: the messages of every
// tick, so that a long run does not churn the heap (each fresh vector of a
// new size fragments it, and the resident size creeps).
void from_dds(const swarm_Uplink& u, msg::Uplink& out);
void from_dds(const swarm_TickClose& c, msg::TickClose& out);
void from_dds(const swarm_Claims& c, msg::Claims& out);
void from_dds(const swarm_MapDelta& d, msg::MapDelta& out);

swarm_Hello to_dds(const msg::Hello& h);
swarm_StepReport to_dds(const msg::StepReport& r);

class Encoder {
 public:
  const swarm_TickClose& tick_close(const msg::TickClose& c);
  const swarm_Claims& claims(const msg::Claims& c);
  const swarm_MapDelta& map_delta(const msg::MapDelta& d);
  const swarm_BeliefSnapshot& snapshot(const msg::Snapshot& s);

 private:
  swarm_TickClose close_{};
  std::vector<std::int32_t> close_uavs_, close_cells_;
  std::vector<swarm_Uplink> close_uplinks_;
  std::vector<std::vector<swarm_EvidenceMsg>> close_records_;
  std::vector<std::vector<std::uint64_t>> close_given_up_;
  swarm_Claims claims_{};
  std::vector<std::int32_t> claims_cells_;
  std::vector<std::int32_t> claims_observed_;
  std::vector<swarm_AckEntry> claims_acks_;
  std::vector<swarm_StoredCell> claims_changed_;
  swarm_BeliefSnapshot snapshot_{};
  std::vector<std::int32_t> snapshot_recipients_;
  std::vector<swarm_StoredCell> snapshot_cells_;
  swarm_MapDelta delta_{};
  std::vector<std::int32_t> delta_recipients_;
  std::vector<swarm_StoredCell> delta_changed_;
};

// One process's share of a tick, gathered message by message and written as
// one sample (topics.hpp: a tick costs a few messages per process, not per
// UAV). `add` copies; `sample()` borrows the bundle's storage, valid until
// the next add or clear. The storage is kept from tick to tick.
class SensorBundler {
 public:
  void clear();
  void add(const msg::SensorFrame& f);
  bool empty() const { return size_ == 0; }
  const swarm_SensorBundle& sample();

 private:
  std::size_t size_ = 0;
  std::vector<swarm_SensorFrame> frames_;
  std::vector<std::vector<swarm_EvidenceMsg>> records_;
  swarm_SensorBundle bundle_{};
};

class UplinkBundler {
 public:
  void clear();
  void add(const msg::Uplink& u);
  bool empty() const { return size_ == 0; }
  const swarm_UplinkBundle& sample();

 private:
  std::size_t size_ = 0;
  std::vector<swarm_Uplink> uplinks_;
  std::vector<std::vector<swarm_EvidenceMsg>> records_;
  std::vector<std::vector<std::uint64_t>> given_up_;
  swarm_UplinkBundle bundle_{};
};

class DownlinkBundler {
 public:
  void clear() { downlinks_.clear(); }
  void add(const msg::Downlink& d);
  bool empty() const { return downlinks_.empty(); }
  const swarm_DownlinkBundle& sample();

 private:
  std::vector<swarm_Downlink> downlinks_;
  swarm_DownlinkBundle bundle_{};
};

class ActionBundler {
 public:
  void clear() { actions_.clear(); }
  void add(const msg::Action& a) { actions_.push_back({a.episode, a.uav, a.t, a.move}); }
  bool empty() const { return actions_.empty(); }
  const swarm_ActionBundle& sample();

 private:
  std::vector<swarm_Action> actions_;
  swarm_ActionBundle bundle_{};
};

}  // namespace swarm::dds
