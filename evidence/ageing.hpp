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
#include "evidence/mass.hpp"

namespace swarm::evidence {

struct Weights {
  double t = 0.0;  // w_T: evidence for a target, in nats of likelihood ratio
  double n = 0.0;  // w_N: evidence against
};

inline Weights operator+(Weights a, Weights b) noexcept { return {a.t + b.t, a.n + b.n}; }

// The weights of a separable mass function: m_T / m_U = e^{w_T} − 1 and
// m_N / m_U = e^{w_N} − 1. A dogmatic mass (m_U = 0) has an infinite weight.
inline Weights weights_of(const Mass& m) noexcept {
  constexpr double kInfinite = std::numeric_limits<double>::infinity();
  if (m.u <= 0.0) return {m.t > 0.0 ? kInfinite : 0.0, m.n > 0.0 ? kInfinite : 0.0};
  return {std::log1p(m.t / m.u), std::log1p(m.n / m.u)};
}

// The mass function of weights: the simple supports s = 1 − e^{−w} on T and on
// N combined by Dempster's rule, (s_T(1 − s_N), s_N(1 − s_T), (1 − s_T)(1 − s_N))
// over 1 − s_T·s_N. Both weights infinite is total conflict: ignorance.
inline Mass mass_of(const Weights& w) noexcept {
  const double keep_t = std::exp(-w.t), keep_n = std::exp(-w.n);  // 1 − s
  const double s_t = -std::expm1(-w.t), s_n = -std::expm1(-w.n);
  const double normaliser = 1.0 - s_t * s_n;
  if (!(normaliser > 0.0)) return kIgnorance;
  return {s_t * keep_n / normaliser, s_n * keep_t / normaliser, keep_t * keep_n / normaliser};
}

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

// Per-step survival of each weight: T evidence keeps 1 − a, N evidence 1 − b.
struct AgeingLaw {
  double keep_t = 1.0;
  double keep_n = 1.0;
  static AgeingLaw of(const Turnover& turnover) noexcept { return {1.0 - turnover.leave, 1.0 - turnover.enter}; }
  // The weights `age` steps later.
  Weights aged(const Weights& w, int age) const noexcept { return {scaled(w.t, keep_t, age), scaled(w.n, keep_n, age)}; }

 private:
  // w·keep^age; none is left once the survival is 0, even of an infinite weight.
  static double scaled(double w, double keep, int age) noexcept {
    if (age == 0) return w;
    return keep == 0.0 ? 0.0 : w * std::pow(keep, age);
  }
};

}  // namespace swarm::evidence
