# The policy interface, the baseline policies and episode rollouts.
add_library(swarm_policies STATIC
  greedy_policy.cpp
  policy.cpp
  rollout.cpp)
target_include_directories(swarm_policies PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_policies PUBLIC swarm_sim swarm_agents swarm_core PRIVATE swarm_warnings)

# TorchScript policies, when libtorch is installed (scripts/setup.sh installs
# it). Its headers are slow and noisy: only torch_policy.cpp includes them.
find_package(Torch QUIET)
if(Torch_FOUND)
  add_library(swarm_torch_policy STATIC torch_policy.cpp)
  target_include_directories(swarm_torch_policy PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(swarm_torch_policy PUBLIC swarm_agents PRIVATE ${TORCH_LIBRARIES} swarm_warnings)
  target_link_libraries(swarm_policies PUBLIC swarm_torch_policy)
  target_compile_definitions(swarm_policies PRIVATE SWARM_WITH_TORCH)
  message(STATUS "TorchScript policies: on (libtorch ${Torch_VERSION})")
else()
  message(STATUS "TorchScript policies: off (libtorch not found)")
endif()
