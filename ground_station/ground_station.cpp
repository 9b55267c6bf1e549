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
      discounting_(scenario.reliability.discount),
      reliability_(scenario.uav_count, scenario.reliability),
      judged_in_(grid_.cells(), 0),
      claim_where_(scenario.claims.where),
      observed_step_(grid_.cells(), 0),
      fused_in_(scenario.claims.where == core::ClaimWhere::kFused ? grid_.cells() : 0, 0) {}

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
