# The `swarm` command-line tool.
add_library(swarm_cli STATIC
  args.cpp
  bench_command.cpp
  compare.cpp
  compare_command.cpp
  episode_command.cpp
  policy_command.cpp
  launcher.cpp
  progress.cpp
  render.cpp
  run_command.cpp
  summary.cpp)
if(TARGET swarm_learn)
  target_sources(swarm_cli PRIVATE train_command.cpp export_command.cpp)
endif()
target_include_directories(swarm_cli PUBLIC ${PROJECT_SOURCE_DIR})
# Where `swarm bench` finds scenarios/default.yaml when called from elsewhere.
set_source_files_properties(launcher.cpp PROPERTIES COMPILE_DEFINITIONS SWARM_SOURCE_SCENARIOS="${PROJECT_SOURCE_DIR}/scenarios")
target_link_libraries(swarm_cli PUBLIC swarm_policies swarm_idl PRIVATE swarm_warnings PkgConfig::CAIRO)

add_executable(swarm main.cpp)
target_link_libraries(swarm PRIVATE swarm_cli swarm_warnings)
# swarm run starts these from beside itself.
add_dependencies(swarm swarm-sim swarm-gs swarm-agent)
