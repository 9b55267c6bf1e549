# The ground station's fusion logic: DS algebra, the belief map, claims, decay.
add_library(swarm_ground_station STATIC
  belief_map.cpp
  ground_station.cpp
  entropy.cpp
  journal.cpp
  station_protocol.cpp)
target_include_directories(swarm_ground_station PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_ground_station PUBLIC swarm_core Eigen3::Eigen PRIVATE swarm_warnings)
# The 4-lane vector helpers are always inlined, so the ABI note GCC gives for
# 32-byte vectors passed without AVX does not apply.
set_source_files_properties(entropy.cpp PROPERTIES COMPILE_OPTIONS -Wno-psabi)

# The ground-station process.
add_executable(swarm-gs gs_main.cpp)
target_link_libraries(swarm-gs PRIVATE swarm_ground_station swarm_idl swarm_warnings)
