#pragma once
// What `swarm view` shows of one step (docs/view.md): the scene, the ground
// station's map, each UAV's link, freshness and buffer, the score and the
// events since the previous frame. The simulator fills one per step; the
// browser page and recordings read its JSON form.
#include <cstdint>
#include <string>
#include <vector>

namespace swarm::view {

// kOutage: on an accessible cell, but the channel (link.range, link.burst) gives no link.
enum class UavState : std::uint8_t { kLinked = 0, kBlocked = 1, kLost = 2, kOutage = 3 };

struct Frame {
  int episode = 0;
  std::uint64_t seed = 0;
  int t = 0;
  int horizon = 0;
  int grid = 0;  // the side L: cell c is at x = c mod L, y = c div L
  bool realtime = false;
  bool bayes = false;  // m_t holds the target probability p; m_u is empty
  double reward = 0.0;
  double episode_return = 0.0;
  int verified = 0;
  int mission = 0;  // targets a success needs
  int false_claims = 0;
  bool done = false;
  bool success = false;
  long long synced = 0;           // buffered records fused this episode
  long long deadline_misses = 0;  // real time, this episode
  std::vector<int> blocked_cells;  // ascending
  std::vector<int> uav_cells;
  std::vector<std::uint8_t> uav_state;  // UavState
  std::vector<int> freshness;           // Δ_k
  std::vector<int> buffered;            // records on board: drawn, not yet sent or fused
  std::vector<int> in_flight;           // records sent that the channel holds (link.latency)
  std::vector<std::uint8_t> burst_bad;  // the link's burst process is in its bad state (link.burst)
  std::vector<int> target_cells;
  std::vector<std::uint8_t> target_verified;
  std::vector<std::uint8_t> m_t;  // round(255·m_T), one per cell
  std::vector<std::uint8_t> m_u;  // round(255·m_U), one per cell
  std::vector<std::string> events;
};

// A mass in [0, 1] as a byte: round(255·m), clamped.
std::uint8_t quantise(double mass);
// RFC 4648 base64 with padding.
std::string base64(const std::vector<std::uint8_t>& bytes);
// One line of JSON, no newline; the maps as base64 of their bytes, each event
// as event_json.
std::string to_json(const Frame& frame);
// {"episode":E,"t":T,"text":"…"}: one event of the frame's step.
std::string event_json(const Frame& frame, const std::string& text);

}  // namespace swarm::view
