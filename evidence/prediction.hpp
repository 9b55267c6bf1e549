#pragma once
// The prediction step of moving-target search, in belief-function form
// (docs/model.md §3, "A belief that moves with the targets"; belief.prediction
// motion). After each step every map is carried forward by the targets' motion
// model: each cell's mass function becomes the mixture of its own and its
// neighbours' with the weights the motion kernel gives the moves into it,
//
//     m'(c) = Σ_{c'} w(c' → c) · m(c') + (1 − Σ_{c'} w(c' → c)) · (0, 1, 0),
//
// plane by plane (m_T and m_N; m_U is what they leave), w the chance that what
// is at c after the step came from c'. The walk's weights into every cell sum
// to 1; a current's sum to less at its upstream edge (nothing comes from
// beyond the grid: the rest is the certainty that no target came) and to more
// at its downstream edge (targets gather there), where they are normalised to
// 1. Either way the cell's new mass function is a convex mixture of mass
// functions, so the map stays valid; on a Bayesian map (m_U = 0, m_T = p) it
// is the Bayesian prediction p'(c) = Σ P(c' → c) p(c') exactly, except at a
// current's downstream edge.
//
// The kernel is composed of passes, each a gather over the L × L plane with
// the chances of each move into a cell: the current's step along x, then along
// y (drift), then the random walk's 5-point step. Each pass touches every cell
// once, O(L²) a plane.
#include <Eigen/Core>

#include "core/scenario.hpp"

namespace swarm::evidence {

// A pass's chances of a ±1 step along one axis.
struct AxisStep {
  double plus = 0.0;   // P(+1)
  double minus = 0.0;  // P(−1)
  bool moves() const noexcept { return plus > 0.0 || minus > 0.0; }
};

// One step of the targets' motion model as the maps take it: a walk of speed
// `walk` (a 4-neighbour move with probability walk) after a current's steps
// along x and y. Static targets: nothing moves.
struct MotionKernel {
  double walk = 0.0;
  AxisStep drift_x, drift_y;
};
// The scenario's: random_walk and drift's walk at targets.speed; evasive's
// flight taken as a walk at that speed (its direction depends on the UAVs,
// which the maps do not follow); a drift's current in its direction, or, drawn
// per episode, its per-axis mean over the direction (u/π each way).
MotionKernel motion_kernel(const core::TargetMotionConfig& motion);

class Prediction {
 public:
  Prediction() = default;  // none: the identity
  // The scenario's: none unless belief.prediction is motion and the targets move.
  static Prediction of(const core::Scenario& scenario);
  // On an L × L grid: the walk's speed v (a 4-neighbour move with probability v)
  // after the current's steps along x and y.
  Prediction(int side, double walk, AxisStep drift_x, AxisStep drift_y);

  bool active() const noexcept { return side_ > 0; }
  int side() const noexcept { return side_; }
  // Carries one plane (side² values, row-major, flat index y·L + x) forward;
  // `empty` is the plane's value for a cell certainly without a target (0 on
  // a T plane, 1 on an N plane, in the plane's stored form), mixed in where
  // nothing can come from beyond the grid (the upstream edge of a current).
  void apply(Eigen::ArrayXd& plane, double empty) const;

 private:
  void axis_pass(const Eigen::ArrayXd& from, Eigen::ArrayXd& to, AxisStep step, bool along_x, double empty) const;
  void walk_pass(const Eigen::ArrayXd& from, Eigen::ArrayXd& to) const;

  int side_ = 0;
  double walk_ = 0.0;
  AxisStep drift_x_, drift_y_;
  mutable Eigen::ArrayXd scratch_;  // sized once: a step allocates nothing
};

}  // namespace swarm::evidence
