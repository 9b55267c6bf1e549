# Configuration and shared primitives: no DDS, no torch.
add_library(swarm_core STATIC
  digest.cpp
  json.cpp
  field.cpp
  scenario.cpp
  stats.cpp)
target_include_directories(swarm_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_core PRIVATE swarm_warnings yaml-cpp)
