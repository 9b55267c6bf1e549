#pragma once
// Small hand-built settings whose outcomes can be worked out by hand.
#include "sim/env.hpp"

namespace swarm::test {

// A 12×12 grid, one UAV, a sensor that sees only its own cell and never
// raises a false alarm with p_false = 0: every empty cell yields the miss
// evidence (0, 0.9, 0.1). One zone of radius 1 around (5, 5); the only target
// sits far away at (11, 11).
inline core::Scenario corridor_scenario() {
  core::Scenario s;
  s.source = "corridor";
  s.grid_size = 12;
  s.uav_count = 1;
  s.target_count = 1;
  s.mission = 1;
  s.zone_count = 1;
  s.zone_radius = 1;
  s.sensor.radius = 0;
  s.sensor.p_hit = 0.9;
  s.sensor.p_false = 0.0;
  return s;
}

inline sim::World corridor_world(const core::Scenario& s) {
  return sim::make_world(s, {{5, 5}}, {{11, 11}}, {{3, 5}});
}

constexpr int kEast = 4, kStay = 0;

}  // namespace swarm::test
