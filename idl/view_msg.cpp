#include "idl/view_msg.hpp"

namespace swarm::dds {

namespace {

template <class Sequence, class Element>
void copy_out(const Sequence& sequence, std::vector<Element>& values) {
  values.assign(sequence._buffer, sequence._buffer + sequence._length);
}

std::vector<std::string> lines(const char* text) {
  std::vector<std::string> out;
  std::string line;
  for (const char* c = text ? text : ""; *c; ++c) {
    if (*c != '\n') {
      line += *c;
      continue;
    }
    out.push_back(line);
    line.clear();
  }
  if (!line.empty()) out.push_back(line);
  return out;
}

}  // namespace

void write_view(const Writer<swarm_ViewFrame>& writer, view::Frame& f) {
  std::string events;
  for (const auto& e : f.events) events += e + "\n";
  swarm_ViewFrame m{};
  m.episode = f.episode;
  m.seed = f.seed;
  m.t = f.t;
  m.horizon = f.horizon;
  m.grid = f.grid;
  m.realtime = f.realtime;
  m.bayes = f.bayes;
  m.reward = f.reward;
  m.episode_return = f.episode_return;
  m.verified = f.verified;
  m.mission = f.mission;
  m.false_claims = f.false_claims;
  m.done = f.done;
  m.success = f.success;
  m.synced = f.synced;
  m.deadline_misses = f.deadline_misses;
  borrow(m.blocked_cells, f.blocked_cells);
  borrow(m.uav_cells, f.uav_cells);
  borrow(m.uav_state, f.uav_state);
  borrow(m.freshness, f.freshness);
  borrow(m.buffered, f.buffered);
  borrow(m.target_cells, f.target_cells);
  borrow(m.target_verified, f.target_verified);
  borrow(m.m_t, f.m_t);
  borrow(m.m_u, f.m_u);
  m.events = events.data();
  writer.write(m);
}

view::Frame from_message(const swarm_ViewFrame& m) {
  view::Frame f;
  f.episode = m.episode;
  f.seed = m.seed;
  f.t = m.t;
  f.horizon = m.horizon;
  f.grid = m.grid;
  f.realtime = m.realtime;
  f.bayes = m.bayes;
  f.reward = m.reward;
  f.episode_return = m.episode_return;
  f.verified = m.verified;
  f.mission = m.mission;
  f.false_claims = m.false_claims;
  f.done = m.done;
  f.success = m.success;
  f.synced = m.synced;
  f.deadline_misses = m.deadline_misses;
  copy_out(m.blocked_cells, f.blocked_cells);
  copy_out(m.uav_cells, f.uav_cells);
  copy_out(m.uav_state, f.uav_state);
  copy_out(m.freshness, f.freshness);
  copy_out(m.buffered, f.buffered);
  copy_out(m.target_cells, f.target_cells);
  copy_out(m.target_verified, f.target_verified);
  copy_out(m.m_t, f.m_t);
  copy_out(m.m_u, f.m_u);
  f.events = lines(m.events);
  return f;
}

}  // namespace swarm::dds
