# The evidence algebra every process uses (docs/model.md §2–3): masses,
# Dempster's rule, discounting and ageing, the belief map, the Deng entropy.
add_library(swarm_evidence STATIC
  belief_map.cpp
  entropy.cpp
  prediction.cpp
  propagation.cpp
  reliability.cpp)
target_include_directories(swarm_evidence PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_evidence PUBLIC swarm_core Eigen3::Eigen PRIVATE swarm_warnings)
# The 4-lane vector helpers are always inlined, so the ABI note GCC gives for
# 32-byte vectors passed without AVX does not apply.
set_source_files_properties(entropy.cpp prediction.cpp PROPERTIES COMPILE_OPTIONS -Wno-psabi)
