#include "ground_station/ground_station.hpp"

namespace swarm::gs {

GroundStation::GroundStation(const core::Scenario& scenario)
    : grid_(scenario.grid_size),
      radius_(scenario.sensor.radius),
      sync_{scenario.aoi_rate, scenario.features.aoi_weighting},
      claim_(claim_rule(scenario)),
      decay_(scenario.belief_decay),
      map_(grid_.cells(), belief_model(scenario)),
      separate_observed_(scenario.observed_belief == core::ObservedBelief::kBayes),
      observed_(separate_observed_ ? grid_.cells() : 0, observed_model(scenario)),
      judged_in_(grid_.cells(), 0) {}

void GroundStation::reset() {
  map_.reset();
  observed_.reset();
  ledger_.clear();
  conflicts_ = 0;
  synced_ = 0;
}

}  // namespace swarm::gs
