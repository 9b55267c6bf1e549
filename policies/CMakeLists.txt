# The baselines (least-visited, coverage-greedy, lawnmower; random is header-only), and
# imitation's teacher (coverage-greedy).
add_library(swarm_baselines STATIC baseline_moves.cpp coverage_greedy_policy.cpp lawnmower_policy.cpp
            least_visited_policy.cpp)
target_include_directories(swarm_baselines PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_baselines PUBLIC swarm_agents swarm_core PRIVATE swarm_warnings)

# The policy interface, episode rollouts and the loader of the libtorch
# plugin (torch_plugin.hpp): nothing here links libtorch.
add_library(swarm_policies STATIC
  metrics_csv.cpp
  policy.cpp
  rollout.cpp
  torch_plugin.cpp)
target_include_directories(swarm_policies PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_policies PUBLIC swarm_baselines swarm_sim swarm_agents swarm_core ${CMAKE_DL_LIBS}
                      PRIVATE swarm_warnings)

# Learned policies, when libtorch is installed (scripts/setup.sh installs it):
# the networks, PPO/MAPPO/QMIX training, checkpoints and TorchScript modules.
# libtorch headers cost ~15 s per translation unit and stay inside these
# sources; train.hpp and torch_policy.hpp, the public faces, include none.
# Executables reach this library through the plugin libswarm_torch.so
# (cli/CMakeLists.txt); only tests link it directly.
if(Torch_FOUND)
  add_library(swarm_learn STATIC
    checkpoint.cpp
    network_input.cpp
    networks.cpp
    ppo.cpp
    qmix.cpp
    torch_archive.cpp
    torch_policy.cpp
    trainer.cpp
    vector_env.cpp)
  target_include_directories(swarm_learn PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(swarm_learn PUBLIC swarm_baselines swarm_sim swarm_agents ${TORCH_LIBRARIES}
                        PRIVATE swarm_policies swarm_warnings)
  message(STATUS "Learned policies: on (libtorch ${Torch_VERSION})")
else()
  message(STATUS "Learned policies: off (libtorch not found)")
endif()
