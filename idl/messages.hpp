#pragma once
// The protocol's plain messages (protocol/messages.hpp) to and from the
// topics' types: the one place the process mains translate.
//
// from_dds copies a received sample into a plain message (every tick's into
// one kept by the caller). An Encoder turns a plain message into a sample to
// write; the sample's sequences borrow the encoder's scratch storage, so it is
// valid until that encoder's next call of the same kind.
#include <vector>

#include "protocol/messages.hpp"
#include "swarm.h"

namespace swarm::dds {

msg::Hello from_dds(const swarm_Hello& h);
msg::EpisodeStart from_dds(const swarm_EpisodeStart& s);
msg::SensorFrame from_dds(const swarm_SensorFrame& f);
msg::Action from_dds(const swarm_Action& a);
msg::Snapshot from_dds(const swarm_BeliefSnapshot& s);
msg::Downlink from_dds(const swarm_Downlink& d);

// Into an existing message, reusing its storage: the messages of every
// tick, so that a long run does not churn the heap (each fresh vector of a
// new size fragments it, and the resident size creeps).
void from_dds(const swarm_Uplink& u, msg::Uplink& out);
void from_dds(const swarm_TickClose& c, msg::TickClose& out);
void from_dds(const swarm_Claims& c, msg::Claims& out);

swarm_Hello to_dds(const msg::Hello& h);
swarm_Action to_dds(const msg::Action& a);
swarm_StepReport to_dds(const msg::StepReport& r);

class Encoder {
 public:
  const swarm_SensorFrame& frame(const msg::SensorFrame& f);
  const swarm_Uplink& uplink(const msg::Uplink& u);
  const swarm_TickClose& tick_close(const msg::TickClose& c);
  const swarm_Claims& claims(const msg::Claims& c);
  const swarm_Downlink& downlink(const msg::Downlink& d);

 private:
  swarm_SensorFrame frame_{};
  std::vector<swarm_EvidenceMsg> frame_records_;
  swarm_Uplink uplink_{};
  std::vector<swarm_EvidenceMsg> uplink_records_;
  swarm_TickClose close_{};
  std::vector<std::int32_t> close_uavs_, close_cells_;
  std::vector<swarm_Uplink> close_uplinks_;
  std::vector<std::vector<swarm_EvidenceMsg>> close_records_;
  swarm_Claims claims_{};
  std::vector<std::int32_t> claims_cells_;
  std::vector<swarm_AckEntry> claims_acks_;
  std::vector<swarm_StoredCell> claims_changed_;
  swarm_Downlink downlink_{};
  std::vector<swarm_StoredCell> downlink_changed_;
};

}  // namespace swarm::dds
