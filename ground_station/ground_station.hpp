#pragma once
// The ground station's logic (docs/model.md §3–5): the only global belief map, the
// fusion of delivered evidence with its freshness weight, claims and ageing.
// With belief.observed bayes (MARL-DSC, §8) it also keeps the map the UAVs
// observe: a Bayesian target probability fed the same records unweighted,
// cleared by the same claims and aged by its own law; claims, the evidence gain
// and the digest stay on the main map.
// The in-process Env and the swarm-gs process both drive this class, so the
// two compute the same map bit for bit.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "core/grid.hpp"
#include "core/scenario.hpp"
#include "evidence/ageing.hpp"
#include "evidence/belief_map.hpp"
#include "evidence/entropy.hpp"
#include "evidence/evidence.hpp"
#include "evidence/propagation.hpp"
#include "evidence/reliability.hpp"

namespace swarm::gs {

// When the ground station claims a cell: m_T ≥ τ_T and m_U ≤ τ_U; on a
// Bayesian map p ≥ verify.probability (its m_U is 0).
inline evidence::ClaimRule claim_rule(const core::Scenario& scenario) {
  if (scenario.belief_model == core::BeliefModel::kBayes) return {scenario.verify_probability, 1.0};
  return {scenario.verify_belief, scenario.verify_undetermined};
}

class GroundStation {
 public:
  explicit GroundStation(const core::Scenario& scenario);

  void reset();  // all-ignorant map, counters to zero

  // §5.4. Starts the step's evidence gain, and fixes the step's reliability
  // weights (reliability.discount).
  void begin_step() {
    ledger_.clear();
    fused_cells_.clear();
    ++fusion_round_;
    if (discounting_) reliability_.begin_step();
  }
  // Fuses one delivered record of UAV `uav` at step `now`: a record observed
  // earlier was buffered on board (or delayed) and is weighted by its age
  // first (the sync rule: ψ, or the law of motion under aoi.rule motion); with
  // reliability.discount it is discounted by its UAV's reliability too, after
  // its conflict with the map has been taken into the estimate.
  // With aoi.rule propagate a late record is fused where its target could be
  // now (deliver_propagated), and propagated_cells() lists the cells it changed.
  void deliver(const evidence::EvidenceRecord& record, int now, int uav = 0) {
    const bool buffered = record.t_obs < now;
    if (propagation_.active()) {
      if (buffered) return deliver_propagated(record, now, uav);
      touched_.clear();  // a record on time changes its own cell alone
    }
    synced_ += buffered ? 1 : 0;
    evidence::Mass e = buffered ? sync_.weighted(record, now) : record.evidence;
    if (discounting_) {
      reliability_.observe(uav, map_.at(record.cell), record.evidence);
      const double w = reliability_.weight(uav);
      if (w < 1.0) e = evidence::discount(e, w);
    }
    fuse_into(record.cell, e, record.t_obs);
    // Bayes' rule on p cannot meet a total conflict from a valid reading
    // unless p is exactly 0 or 1, and then it leaves p alone: nothing to count.
    if (separate_observed_) observed_.fuse(record.cell, record.evidence);
  }
  // aoi.rule propagate: whether a late record may change other cells than its
  // own, and the cells the last such delivery fused into.
  bool propagating() const noexcept { return propagation_.active(); }
  const std::vector<int>& propagated_cells() const noexcept { return touched_; }
  // G_t: Σ E(before) − E(after) over the step's fusions.
  double evidence_gain() noexcept { return ledger_.gain(); }

  // §5.5. Judges cells once each; for every cell that qualifies calls
  // judge(cell, observed), `observed` being the observation step of the
  // newest record fused into the cell since it was last reset, and resets it
  // to (0, 1, 0). claims.where covered (the paper's): the cells of the
  // coverage zones around the linked UAVs' positions, UAV by UAV, each zone
  // in ascending flat order; fused: every cell a record was fused into this
  // step, ascending flat order, wherever the UAVs are. Either way the order
  // of judgements is the same wherever this runs.
  template <class Judge>
  void claim(const core::Cell* linked_positions, std::size_t count, Judge&& judge) {
    ++judging_round_;
    const auto judge_cell = [&](int cell) {
      if (judged_in_[cell] == judging_round_) return;
      judged_in_[cell] = judging_round_;
      if (!claim_.qualifies(map_.at(cell))) return;
      judge(cell, observed_step_[cell]);
      map_.set(cell, evidence::kCleared);
      observed_step_[cell] = 0;
      if (separate_observed_) observed_.set(cell, evidence::kCleared);  // p = 0
    };
    if (claim_where_ == core::ClaimWhere::kFused) {
      std::sort(fused_cells_.begin(), fused_cells_.end());
      for (const int cell : fused_cells_) judge_cell(cell);
      return;
    }
    for (std::size_t k = 0; k < count; ++k)
      core::for_each_in_ball(grid_, linked_positions[k], radius_, [&](int cell, int) { judge_cell(cell); });
  }
  // The observation step of the newest record fused into `cell` since it was
  // last reset (0: none): the step a claim on it speaks for.
  int observed_step(int cell) const { return observed_step_[cell]; }

  // §5.6: the paper's decay, or the law of motion (belief.ageing); then, with
  // belief.prediction motion, every map carried forward by the targets' motion.
  void age() {
    map_.age(map_ageing_);
    map_.predict(prediction_);
    if (separate_observed_) {
      observed_.age(observed_ageing_);
      observed_.predict(prediction_);
    }
  }
  // Whether the maps move every cell each step (belief.prediction motion).
  bool predicting() const noexcept { return prediction_.active(); }
  // How the map the UAVs observe ages a step, for their copies of it.
  evidence::AgeStep observed_ageing() const noexcept { return separate_observed_ ? observed_ageing_ : map_ageing_; }

  // The map claims are judged on: its digest is the run's.
  const evidence::BeliefMap& map() const { return map_; }
  // The map the UAVs are sent (as deltas and snapshots) and observe.
  const evidence::BeliefMap& observed() const { return separate_observed_ ? observed_ : map_; }
  long long conflicts() const { return conflicts_; }
  // Each UAV's reliability weight of the last step (reliability.discount; all 1 without).
  const std::vector<double>& reliability() const { return reliability_.weights(); }
  long long synced() const { return synced_; }

 private:
  void deliver_propagated(const evidence::EvidenceRecord& record, int now, int uav);
  // Fuses `e`, read at step t_obs, into `cell`: counted and dated (and, under
  // claims.where fused, listed for the step's claims). Returns whether it fused.
  bool fuse_into(int cell, const evidence::Mass& e, int t_obs) noexcept {
    if (!map_.fuse(cell, e, &ledger_)) {
      ++conflicts_;
      return false;
    }
    int& step = observed_step_[cell];
    step = std::max(step, t_obs);
    if (claim_where_ != core::ClaimWhere::kFused || fused_in_[cell] == fusion_round_) return true;
    fused_in_[cell] = fusion_round_;
    fused_cells_.push_back(cell);
    return true;
  }

  core::Grid grid_;
  int radius_;  // of the coverage zone
  evidence::SyncRule sync_;
  evidence::ClaimRule claim_;
  evidence::BeliefMap map_;
  evidence::AgeStep map_ageing_;
  bool separate_observed_;
  evidence::BeliefMap observed_;  // empty unless separate_observed_
  evidence::AgeStep observed_ageing_;
  evidence::Prediction prediction_;
  evidence::Propagation propagation_;
  std::vector<int> touched_;
  evidence::GainLedger ledger_;
  bool discounting_;
  evidence::ReliabilityEstimator reliability_;
  std::vector<std::uint64_t> judged_in_;  // per cell: the judging round that last saw it
  std::uint64_t judging_round_ = 0;
  core::ClaimWhere claim_where_;
  std::vector<int> observed_step_;        // per cell: see observed_step()
  std::vector<std::uint64_t> fused_in_;   // claims.where fused: per cell, the step (round) it was last fused in
  std::vector<int> fused_cells_;          // claims.where fused: the cells fused this step
  std::uint64_t fusion_round_ = 0;
  long long conflicts_ = 0;
  long long synced_ = 0;
};

}  // namespace swarm::gs
