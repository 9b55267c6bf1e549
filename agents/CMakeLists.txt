# On-board state of a UAV: evidence buffer, observation.
add_library(swarm_agents STATIC
  agent.cpp
  evidence_buffer.cpp
  observation.cpp)
target_include_directories(swarm_agents PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_agents PUBLIC swarm_ground_station PRIVATE swarm_warnings)
