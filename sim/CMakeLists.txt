# Ground truth, sensing, the link rule and the in-process environment.
add_library(swarm_sim STATIC
  channel.cpp
  env.cpp
  simulator.cpp
  sim_protocol.cpp
  sensor.cpp
  target_motion.cpp
  view_tracker.cpp
  world.cpp)
target_include_directories(swarm_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_sim PUBLIC swarm_agents swarm_ground_station swarm_view swarm_core PRIVATE swarm_warnings)

# The simulator process: the logic above adapted to topics.
add_executable(swarm-sim sim_main.cpp)
target_link_libraries(swarm-sim PRIVATE swarm_sim swarm_idl swarm_warnings)
