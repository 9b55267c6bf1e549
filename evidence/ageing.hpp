#pragma once
// Evidence that ages with the world (docs/model.md §3, "Ageing with moving
// targets"). Every reading is a simple support function on T or on N, so a
// cell's belief is the Dempster combination of such functions and is held
// exactly by two weights of evidence, w_T = −ln(1 − s_T) and w_N = −ln(1 − s_N):
// Dempster's rule adds weights. Ageing scales each weight by the probability
// that what it is about still holds: T evidence by (1 − a)^Δ (the target has
// not moved away), N evidence by (1 − b)^Δ (no target has moved in). Scaling is
// linear, so it commutes with fusion: a record fused late, aged by its age,
// gives the map it would have had fused on time and aged since.
#include <cmath>
#include <limits>

#include "core/scenario.hpp"
#include "evidence/belief_map.hpp"
#include "evidence/mass.hpp"

namespace swarm::evidence {

// A target's per-step chances under the scenario's motion model: `leave`, that
// an active target moves off its cell (a); `enter`, that a target moves onto a
// given empty cell (b): at a uniform density ρ = H / L² the flow in equals the
// flow out, b = ρ·a. Static targets: both 0.
struct Turnover {
  double leave = 0.0;
  double enter = 0.0;
};

inline Turnover turnover(const core::Scenario& s) noexcept {
  const auto& m = s.target_motion;
  double stay = 1.0;
  switch (m.model) {
    case core::TargetMotion::kStatic: return {};
    case core::TargetMotion::kRandomWalk:
    case core::TargetMotion::kEvasive: stay = 1.0 - m.speed; break;
    case core::TargetMotion::kDrift: {
      // The current moves a target in x with probability u·|cos θ| and in y with
      // u·|sin θ|, each drawn apart. A direction drawn per episode is not known to
      // the map: its mean over θ, E|cos θ| = E|sin θ| = 2/π, E|cos θ sin θ| = 1/π.
      constexpr double kPi = 3.14159265358979323846;
      const double u = m.drift_speed;
      double current_stays = 1.0 - 4.0 * u / kPi + u * u / kPi;
      if (m.drift_direction >= 0) {
        const double theta = m.drift_direction * kPi / 180.0;
        current_stays = (1.0 - u * std::fabs(std::cos(theta))) * (1.0 - u * std::fabs(std::sin(theta)));
      }
      stay = current_stays * (1.0 - m.speed);
      break;
    }
  }
  const double leave = 1.0 - stay;
  const double density = static_cast<double>(s.target_count) / (static_cast<double>(s.grid_size) * s.grid_size);
  return {leave, density * leave};
}

// Per-step survival of each weight, the map's ageing step under the law: T
// evidence keeps 1 − a, N evidence 1 − b.
struct AgeingLaw {
  AgeStep keep;
  static AgeingLaw of(const Turnover& turnover) noexcept { return {{1.0 - turnover.leave, 1.0 - turnover.enter}}; }
  // The weights `age` steps later.
  Weights aged(const Weights& w, int age) const noexcept { return {scaled(w.t, keep.t, age), scaled(w.n, keep.n, age)}; }

 private:
  // w·keep^age; none is left once the survival is 0, even of an infinite weight.
  static double scaled(double w, double keep, int age) noexcept {
    if (age == 0) return w;
    return keep == 0.0 ? 0.0 : w * std::pow(keep, age);
  }
};

// The map of the ground station's claims under the scenario (belief.model,
// belief.ageing): Dempster–Shafer masses, weights of evidence under the law
// of motion, or a Bayesian p with the prior H/L².
inline BeliefModel claims_model(const core::Scenario& s) noexcept {
  if (s.belief_model == core::BeliefModel::kBayes) return {true, s.target_prior(), false};
  return {false, 0.0, s.belief_ageing == core::BeliefAgeing::kMotion};
}

// The map the UAVs are sent and observe: the ground station's own, or
// MARL-DSC's Bayesian map (belief.observed bayes).
inline BeliefModel observed_model(const core::Scenario& s) noexcept {
  if (s.observed_belief == core::ObservedBelief::kBayes) return {true, s.target_prior(), false};
  return claims_model(s);
}

// One step of a map's ageing under the scenario (belief.ageing). The paper's
// decay scales both masses by belief.decay. The law of motion scales the
// weights of evidence by (1 − a, 1 − b); on a Bayesian map it moves p toward
// the prior by 1 − a − b: the Markov prediction p' = p(1 − a) + (1 − p)·b,
// whose fixed point b/(a + b) = ρ/(1 + ρ) is taken as the prior ρ.
inline AgeStep map_ageing(const core::Scenario& s, const BeliefModel& model) noexcept {
  if (s.belief_ageing == core::BeliefAgeing::kDecay) return {s.belief_decay, s.belief_decay};
  const Turnover chances = turnover(s);
  if (model.bayes) return {1.0 - chances.leave - chances.enter, 1.0};
  return AgeingLaw::of(chances).keep;
}

}  // namespace swarm::evidence
