#pragma once
// What the rule-based baselines share (docs/model.md §8): reading the UAV's
// own cell and whether it is blocked off the observation, scoring the five
// moves, breaking ties on the policy's own random stream, and the way out of
// a blocked zone.
#include "agents/observation.hpp"
#include "core/grid.hpp"
#include "core/rng.hpp"

namespace swarm::policies {

// Where the UAV stands and whether that cell is blocked. Throws
// std::invalid_argument naming `policy` when the observation is missing or
// carries no own-cell one-hot.
struct Whereabouts {
  core::Cell here;
  bool blocked = false;
};
Whereabouts whereabouts(const agents::ObservationView& observation, const char* policy);

// The score of each of the five actions; a move off the grid is not allowed
// (it would stay, which the stay action already scores).
struct MoveScores {
  double score[core::kActionCount] = {};
  bool allowed[core::kActionCount] = {};
};

// Scores the actions from `first_action` on (kStay to include staying):
// score(cell) for each whose cell is on the grid; a move off the grid is left
// out, being the same as staying.
template <class Score>
MoveScores score_moves(const core::Grid& grid, core::Cell here, int first_action, Score&& score) {
  MoveScores moves;
  for (int action = first_action; action < core::kActionCount; ++action) {
    const core::Cell next{here.x + core::kActionDx[action], here.y + core::kActionDy[action]};
    if (!grid.contains(next)) continue;
    moves.allowed[action] = true;
    moves.score[action] = score(next);
  }
  return moves;
}

// The allowed action with the highest (or lowest) score; scores within 1e-9
// tie, and ties go to `rng`, uniformly (no draw when one action is best).
int pick_best(const MoveScores& moves, bool maximise, core::Rng& rng);

// On a blocked cell: a move along a shortest path to the nearest accessible
// cell, ties to `rng`; stay when no cell of the grid is accessible.
int way_out_of_blockage(const agents::ObservationView& observation, core::Cell here, core::Rng& rng);

}  // namespace swarm::policies
