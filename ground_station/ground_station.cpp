#include "ground_station/ground_station.hpp"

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
      discounting_(scenario.reliability.discount),
      reliability_(scenario.uav_count, scenario.reliability),
      judged_in_(grid_.cells(), 0) {}

void GroundStation::reset() {
  map_.reset();
  observed_.reset();
  ledger_.clear();
  reliability_.reset();
  conflicts_ = 0;
  synced_ = 0;
}

}  // namespace swarm::gs
