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

// Each sequence field with its vector in the frame, the same order both ways.
template <class Message, class Visit>
void sequences(view::Frame& f, Message& m, Visit visit) {
  visit(f.blocked_cells, m.blocked_cells);
  visit(f.uav_cells, m.uav_cells);
  visit(f.uav_state, m.uav_state);
  visit(f.freshness, m.freshness);
  visit(f.buffered, m.buffered);
  visit(f.in_flight, m.in_flight);
  visit(f.burst_bad, m.burst_bad);
  visit(f.target_cells, m.target_cells);
  visit(f.target_verified, m.target_verified);
  visit(f.m_t, m.mass_t);
  visit(f.m_u, m.mass_u);
}

}  // namespace

void write_view(const Writer<swarm_ViewFrame>& writer, view::Frame& f) {
  std::string events;
  for (const auto& e : f.events) events += e + "\n";
  swarm_ViewFrame m{};
  copy_scalars(f, m);
  sequences(f, m, [](auto& values, auto& sequence) { borrow(sequence, values); });
  m.events = events.data();
  writer.write(m);
}

view::Frame from_message(const swarm_ViewFrame& m) {
  view::Frame f;
  copy_scalars(m, f);
  sequences(f, m, [](auto& values, const auto& sequence) { copy_out(sequence, values); });
  f.events = lines(m.events);
  return f;
}

}  // namespace swarm::dds
