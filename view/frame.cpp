#include "view/frame.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/json.hpp"

namespace swarm::view {

std::uint8_t quantise(double mass) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(mass, 0.0, 1.0) * 255.0));
}

std::string base64(const std::vector<std::uint8_t>& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t left = bytes.size() - i;
    const std::uint32_t chunk = static_cast<std::uint32_t>(bytes[i]) << 16 |
                                (left > 1 ? static_cast<std::uint32_t>(bytes[i + 1]) << 8 : 0u) |
                                (left > 2 ? static_cast<std::uint32_t>(bytes[i + 2]) : 0u);
    out += kAlphabet[chunk >> 18 & 63];
    out += kAlphabet[chunk >> 12 & 63];
    out += left > 1 ? kAlphabet[chunk >> 6 & 63] : '=';
    out += left > 2 ? kAlphabet[chunk & 63] : '=';
  }
  return out;
}

namespace {

std::string number(double value) {
  if (!std::isfinite(value)) return "null";  // JSON has no NaN or infinity
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

template <class T>
std::string int_array(const std::vector<T>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) out += (i ? "," : "") + std::to_string(values[i]);
  return out + "]";
}

const char* state_name(std::uint8_t state) {
  switch (static_cast<UavState>(state)) {
    case UavState::kLinked: return "linked";
    case UavState::kBlocked: return "blocked";
    case UavState::kLost: return "lost";
    case UavState::kOutage: return "outage";
  }
  return "unknown";
}

std::string uavs(const Frame& f) {
  std::string out = "[";
  for (std::size_t k = 0; k < f.uav_cells.size(); ++k) {
    out += k ? "," : "";
    out += "{\"cell\":" + std::to_string(f.uav_cells[k]);
    out += ",\"state\":\"" + std::string(k < f.uav_state.size() ? state_name(f.uav_state[k]) : "unknown") + "\"";
    out += ",\"freshness\":" + std::to_string(k < f.freshness.size() ? f.freshness[k] : 0);
    out += ",\"buffered\":" + std::to_string(k < f.buffered.size() ? f.buffered[k] : 0);
    out += ",\"in_flight\":" + std::to_string(k < f.in_flight.size() ? f.in_flight[k] : 0);
    out += std::string(",\"channel\":\"") + (k < f.burst_bad.size() && f.burst_bad[k] ? "bad" : "good") + "\"}";
  }
  return out + "]";
}

std::string targets(const Frame& f) {
  std::string out = "[";
  for (std::size_t i = 0; i < f.target_cells.size(); ++i) {
    const bool verified = i < f.target_verified.size() && f.target_verified[i];
    out += i ? "," : "";
    out += "{\"cell\":" + std::to_string(f.target_cells[i]) + ",\"verified\":" + (verified ? "true" : "false") + "}";
  }
  return out + "]";
}

}  // namespace

std::string event_json(const Frame& f, const std::string& text) {
  return "{\"episode\":" + std::to_string(f.episode) + ",\"t\":" + std::to_string(f.t) +
         ",\"text\":" + core::json_string(text) + "}";
}

namespace {

std::string events(const Frame& f) {
  std::string out = "[";
  for (std::size_t i = 0; i < f.events.size(); ++i) out += (i ? "," : "") + event_json(f, f.events[i]);
  return out + "]";
}

const char* flag(bool b) { return b ? "true" : "false"; }

}  // namespace

std::string to_json(const Frame& f) {
  std::string out = "{\"episode\":" + std::to_string(f.episode);
  out += ",\"seed\":\"" + std::to_string(f.seed) + "\"";  // a string: JavaScript's numbers hold 53 bits
  out += ",\"t\":" + std::to_string(f.t);
  out += ",\"horizon\":" + std::to_string(f.horizon);
  out += ",\"grid\":" + std::to_string(f.grid);
  out += std::string(",\"mode\":\"") + (f.realtime ? "realtime" : "lockstep") + "\"";
  out += std::string(",\"belief\":\"") + (f.bayes ? "bayes" : "ds") + "\"";
  out += ",\"reward\":" + number(f.reward);
  out += ",\"return\":" + number(f.episode_return);
  out += ",\"verified\":" + std::to_string(f.verified);
  out += ",\"mission\":" + std::to_string(f.mission);
  out += ",\"false_claims\":" + std::to_string(f.false_claims);
  out += std::string(",\"done\":") + flag(f.done);
  out += std::string(",\"success\":") + flag(f.success);
  out += ",\"synced\":" + std::to_string(f.synced);
  out += ",\"deadline_misses\":" + std::to_string(f.deadline_misses);
  out += ",\"blocked\":" + int_array(f.blocked_cells);
  out += ",\"uavs\":" + uavs(f);
  out += ",\"targets\":" + targets(f);
  out += ",\"m_t\":\"" + base64(f.m_t) + "\"";
  out += ",\"m_u\":\"" + base64(f.m_u) + "\"";
  out += ",\"events\":" + events(f);
  return out + "}";
}

}  // namespace swarm::view
