#pragma once
// Dempster–Shafer algebra on the frame {T (target), N (no target)}, docs/model.md §3.
// A mass function is (m_T, m_N, m_U) with m_U the mass on the whole frame.
#include <cmath>
#include <limits>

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

// Weights of evidence (docs/model.md §3, "Ageing with moving targets"). Every
// reading is a simple support function on T or on N, so a cell's belief is the
// Dempster combination of such functions and is held exactly by two weights,
// w_T = −ln(1 − s_T) and w_N = −ln(1 − s_N): Dempster's rule adds weights.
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
// over 1 − s_T·s_N. Computed divided through by e^{−w} of the smaller weight,
// so that two large weights (much evidence both ways) neither underflow nor
// give 0/0: with x ≤ y the two weights and r = e^{−(y − x)}, the smaller's
// mass is (1 − e^{−x})·r / D, the larger's (1 − e^{−y}) / D and m_U e^{−y} / D,
// D = 1 + r − e^{−y}. Both weights infinite is total conflict: ignorance.
inline Mass mass_of(const Weights& w) noexcept {
  const bool t_smaller = w.t <= w.n;
  const double x = t_smaller ? w.t : w.n, y = t_smaller ? w.n : w.t;
  if (x == std::numeric_limits<double>::infinity()) return kIgnorance;
  const double ratio = std::exp(x - y), keep_y = std::exp(-y);
  const double inverse = 1.0 / (1.0 + ratio - keep_y);
  const double smaller = -std::expm1(-x) * ratio * inverse, larger = -std::expm1(-y) * inverse;
  return {t_smaller ? smaller : larger, t_smaller ? larger : smaller, keep_y * inverse};
}

// The largest weight a map holds: a certainty (m_U = 0, an infinite weight) is
// held as m_U = 2^−52, the nearest a double below 1 comes to it, so that ageing
// can weaken it (a claimed cell's (0, 1, 0), docs/model.md §3).
constexpr double kCertainWeight = 36.043653389117154;  // 52 ln 2

inline Weights finite_weights_of(const Mass& m) noexcept {
  const Weights w = weights_of(m);
  return {std::fmin(w.t, kCertainWeight), std::fmin(w.n, kCertainWeight)};
}

// Is m a mass function: finite, non-negative, summing to 1 within `tolerance`?
inline bool is_valid_mass(const Mass& m, double tolerance = 1e-9) noexcept {
  if (!std::isfinite(m.t) || !std::isfinite(m.n) || !std::isfinite(m.u)) return false;
  if (m.t < 0.0 || m.n < 0.0 || m.u < 0.0) return false;
  return std::fabs(m.t + m.n + m.u - 1.0) <= tolerance;
}

}  // namespace swarm::evidence
