#pragma once
// The per-tick protocol's messages as plain C++ values (docs/dds.md): what the
// state machines of the three processes receive and send —
// sim::SimProtocol, agents::AgentProtocol, gs::StationProtocol — with no DDS
// in sight, so that unit tests can drive them with scripted sequences. The
// process mains convert these to and from the topics' types
// (idl/messages.hpp) and do nothing else of note.
//
// They are a folder of their own, on the evidence algebra alone, so that idl/
// depends on no process; field for field they are the topics of idl/swarm.idl.
#include <array>
#include <cstdint>
#include <vector>

#include "evidence/evidence.hpp"

namespace swarm::msg {

// Who sent a message: the sending participant's GUID prefix. A message whose
// sender is not known any more (its writer gone before the take) has none.
using Sender = std::array<std::uint8_t, 16>;

// Roles in a hello.
enum Role : int { kSimulatorRole = 0, kGroundStationRole = 1, kAgentRole = 2 };

struct Hello {
  std::int32_t role = 0;
  std::int32_t uav = 0, uav_count = 0;  // agents: the UAVs hosted
  std::int32_t pid = 0;
};

struct EpisodeStart {
  std::int32_t episode = 0;
  std::uint64_t seed = 0;
  std::vector<std::uint8_t> blocked;      // one per cell
  std::vector<std::int32_t> start_cells;  // one per UAV
};

// A UAV's sensor frame of step t, from the simulator.
struct SensorFrame {
  std::int32_t episode = 0, uav = 0, t = 0;
  std::int32_t cell = 0;  // the UAV's position after its move
  bool linked = false;
  std::uint64_t acked = 0;  // the highest seq of this UAV the ground station has fused
  std::vector<evidence::EvidenceRecord> readings;  // seq 0: the agent numbers them
};

struct Action {
  std::int32_t episode = 0, uav = 0, t = 0, move = 0;
};

// A UAV's uplink (records oldest first). Bundled in a tick close, its episode
// is the tick's. Field order keeps {uav, t, records} aggregates short.
struct Uplink {
  std::int32_t uav = 0, t = 0;
  std::vector<evidence::EvidenceRecord> records;
  std::int32_t episode = 0;
  std::int32_t synced = 0;  // the replica holds every change of the map up to this step
  // The seqs its UAV gave up on board (comms.buffer_limit) that no
  // acknowledgement has covered yet, as [first, last] pairs in ascending
  // order: the ground station steps over them, and over nothing else
  // (docs/dds.md, "Exactly once").
  std::vector<std::uint64_t> given_up{};
};

// The simulator's close of step t for the ground station: the linked UAVs,
// their cells and the uplinks relayed; or, with episode_over, the episode's end.
struct TickClose {
  std::int32_t episode = 0, t = 0;
  std::vector<std::int32_t> linked_uavs, linked_cells;
  std::vector<Uplink> uplinks;
  bool episode_over = false;
  // The UAVs newly in range hold the map up to this step (their uplinks'
  // `synced`, the least; 0: an empty map): what their snapshot starts from.
  std::int32_t snapshot_since = 0;
};

struct StoredCell {
  std::int32_t cell = 0;
  double t = 0, n = 0;
};

struct Ack {
  std::int32_t uav = 0;
  std::uint64_t upto = 0;
};

// The ground station's answer to a tick close.
struct Claims {
  std::int32_t episode = 0, t = 0;
  double evidence_gain = 0;
  std::int64_t conflicts = 0, synced = 0;
  std::vector<std::int32_t> cells;  // claimed this step
  std::vector<Ack> acks;            // every UAV's
  evidence::AgeStep ageing;         // of the map the UAVs observe, this step
  std::vector<StoredCell> changed;  // the map's change of the step
  std::vector<std::int32_t> observed;  // per claimed cell: the observation step of the newest record fused into it
};

// What brings the replicas of the UAVs back in range at step t up to the map
// of step t, once for all of them: the cells changed after step `since` (0:
// every cell changed this episode, onto an empty map) and the planes' scales.
struct Snapshot {
  std::int32_t episode = 0, t = 0;
  std::vector<std::int32_t> recipients;  // ascending
  std::int32_t since = 0;
  evidence::PerPlane scale, inverse_scale;  // of the T and N planes
  std::vector<StoredCell> cells;
};

// The map's change of step t, once for every UAV the channel reaches.
struct MapDelta {
  std::int32_t episode = 0, t = 0;
  evidence::AgeStep ageing;              // of the map the UAVs observe, this step
  std::vector<std::int32_t> recipients;  // ascending
  std::vector<StoredCell> changed;
};

// The simulator's downlink of step t to one UAV: the step's outcome, the ack
// where the channel reaches it, and whether the step's MapDelta (or, newly in
// range, its Snapshot) is for it.
struct Downlink {
  std::int32_t episode = 0, t = 0, uav = 0;
  double reward = 0;
  bool done = false, success = false;
  bool has_ack = false;
  std::uint64_t acked = 0;
  bool has_delta = false;
  bool snapshot = false;  // the whole map of the step replaces the replica
};

struct StepReport {
  std::int32_t episode = 0, t = 0;
  double reward = 0;
  std::int32_t verified = 0, false_claims = 0;
  bool done = false, success = false;
};

}  // namespace swarm::msg
