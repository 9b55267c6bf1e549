#include "ground_station/ground_station.hpp"

#include <algorithm>

namespace swarm::gs {

GroundStation::GroundStation(const core::Scenario& scenario)
    : grid_(scenario.grid_size),
      radius_(scenario.sensor.radius),
      sync_(evidence::SyncRule::of(scenario)),
      claim_(claim_rule(scenario)),
      map_(grid_.cells(), evidence::claims_model(scenario)),
      map_ageing_(evidence::map_ageing(scenario, map_.model())),
      separate_observed_(scenario.observed_belief == core::ObservedBelief::kBayes),
      observed_(separate_observed_ ? grid_.cells() : 0, evidence::observed_model(scenario)),
      observed_ageing_(evidence::map_ageing(scenario, observed_.model())),
      prediction_(evidence::Prediction::of(scenario)),
      propagation_(evidence::Propagation::of(scenario)),
      discounting_(scenario.reliability.discount),
      reliability_(scenario.uav_count, scenario.reliability),
      judged_in_(grid_.cells(), 0),
      claim_where_(scenario.claims.where),
      observed_step_(grid_.cells(), 0),
      fused_in_(scenario.claims.where == core::ClaimWhere::kFused ? grid_.cells() : 0, 0) {
  touched_.reserve(256);  // a record touches one cell, a propagated hit a few hundred: no allocation in a step
}

// aoi.rule propagate (docs/model.md §4): a hit of age a is fused into every cell
// c + d its target could have reached, discounted by P_a(d), in ascending
// offset order (row by row); a miss into its cell, discounted by P_a(0).
// Offsets beyond the grid are dropped. Reliability discounting, MARL-DSC's
// Bayesian map and the counts see the record once, as for any record.
void GroundStation::deliver_propagated(const evidence::EvidenceRecord& record, int now, int uav) {
  ++synced_;
  touched_.clear();  // as deliver() does: the cells of this delivery alone
  double reliability = 1.0;
  if (discounting_) {
    reliability_.observe(uav, map_.at(record.cell), record.evidence);
    reliability = reliability_.weight(uav);
  }
  const auto weighted = [&](double p) {
    const evidence::Mass e = evidence::discount(record.evidence, p);
    return reliability < 1.0 ? evidence::discount(e, reliability) : e;
  };
  const evidence::Stencil& stencil = propagation_.after(now - record.t_obs);
  if (record.evidence.t > 0.0) {
    const core::Cell at = grid_.cell(record.cell);
    for (int dy = -stencil.radius; dy <= stencil.radius; ++dy)
      for (int dx = -stencil.radius; dx <= stencil.radius; ++dx) {
        const double p = stencil.at(dx, dy);
        const core::Cell to{at.x + dx, at.y + dy};
        if (p > 0.0 && grid_.contains(to) && fuse_into(grid_.flat(to), weighted(p), record.t_obs))
          touched_.push_back(grid_.flat(to));
      }
  } else if (fuse_into(record.cell, weighted(stencil.at(0, 0)), record.t_obs)) {
    touched_.push_back(record.cell);
  }
  if (separate_observed_) observed_.fuse(record.cell, record.evidence);
}

void GroundStation::reset() {
  map_.reset();
  observed_.reset();
  ledger_.clear();
  fused_cells_.clear();
  std::fill(observed_step_.begin(), observed_step_.end(), 0);
  reliability_.reset();
  conflicts_ = 0;
  synced_ = 0;
}

}  // namespace swarm::gs
