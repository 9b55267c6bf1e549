# The ground station's logic: fusing records into the global map, claims,
# its journal, its per-tick protocol (the algebra is evidence/'s).
add_library(swarm_ground_station STATIC
  ground_station.cpp
  journal.cpp
  station_protocol.cpp)
target_include_directories(swarm_ground_station PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_ground_station PUBLIC swarm_evidence swarm_protocol swarm_core PRIVATE swarm_warnings)

# The ground-station process.
add_executable(swarm-gs gs_main.cpp)
target_link_libraries(swarm-gs PRIVATE swarm_ground_station swarm_idl swarm_warnings)
