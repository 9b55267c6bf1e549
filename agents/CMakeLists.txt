# On-board state of a UAV: evidence buffer, observation.
add_library(swarm_agents STATIC
  agent.cpp
  agent_protocol.cpp
  compact_input.cpp
  evidence_buffer.cpp
  observation.cpp)
target_include_directories(swarm_agents PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_agents PUBLIC swarm_evidence swarm_protocol swarm_core PRIVATE swarm_warnings)

# The agent process (hosts one UAV or a range of them).
add_executable(swarm-agent agent_main.cpp)
target_link_libraries(swarm-agent PRIVATE swarm_agents swarm_policies swarm_idl swarm_warnings)
