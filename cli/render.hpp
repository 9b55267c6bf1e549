#pragma once
// Pictures of one step, after the paper's Figure 2: the scene (blocked zones,
// active and verified targets, UAVs with their coverage), the target mass m_T
// and the undetermined mass m_U of the ground station's map.
#include <string>

#include "sim/env.hpp"

namespace swarm::cli {

// Writes a PNG; throws std::runtime_error when it cannot be written.
void render_step(const sim::Env& env, const std::string& path);

}  // namespace swarm::cli
