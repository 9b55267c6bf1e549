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

// The fields view::Frame and swarm_ViewFrame share by name, either way.
template <class From, class To>
void copy_scalars(const From& from, To& to) {
  to.episode = from.episode;
  to.seed = from.seed;
  to.t = from.t;
  to.horizon = from.horizon;
  to.grid = from.grid;
  to.realtime = from.realtime;
  to.bayes = from.bayes;
  to.reward = from.reward;
  to.episode_return = from.episode_return;
  to.verified = from.verified;
  to.mission = from.mission;
  to.false_claims = from.false_claims;
  to.done = from.done;
  to.success = from.success;
  to.synced = from.synced;
  to.deadline_misses = from.deadline_misses;
}

}  // namespace

void write_view(const Writer<swarm_ViewFrame>& writer, view::Frame& f) {
  std::string events;
  for (const auto& e : f.events) events += e + "\n";
  swarm_ViewFrame m{};
  copy_scalars(f, m);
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
  copy_scalars(m, f);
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
