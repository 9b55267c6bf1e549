#pragma once
// What a UAV carries (docs/model.md §4, §6): its freshness index Δ, the buffer of
// evidence recorded without a link, and — in gated downlink mode — its own copy
// of the belief map, valid while it has no link.
#include <algorithm>

#include "agents/evidence_buffer.hpp"
#include "evidence/belief_map.hpp"

namespace swarm::agents {

struct OnboardState {
  int freshness = 0;  // Δ_k: steps spent without a link so far
  EvidenceBuffer buffer;
  evidence::BeliefMap local;
  // While true the UAV's belief is the ground station's map itself (it has a
  // link, or the downlink is ideal); `local` is stale and unused.
  bool belief_is_global = true;

  void update_link(bool linked) noexcept { freshness = linked ? 0 : freshness + 1; }
  // The freshness term min(Δ/Δmax, 1) of the reward and the observation.
  double staleness(double aoi_max) const noexcept { return std::min(freshness / aoi_max, 1.0); }
};

}  // namespace swarm::agents
