#pragma once
// Age-aware fusion that follows the motion (aoi.rule propagate, docs/model.md
// §4): a record of age a is fused as the targets' motion says it speaks for
// now. A hit at c says a target was at c a steps ago; it is now at c' with the
// a-step transition probability P_a(c → c'), so the hit is fused into every
// cell it could have reached, discounted by that probability. A miss at c says
// no target was there; it still holds if the cell's occupant stayed, so it is
// discounted by P_a(c → c), the chance of being there again after a steps.
//
// The a-step probabilities are those of the motion kernel of
// evidence/prediction.hpp on an unbounded grid (a stencil of offsets, the
// a-fold convolution of the one-step kernel), computed once per age.
#include <vector>

#include "core/scenario.hpp"
#include "evidence/prediction.hpp"

namespace swarm::evidence {

// P_a(offset): the chance that a target moves by (dx, dy) in a steps.
struct Stencil {
  int radius = 0;          // |dx|, |dy| ≤ radius
  std::vector<double> p;   // (2·radius + 1)², row-major by dy then dx
  double at(int dx, int dy) const noexcept {
    if (dx < -radius || dx > radius || dy < -radius || dy > radius) return 0.0;
    const int side = 2 * radius + 1;
    return p[static_cast<std::size_t>((dy + radius) * side + (dx + radius))];
  }
};

class Propagation {
 public:
  Propagation() = default;  // inactive
  // The scenario's: active when aoi.rule is propagate and freshness weighting
  // is on (whether or not the targets move).
  static Propagation of(const core::Scenario& scenario);
  // A walk of speed `walk` after a current's steps along x and y (as Prediction's).
  Propagation(double walk, AxisStep drift_x, AxisStep drift_y);

  bool active() const noexcept { return active_; }
  // The a-step stencil (a ≥ 0); computed on first use, kept.
  const Stencil& after(int age);

 private:
  Stencil step(const Stencil& from) const;

  bool active_ = false;
  double walk_ = 0.0;
  AxisStep drift_x_, drift_y_;
  std::vector<Stencil> by_age_;
};

}  // namespace swarm::evidence
