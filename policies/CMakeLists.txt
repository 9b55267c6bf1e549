# The policy interface, the baseline policies and episode rollouts.
add_library(swarm_policies STATIC
  greedy_policy.cpp
  policy.cpp
  rollout.cpp)
target_include_directories(swarm_policies PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_policies PUBLIC swarm_sim swarm_agents swarm_core PRIVATE swarm_warnings)
