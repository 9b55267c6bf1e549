#pragma once
// The global belief map of docs/model.md §3: one mass function per cell.
//
// Ageing scales every cell every step. Doing that eagerly costs O(L²) per step,
// so the map stores its two planes (m_T and m_N, or the weights of evidence
// w_T and w_N) each divided by a scale of its own, and ages by scaling those
// two numbers; m_U is what the planes leave. Reads and writes convert, so
// callers only ever see true masses.
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>

#include "evidence/entropy.hpp"
#include "evidence/mass.hpp"
#include "evidence/prediction.hpp"

namespace swarm::evidence {

// A number for each of a map's two planes, T's and N's.
struct PerPlane {
  double t = 1.0;
  double n = 1.0;
  friend bool operator==(const PerPlane& a, const PerPlane& b) { return a.t == b.t && a.n == b.n; }
};

// One step of ageing: the factors a map's T and N planes are scaled by. The
// paper's decay w scales both masses, {w, w}; the law of motion scales the
// weights of evidence, {1 − a, 1 − b} (docs/model.md §3); a Bayesian map's
// p − prior is scaled by t.
using AgeStep = PerPlane;

// What a map holds per cell. Dempster–Shafer masses start at ignorance
// (0, 0, 1), stored as masses or, under the law of motion (belief.ageing
// motion), as weights of evidence, which age linearly and add on fusion.
// MARL-DSC's Bayesian map (docs/model.md §8) holds a target probability p,
// starting at the prior H/L², seen by every reader as the Bayesian mass
// (p, 1 − p, 0): its Deng entropy is then p's binary Shannon entropy, so the
// evidence gain, the claim test on m_T and the cleared state (0, 1, 0)
// (p = 0) need nothing of their own.
struct BeliefModel {
  bool bayes = false;
  double prior = 0.0;    // bayes: p before any reading
  bool weights = false;  // DS: store weights of evidence rather than masses
};

class BeliefMap {
 public:
  explicit BeliefMap(int cells = 0, BeliefModel model = {});

  void reset();  // every cell to ignorance (0, 0, 1), or to the prior
  int cells() const { return static_cast<int>(t_.size()); }
  const BeliefModel& model() const { return model_; }
  // Belief planes an observation carries: m_T, m_N, m_U, or p alone.
  int planes() const { return model_.bayes ? 1 : 3; }

  Mass at(int cell) const noexcept {
    if (model_.bayes) {
      const double p = std::clamp(model_.prior + scale_t_ * t_[cell], 0.0, 1.0);
      return {p, 1.0 - p, 0.0};
    }
    if (model_.weights) return mass_of({scale_t_ * t_[cell], scale_n_ * n_[cell]});
    const double t = scale_t_ * t_[cell];
    const double n = scale_n_ * n_[cell];
    const double u = 1.0 - t - n;
    return {t, n, u > 0.0 ? u : 0.0};
  }
  void set(int cell, const Mass& m) noexcept {
    if (model_.bayes) {  // p's distance from the prior is what ages
      t_[cell] = (m.t - model_.prior) * inverse_scale_t_;
      return;
    }
    if (model_.weights) {
      set_weights(cell, finite_weights_of(m));
      return;
    }
    t_[cell] = m.t * inverse_scale_t_;
    n_[cell] = m.n * inverse_scale_n_;
  }

  // Dempster-combines evidence into a cell (Bayes' rule on p for a Bayesian
  // map; adding weights for a map of weights); returns false on total
  // conflict (the cell is left unchanged). A ledger, when given, records the
  // change for the entropy gain.
  bool fuse(int cell, const Mass& evidence, GainLedger* ledger = nullptr) noexcept {
    const Mass before = at(cell);
    Mass after;
    if (model_.bayes) {
      double p = before.t;
      if (!bayes_update(p, evidence)) return false;
      after = {p, 1.0 - p, 0.0};
      set(cell, after);
    } else if (model_.weights) {
      set_weights(cell, weights(cell) + finite_weights_of(evidence));
      after = at(cell);
    } else {
      const Combination combined = combine(before, evidence);
      if (combined.total_conflict) return false;
      after = combined.mass;
      set(cell, after);
    }
    if (ledger) ledger->record(before, after);
    return true;
  }

  // Ages every cell by one step: scales the T plane by step.t and the N plane
  // by step.n (docs/model.md §3).
  void age(AgeStep step) noexcept;
  // The paper's decay: discounts every cell by w (docs/model.md §3, global
  // decay); a Bayesian map's p moves toward the prior by the same factor:
  // p ← p0 + w·(p − p0).
  void decay(double w) noexcept { age({w, w}); }
  // Carries every cell forward by the targets' motion (belief.prediction,
  // docs/model.md §3): each plane's stored values become the kernel's mixture
  // of neighbours. The scales are common to a plane and the mixture is linear,
  // so this is the mixture of the masses (of p − prior on a Bayesian map,
  // whose mixture weights sum to 1). Not for a map of weights of evidence
  // (refused by the scenario's validation): throws std::logic_error.
  void predict(const Prediction& prediction);

  void copy_from(const BeliefMap& other);

  // Writes planes() planes of cells() floats each from `planes` on: m_T, m_N
  // and m_U, or p.
  void write_planes(float* planes) const noexcept;

  // The stored form, for copying a map bit for bit between processes: each
  // cell's two planes (m_T and m_N, or w_T and w_N; for a Bayesian map
  // p − prior and 0), each divided by its plane's scale.
  PerPlane scale() const noexcept { return {scale_t_, scale_n_}; }
  // How often ageing has folded a plane's scale into its stored values, which
  // changes every cell's stored form (a replica must then be sent them all).
  long long folds() const noexcept { return folds_; }
  PerPlane inverse_scale() const noexcept { return {inverse_scale_t_, inverse_scale_n_}; }
  double stored_t(int cell) const noexcept { return t_[cell]; }
  double stored_n(int cell) const noexcept { return n_[cell]; }
  void set_stored(int cell, double t, double n) noexcept {
    t_[cell] = t;
    n_[cell] = n;
  }
  // The planes' scales as another map has them: with its changed cells'
  // stored values (set_stored), a replica becomes that map bit for bit.
  void set_scales(PerPlane scale, PerPlane inverse_scale) noexcept {
    scale_t_ = scale.t, inverse_scale_t_ = inverse_scale.t;
    scale_n_ = scale.n, inverse_scale_n_ = inverse_scale.n;
  }

  double entropy(int cell) const noexcept { return deng_entropy(at(cell)); }
  std::uint64_t digest() const noexcept;  // of the true masses, bit-exact

 private:
  Weights weights(int cell) const noexcept { return {scale_t_ * t_[cell], scale_n_ * n_[cell]}; }
  void set_weights(int cell, const Weights& w) noexcept {
    t_[cell] = w.t * inverse_scale_t_;
    n_[cell] = w.n * inverse_scale_n_;
  }

  BeliefModel model_;
  Eigen::ArrayXd t_;
  Eigen::ArrayXd n_;
  long long folds_ = 0;  // how often age() folded a plane's scale into its cells
  double scale_t_ = 1.0, inverse_scale_t_ = 1.0;
  double scale_n_ = 1.0, inverse_scale_n_ = 1.0;
};

}  // namespace swarm::evidence
