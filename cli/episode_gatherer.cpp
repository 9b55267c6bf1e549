#include "cli/episode_gatherer.hpp"

#include "core/digest.hpp"

namespace swarm::cli {

EpisodeGatherer::EpisodeGatherer(int agent_processes, std::chrono::milliseconds agent_grace)
    : agent_processes_(agent_processes), agent_grace_(agent_grace) {}

bool EpisodeGatherer::add(const swarm_EpisodeReport& r, Clock::time_point now) {
  if (r.episode < summed_) {
    // A restarted ground station may report an episode again: only an
    // agent's late report leaves something out.
    if (r.role == dds::kAgentRole) ++late_;
    return false;
  }
  GatheredEpisode& g = pending_[r.episode];
  g.episode = r.episode;
  g.samples += r.samples_written;
  if (r.role == dds::kSimulatorRole) {
    g.sim = r, g.have_sim = true;
    g.sim.events = nullptr;  // points into the message, which its reader owns
    g.events = r.events ? r.events : "";
    g.sim.target_starts = {};
    g.sim.target_moves = {};
    g.sim.reliability = {};
    g.sim.claim_log = {};
    g.claims.clear();
    for (uint32_t i = 0; i + 3 < r.claim_log._length; i += 4)
      g.claims.push_back({r.claim_log._buffer[i], r.claim_log._buffer[i + 1], r.claim_log._buffer[i + 2], r.claim_log._buffer[i + 3]});
    g.target_starts.assign(r.target_starts._buffer, r.target_starts._buffer + r.target_starts._length);
    g.target_moves.clear();
    for (uint32_t i = 0; i + 2 < r.target_moves._length; i += 3)
      g.target_moves.push_back({r.target_moves._buffer[i], r.target_moves._buffer[i + 1], r.target_moves._buffer[i + 2]});
  } else if (r.role == dds::kGroundStationRole) {
    g.ground = r, g.have_ground = true;
    g.ground.events = nullptr;
    g.ground.target_starts = {};
    g.ground.target_moves = {};
    g.ground.claim_log = {};
    g.ground.reliability = {};
    g.reliability.assign(r.reliability._buffer, r.reliability._buffer + r.reliability._length);
    g.ground_at = now;
  } else if (r.role == dds::kAgentRole) {
    ++g.agent_reports;
    g.buffered += r.records_buffered;
    g.dropped += r.records_dropped;
    g.resent += r.records_resent;
  }
  return true;
}

std::optional<GatheredEpisode> EpisodeGatherer::next(Clock::time_point now) {
  const auto it = pending_.find(summed_);
  if (it == pending_.end()) return std::nullopt;
  const GatheredEpisode& g = it->second;
  const bool agents_in = g.agent_reports >= agent_processes_ || (g.have_ground && now - g.ground_at > agent_grace_);
  if (!g.have_sim || !g.have_ground || !agents_in) return std::nullopt;
  GatheredEpisode done = g;
  pending_.erase(it);
  ++summed_;
  return done;
}

std::string EpisodeGatherer::waiting_for() const {
  const auto it = pending_.find(summed_);
  std::string missing;
  const auto add = [&](const std::string& what) { missing += (missing.empty() ? "" : ", ") + what; };
  if (it == pending_.end()) {
    add("no report at all");
  } else {
    const GatheredEpisode& g = it->second;
    if (!g.have_sim) add("the simulator's report");
    if (!g.have_ground) add("the ground station's report");
    if (g.agent_reports < agent_processes_)
      add(std::to_string(g.agent_reports) + " of " + std::to_string(agent_processes_) + " agent reports");
  }
  return "episode " + std::to_string(summed_) + ": " + missing;
}

policies::EpisodeResult episode_result(const GatheredEpisode& g) {
  policies::EpisodeResult r;
  r.seed = g.sim.seed;
  auto& m = r.metrics;
  m.episode_return = g.sim.episode_return;
  m.success = g.sim.success;
  m.verified = g.sim.verified;
  m.length = g.sim.length;
  m.false_claims = g.sim.false_claims;
  m.first_false_claim = g.sim.first_false_claim;
  m.false_claims_exceeded = g.sim.false_claims_exceeded;
  m.blocked_steps = g.sim.blocked_steps;
  m.outage_steps = g.sim.outage_steps;
  m.records_delayed = g.sim.records_delayed;
  m.delay_steps = g.sim.delay_steps;
  m.peak_freshness = g.sim.peak_freshness;
  m.mean_freshness = g.sim.mean_freshness;
  m.records_synced = g.ground.records_synced;
  m.conflicts = g.ground.conflicts;
  m.records_buffered = g.buffered;
  m.records_dropped = g.dropped;
  core::Digest digest = core::Digest::resume(g.sim.digest);
  digest.add(g.ground.digest);
  r.digest = digest.value();
  r.target_starts = g.target_starts;
  r.target_moves = g.target_moves;
  r.claims = g.claims;
  for (const auto& c : g.claims)
    if (c.verified()) r.verified_at.push_back(c.t);
  r.reliability = g.reliability;
  return r;
}

}  // namespace swarm::cli
