#pragma once
// Dempster–Shafer algebra on the frame {T (target), N (no target)}, docs/model.md §3.
// A mass function is (m_T, m_N, m_U) with m_U the mass on the whole frame.
#include <cmath>

namespace swarm::evidence {

struct Mass {
  double t = 0.0;
  double n = 0.0;
  double u = 1.0;
};

constexpr Mass kIgnorance{0.0, 0.0, 1.0};
constexpr Mass kCleared{0.0, 1.0, 0.0};  // what a claim resets a cell to
// Below this normaliser 1 − k the combination is total conflict (docs/model.md §3).
constexpr double kTotalConflict = 1e-12;

struct Combination {
  Mass mass;                    // m ⊕ e, or m unchanged on total conflict
  bool total_conflict = false;  // counted by the caller
};

// Dempster's rule m ⊕ e.
inline Combination combine(const Mass& m, const Mass& e) noexcept {
  const double conflict = m.t * e.n + m.n * e.t;
  const double normaliser = 1.0 - conflict;
  if (normaliser < kTotalConflict) return {m, true};
  const double scale = 1.0 / normaliser;  // one division instead of three
  return {{(m.t * e.t + m.t * e.u + m.u * e.t) * scale, (m.n * e.n + m.n * e.u + m.u * e.n) * scale,
           m.u * e.u * scale},
          false};
}

// Bayes' rule for the probability p of a target in a cell, given a reading's
// evidence e (MARL-DSC, docs/model.md §8). A reading's consonant mass carries
// its likelihood ratio: its plausibilities Pl_T = e_T + e_U and
// Pl_N = e_N + e_U are proportional to P(z | target) and P(z | no target)
// (a hit: 1 and p_f/p_h; a miss: (1−p_h)/(1−p_f) and 1), so
// p' = p·Pl_T / (p·Pl_T + (1 − p)·Pl_N). This is also what Dempster's rule
// gives for the Bayesian mass (p, 1 − p, 0). Returns false, leaving `p`
// alone, when the evidence contradicts a certainty (the normaliser is below
// kTotalConflict), which is counted like a DS total conflict.
inline bool bayes_update(double& p, const Mass& e) noexcept {
  const double with_target = p * (e.t + e.u);
  const double normaliser = with_target + (1.0 - p) * (e.n + e.u);
  if (normaliser < kTotalConflict) return false;
  p = with_target / normaliser;
  return true;
}

// Shafer discounting by reliability w in [0, 1].
inline Mass discount(const Mass& m, double w) noexcept {
  return {w * m.t, w * m.n, 1.0 - w * (m.t + m.n)};
}

inline double xlogx(double x) noexcept { return x > 0.0 ? x * std::log(x) : 0.0; }

// Deng entropy in nats; for two singletons and the frame it is
// −m_T ln m_T − m_N ln m_N − m_U ln(m_U / 3): ln 3 at ignorance, 0 at
// certainty, and at most ln 5, reached at (1/5, 1/5, 3/5).
inline double deng_entropy(const Mass& m) noexcept {
  return -xlogx(m.t) - xlogx(m.n) - (m.u > 0.0 ? m.u * std::log(m.u / 3.0) : 0.0);
}

// The freshness weight ψ = exp(−η·age) of evidence recorded `age` steps ago.
inline double freshness_weight(double rate, int age) noexcept { return std::exp(-rate * age); }

// Is m a mass function: finite, non-negative, summing to 1 within `tolerance`?
inline bool is_valid_mass(const Mass& m, double tolerance = 1e-9) noexcept {
  if (!std::isfinite(m.t) || !std::isfinite(m.n) || !std::isfinite(m.u)) return false;
  if (m.t < 0.0 || m.n < 0.0 || m.u < 0.0) return false;
  return std::fabs(m.t + m.n + m.u - 1.0) <= tolerance;
}

}  // namespace swarm::evidence
