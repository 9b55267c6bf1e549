# Pictures of a step (cairo), for swarm episode --render and the Python module's render().
add_library(swarm_render STATIC render.cpp)
target_include_directories(swarm_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_render PUBLIC swarm_sim PRIVATE swarm_warnings PkgConfig::CAIRO)

# The `swarm` command-line tool.
add_library(swarm_cli STATIC
  args.cpp
  episode_gatherer.cpp
  bench_command.cpp
  compare.cpp
  compare_command.cpp
  episode_command.cpp
  experiment.cpp
  experiment_command.cpp
  slurm.cpp
  experiment_report.cpp
  pki_command.cpp
  policy_command.cpp
  launcher.cpp
  progress.cpp
  run_command.cpp
  startup_bench.cpp
  summary.cpp
  view_command.cpp)
target_include_directories(swarm_cli PUBLIC ${PROJECT_SOURCE_DIR})
# Where `swarm bench` finds scenarios/default.yaml when called from elsewhere.
set_source_files_properties(launcher.cpp PROPERTIES COMPILE_DEFINITIONS SWARM_SOURCE_SCENARIOS="${PROJECT_SOURCE_DIR}/scenarios")
target_link_libraries(swarm_cli PUBLIC swarm_policies swarm_render swarm_idl swarm_view_server PRIVATE swarm_warnings yaml-cpp)
# Where `swarm experiment report` finds scripts/plot_experiment.py from any directory.
set_source_files_properties(experiment_report.cpp PROPERTIES COMPILE_DEFINITIONS SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(swarm main.cpp)
target_link_libraries(swarm PRIVATE swarm_cli swarm_warnings)
# swarm run starts these from beside itself.
add_dependencies(swarm swarm-sim swarm-gs swarm-agent)

# libtorch's plugin (policies/torch_plugin.hpp): the learners, torch policies
# and the commands that need them, loaded by swarm and swarm-agent on first
# use. Only its entry point is exported, so its copies of the project's code
# never interpose on the executable's.
if(TARGET swarm_learn)
  add_library(swarm_torch MODULE torch_plugin_entry.cpp train_command.cpp export_command.cpp train_bench.cpp)
  target_link_libraries(swarm_torch PRIVATE swarm_learn swarm_cli swarm_warnings)
  set_target_properties(swarm_torch PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin PREFIX lib)
  target_link_options(swarm_torch PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/torch_plugin.map
                      -Wl,--no-undefined)
  set_property(TARGET swarm_torch APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/torch_plugin.map)
  add_dependencies(swarm swarm_torch)
  add_dependencies(swarm-agent swarm_torch)
endif()
