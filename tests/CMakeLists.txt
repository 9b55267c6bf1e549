find_package(Catch2 2 REQUIRED)
include(Catch)

# One binary, one file per component; every TEST_CASE becomes its own ctest
# entry so that ctest --parallel spreads them over the cores.
add_executable(swarm_tests
  test_main.cpp
  test_rng.cpp
  test_mass.cpp
  test_belief_map.cpp
  test_dds.cpp
  test_sensor.cpp
  test_scenario.cpp
  test_world.cpp
  test_fields.cpp
  test_target_motion.cpp
  test_claims.cpp
  test_prediction.cpp
  test_ageing.cpp
  test_channel.cpp
  test_env.cpp
  test_faults.cpp
  test_ablation.cpp
  test_allocation.cpp
  test_policies.cpp
  test_summary.cpp
  test_compact_input.cpp
  test_compare.cpp
  test_bayes.cpp
  test_experiment.cpp
  test_view.cpp
  test_episode_gatherer.cpp
  test_metrics_csv.cpp
  test_journal.cpp
  test_protocol.cpp)
target_link_libraries(swarm_tests PRIVATE swarm_cli swarm_policies swarm_idl Catch2::Catch2 swarm_warnings)
target_compile_definitions(swarm_tests PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET swarm_learn)
  target_sources(swarm_tests PRIVATE test_learning.cpp test_qmix.cpp test_policy_file.cpp)
  target_link_libraries(swarm_tests PRIVATE swarm_learn)
  add_dependencies(swarm_tests swarm_torch)
endif()
catch_discover_tests(swarm_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The command line as a user meets it.
set(SWARM $<TARGET_FILE:swarm>)
add_test(NAME cli.help COMMAND ${SWARM} --help)
set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "episode.*bench.*keys")
foreach(cmd episode compare bench keys pki)
  add_test(NAME cli.${cmd}_help COMMAND ${SWARM} ${cmd} --help)
  set_tests_properties(cli.${cmd}_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: swarm ${cmd}")
endforeach()
# Help texts and docs send no reader outside the repository (docs/model.md is
# the model's description in the clone).
foreach(cmd episode compare bench keys run policy view pki)
  add_test(NAME cli.${cmd}_help_self_contained COMMAND ${SWARM} ${cmd} --help)
  set_tests_properties(cli.${cmd}_help_self_contained PROPERTIES FAIL_REGULAR_EXPRESSION "MODEL\\.md|\\.\\./")
endforeach()
set_tests_properties(cli.help PROPERTIES FAIL_REGULAR_EXPRESSION "MODEL\\.md|\\.\\./")
# The layers below the processes include nothing of a process's folder, so
# the topic types and the evidence algebra build without any process's code.
add_test(NAME layering.idl
  COMMAND sh -c "! grep -rnE '#include \"(ground_station|agents|sim|policies|cli)/' idl evidence protocol core view"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME docs.self_contained
  COMMAND sh -c "! grep -rnE '\\.\\./(shared|seed)' README.md BENCHMARKS.md docs scenarios policies/trained/README.md"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME cli.bad_scenario_key
  COMMAND ${SWARM} episode scenarios/default.yaml --set sensor.p_hti=0.5
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.bad_scenario_key PROPERTIES WILL_FAIL FALSE
  PASS_REGULAR_EXPRESSION "unknown key 'sensor.p_hti'; did you mean 'sensor.p_hit'")
add_test(NAME cli.episode_runs
  COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_out
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_episode.cmake)
# bench finds the project's default scenario from any directory.
add_test(NAME cli.bench_from_elsewhere COMMAND ${SWARM} bench --seconds 0.1 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli.bench_from_elsewhere PROPERTIES PASS_REGULAR_EXPRESSION "scenario [^ ]*scenarios/default.yaml")
# A directory as the scenario is refused, naming it.
add_test(NAME cli.directory_scenario COMMAND ${SWARM} episode ${PROJECT_SOURCE_DIR}/scenarios)
set_tests_properties(cli.directory_scenario PROPERTIES PASS_REGULAR_EXPRESSION "scenarios' is a directory, not a scenario file")
# --json - writes only JSON lines to stdout, each with its context.
add_test(NAME cli.json_lines
  COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSOURCE=${PROJECT_SOURCE_DIR} -DDOMAIN=79
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_json.cmake)
set_tests_properties(cli.json_lines PROPERTIES LABELS "dds;integration")
# --help names every policy spec, and train every learner.
foreach(cmd run policy episode)
  add_test(NAME cli.${cmd}_help_policies COMMAND ${SWARM} ${cmd} --help)
  set_tests_properties(cli.${cmd}_help_policies PROPERTIES PASS_REGULAR_EXPRESSION "torch:PATH.*torch-argmax:PATH")
endforeach()
# A missing network namespace is refused before any process starts.
add_test(NAME cli.missing_netns COMMAND ${SWARM} run ${PROJECT_SOURCE_DIR}/scenarios/default.yaml
         --agent-netns swarm-no-such-ns --domain 80)
set_tests_properties(cli.missing_netns PROPERTIES PASS_REGULAR_EXPRESSION
  "--agent-netns: no network namespace 'swarm-no-such-ns'" TIMEOUT 10)
add_test(NAME cli.compare
  COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_compare
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_compare.cmake)

# Lockstep equivalence over DDS (each test on its own domain id, so that
# ctest --parallel never lets two runs meet).
set(domain 40)
foreach(scenario default urban)
  foreach(policy greedy random)
    foreach(downlink gated ideal)
      math(EXPR domain "${domain} + 1")
      math(EXPR seed "${domain} * 7")
      set(name dds.equivalence.${scenario}.${policy}.${downlink})
      add_test(NAME ${name}
        COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/${scenario}.yaml
                -DPOLICY=${policy} -DSEED=${seed} -DEPISODES=3 -DDOMAIN=${domain} -DSETS=comms.downlink=${downlink}
                -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_equivalence.cmake)
      set_tests_properties(${name} PROPERTIES LABELS "dds;integration")
    endforeach()
  endforeach()
endforeach()
# The paper's greedy keeps its visit counts in the agent process: the same
# choices there as in process, through the urban scenario's blockages too.
set(domain 49)
foreach(scenario default urban)
  math(EXPR domain "${domain} + 1")
  set(name dds.equivalence.${scenario}.least_visited.gated)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/${scenario}.yaml
            -DPOLICY=least-visited -DSEED=11 -DEPISODES=3 -DDOMAIN=${domain}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_equivalence.cmake)
  set_tests_properties(${name} PROPERTIES LABELS "dds;integration")
endforeach()
# Moving targets (targets.motion): the simulator process moves them from the
# same target stream as the in-process environment, one test per model.
set(domain 109)
foreach(motion random_walk drift evasive)
  math(EXPR domain "${domain} + 1")
  set(name dds.equivalence.motion.${motion})
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/urban_moving.yaml
            -DPOLICY=least-visited -DSEED=3 -DEPISODES=2 -DDOMAIN=${domain} -DSETS=targets.motion=${motion}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_equivalence.cmake)
  set_tests_properties(${name} PROPERTIES LABELS "dds;integration")
endforeach()
# The law of motion (belief.ageing and aoi.rule motion, docs/model.md §3): the
# ground station ages its map's weights, each agent its copies, alike; and
# MARL-DSC's Bayesian map its p toward the prior.
set(domain 112)
foreach(variant "ds|belief.ageing=motion,aoi.rule=motion"
                "bayes|belief.observed=bayes,belief.ageing=motion,aoi.rule=motion")
  math(EXPR domain "${domain} + 1")
  string(REPLACE "|" ";" parts "${variant}")
  list(GET parts 0 map)
  list(GET parts 1 sets)
  set(name dds.equivalence.ageing.${map})
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/urban_moving.yaml
            -DPOLICY=least-visited -DSEED=3 -DEPISODES=2 -DDOMAIN=${domain} -DSETS=${sets}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_equivalence.cmake)
  set_tests_properties(${name} PROPERTIES LABELS "dds;integration")
endforeach()
# Claims as deployed (claims.judge, claims.where; docs/model.md §3, §5.5): the
# ground station sends each claim with the observation step it speaks for,
# the simulator judges it against the targets' positions then; one test per
# combination the paper's default does not cover (dds.equivalence.* above),
# in a moving world with late uplinks, and the shipped field scenario.
set(domain 115)
foreach(variant "observed_covered|claims.judge=observed,link.latency.steps=2"
                "now_fused|claims.where=fused,link.latency.steps=2"
                "observed_fused|claims.judge=observed,claims.where=fused,link.latency.steps=2,targets.max_false_claims=60")
  math(EXPR domain "${domain} + 1")
  string(REPLACE "|" ";" parts "${variant}")
  list(GET parts 0 rule)
  list(GET parts 1 sets)
  set(name dds.equivalence.claims.${rule})
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/urban_moving.yaml
            -DPOLICY=coverage-greedy -DSEED=5 -DEPISODES=2 -DDOMAIN=${domain} -DSETS=${sets}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_equivalence.cmake)
  set_tests_properties(${name} PROPERTIES LABELS "dds;integration")
endforeach()
add_test(NAME dds.equivalence.field
  COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/field.yaml
          -DPOLICY=least-visited -DSEED=8 -DEPISODES=2 -DDOMAIN=119
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dds.equivalence.field -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_equivalence.cmake)
set_tests_properties(dds.equivalence.field PROPERTIES LABELS "dds;integration")
# Fields from files (zones.terrain): swarm-sim reads the heightmap, the other
# processes take its cells inline from the published scenario.
set(domain 144)
foreach(scenario city valley)
  math(EXPR domain "${domain} + 1")
  set(name dds.equivalence.terrain.${scenario})
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/${scenario}.yaml
            -DPOLICY=greedy -DSEED=41 -DEPISODES=2 -DDOMAIN=${domain}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_equivalence.cmake)
  set_tests_properties(${name} PROPERTIES LABELS "dds;integration")
endforeach()
# The shipped fields are what the script makes.
add_test(NAME fields.shipped_are_made COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/make_fields.py --check)
# A belief that moves with the targets (belief.prediction motion, docs/model.md
# §3): the ground station carries its maps forward after every step, each
# agent its replica and its own copy alike, so the UAVs' decisions (coverage
# greedy reads the map) and the map stay those of the in-process run: the walk,
# a current of known direction, and MARL-DSC's Bayesian map.
set(domain 120)
foreach(variant "walk|coverage-greedy|belief.prediction=motion"
                "drift|coverage-greedy|belief.prediction=motion,targets.motion=drift,targets.drift.direction=30"
                "bayes|least-visited|belief.prediction=motion,belief.observed=bayes,features=no_aoi"
                "propagate|coverage-greedy|aoi.rule=propagate,link.latency.steps=2,link.latency.jitter=2"
                "propagate_drift|coverage-greedy|aoi.rule=propagate,belief.prediction=motion,targets.motion=drift")
  math(EXPR domain "${domain} + 1")
  string(REPLACE "|" ";" parts "${variant}")
  list(GET parts 0 kernel)
  list(GET parts 1 policy)
  list(GET parts 2 sets)
  set(name dds.equivalence.prediction.${kernel})
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/urban_moving.yaml
            -DPOLICY=${policy} -DSEED=3 -DEPISODES=2 -DDOMAIN=${domain} -DSETS=${sets}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_equivalence.cmake)
  set_tests_properties(${name} PROPERTIES LABELS "dds;integration")
endforeach()
# The moving-world policy over DDS under the law: its UAVs observe aged copies
# of the map and act on them as in process.
add_test(NAME dds.equivalence.motion.torch
  COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/urban_moving.yaml
          -DPOLICY=torch:${PROJECT_SOURCE_DIR}/policies/trained/aoi_ds_mappo_moving.pt -DSEED=3 -DEPISODES=2 -DDOMAIN=115
          -DSETS=belief.ageing=motion,aoi.rule=motion
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dds.equivalence.motion.torch -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_equivalence.cmake)
set_tests_properties(dds.equivalence.motion.torch PROPERTIES LABELS "dds;integration;torch")
# The channel (link.*, docs/model.md §4): the simulator draws each link's
# state and each uplink's arrival from the link's own stream, holds delayed
# uplinks until their step, and the agents send within the uplink budget: one
# test per feature, and all of them at once under the learned policy.
set(domain 219)
foreach(variant "range|link.range.model=threshold,link.range.radius=25,link.station.x=5,link.station.y=5"
                "rayleigh|link.range.model=rayleigh,link.range.radius=30,link.range.exponent=3"
                "burst|link.burst.enter=0.05,link.burst.leave=0.25,link.burst.loss_good=0.02,link.burst.loss_bad=0.9"
                "latency|link.latency.steps=2,link.latency.jitter=4"
                "budget|link.uplink_budget=25,comms.buffer_limit=400,comms.buffer_drop=newest")
  math(EXPR domain "${domain} + 1")
  string(REPLACE "|" ";" parts "${variant}")
  list(GET parts 0 feature)
  list(GET parts 1 sets)
  set(name dds.equivalence.channel.${feature})
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/urban.yaml
            -DPOLICY=least-visited -DSEED=13 -DEPISODES=2 -DDOMAIN=${domain} -DSETS=${sets}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_equivalence.cmake)
  set_tests_properties(${name} PROPERTIES LABELS "dds;integration")
endforeach()
add_test(NAME dds.equivalence.channel.all.torch
  COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/urban_moving.yaml
          -DPOLICY=torch:${PROJECT_SOURCE_DIR}/policies/trained/aoi_ds_mappo.pt -DSEED=7 -DEPISODES=2 -DDOMAIN=225
          -DSETS=link.range.model=rayleigh,link.range.radius=40,link.burst.enter=0.05,link.burst.leave=0.3,link.latency.steps=1,link.latency.jitter=2,link.uplink_budget=60,comms.buffer_limit=300
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dds.equivalence.channel.all.torch -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_equivalence.cmake)
set_tests_properties(dds.equivalence.channel.all.torch PROPERTIES LABELS "dds;integration;torch")
# Faulty sensors and reliability discounting: the simulator draws the faulty
# readings, the ground station estimates and discounts alike over DDS.
add_test(NAME dds.equivalence.faults.discount
  COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/default.yaml
          -DPOLICY=coverage-greedy -DSEED=17 -DEPISODES=2 -DDOMAIN=228
          "-DSETS=sensor.faults=1:stuck@40|2:false_alarm=0.4,reliability.discount=true"
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dds.equivalence.faults.discount -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_equivalence.cmake)
add_test(NAME dds.equivalence.faults.dead.torch
  COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/urban.yaml
          -DPOLICY=torch:${PROJECT_SOURCE_DIR}/policies/trained/aoi_ds_mappo.pt -DSEED=19 -DEPISODES=2 -DDOMAIN=229
          -DSETS=sensor.faults=0:dead@20
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dds.equivalence.faults.dead.torch -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_equivalence.cmake)
set_tests_properties(dds.equivalence.faults.discount PROPERTIES LABELS "dds;integration")
set_tests_properties(dds.equivalence.faults.dead.torch PROPERTIES LABELS "dds;integration;torch")
add_test(NAME dds.equivalence.urban.limited_buffer
  COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/urban.yaml
          -DPOLICY=random -DSEED=5 -DEPISODES=2 -DDOMAIN=60 -DSETS=comms.buffer_limit=10
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dds.limited -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_equivalence.cmake)
add_test(NAME dds.equivalence.large.hosted
  COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/large.yaml
          -DPOLICY=greedy -DSEED=2 -DEPISODES=1 -DDOMAIN=61 -DEXTRA=--uavs-per-agent=4
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dds.large -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_equivalence.cmake)
# MARL-DSC over DDS (belief.observed bayes): the ground station's Bayesian map
# beside its DS map, and the agents' copies of it; and the Bayes-verified
# option (belief.model bayes), whose ground station map is itself Bayesian.
add_test(NAME dds.equivalence.bayes_verified.random
  COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/default.yaml
          -DPOLICY=random -DSEED=4 -DEPISODES=2 -DDOMAIN=52 -DSETS=belief.model=bayes,features=no_aoi
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dds.bayes_verified -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_equivalence.cmake)
set_tests_properties(dds.equivalence.bayes_verified.random PROPERTIES LABELS "dds;integration")
foreach(downlink gated ideal)
  if(downlink STREQUAL gated)
    set(domain 81)
  else()
    set(domain 82)
  endif()
  add_test(NAME dds.equivalence.marl_dsc.random.${downlink}
    COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/marl_dsc.yaml
            -DPOLICY=random -DSEED=9 -DEPISODES=2 -DDOMAIN=${domain} -DSETS=comms.downlink=${downlink}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dds.marl_dsc.${downlink} -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_equivalence.cmake)
  set_tests_properties(dds.equivalence.marl_dsc.random.${downlink} PROPERTIES LABELS "dds;integration")
endforeach()
set_tests_properties(dds.equivalence.urban.limited_buffer dds.equivalence.large.hosted PROPERTIES LABELS "dds;integration")

# Bad messages from a foreign participant are rejected, counted, and never
# reach the map.
add_executable(swarm_bad_messages_test bad_messages_test.cpp)
target_link_libraries(swarm_bad_messages_test PRIVATE swarm_policies swarm_idl swarm_warnings)
add_test(NAME dds.bad_messages
  COMMAND swarm_bad_messages_test ${SWARM} ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 62 ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(dds.bad_messages PROPERTIES LABELS "dds;integration")

# An agent killed mid-run: detected, hovers, rejoins; exactly-once holds.
add_executable(swarm_agent_fault_test agent_fault_test.cpp)
target_link_libraries(swarm_agent_fault_test PRIVATE swarm_idl swarm_warnings)
add_test(NAME dds.agent_fault
  COMMAND swarm_agent_fault_test ${SWARM} ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 65 ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(dds.agent_fault PROPERTIES LABELS "dds;integration")

# A reader that never takes, on every topic and partition, cannot slow the run.
add_executable(swarm_stalled_reader_test stalled_reader_test.cpp)
target_link_libraries(swarm_stalled_reader_test PRIVATE swarm_idl swarm_warnings)
add_test(NAME dds.stalled_reader
  COMMAND swarm_stalled_reader_test ${SWARM} ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 86 ${CMAKE_CURRENT_BINARY_DIR} full)
add_test(NAME dds.stalled_reader.unbounded
  COMMAND swarm_stalled_reader_test ${SWARM} ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 87 ${CMAKE_CURRENT_BINARY_DIR}
          unbounded)
set_tests_properties(dds.stalled_reader dds.stalled_reader.unbounded PROPERTIES LABELS "dds;integration" TIMEOUT 400)

# Ground station and simulator in one network namespace, agents in two others.
add_test(NAME dds.multihost
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/multihost_test.sh ${SWARM} ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 66)
set_tests_properties(dds.multihost PROPERTIES LABELS "dds;integration;netns")

# Real-time mode: on time it is the lockstep trajectory; slow agents miss deadlines.
add_test(NAME dds.realtime.on_time
  COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/default.yaml -DDOMAIN=67
          -DDELAY=0 -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_realtime.cmake)
add_test(NAME dds.realtime.slow_agents
  COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/default.yaml -DDOMAIN=68
          -DDELAY=15 -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_realtime.cmake)
add_test(NAME dds.realtime.channel
  COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/default.yaml -DDOMAIN=226
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/realtime_channel -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_realtime_channel.cmake)
set_tests_properties(dds.realtime.on_time dds.realtime.slow_agents dds.realtime.channel PROPERTIES LABELS "dds;integration")
set(wire_index 0)
# Loss on the wire (issue 40): 5% of every datagram dropped on sending, in
# lockstep (the in-process run, metric for metric) and in real time, with and
# without a bounded on-board buffer; nothing acknowledged may be lost.
foreach(variant "lockstep|lockstep|default.yaml|3|31000|"
                "lockstep.limited_buffer|lockstep|urban.yaml|2|5|comms.buffer_limit=10"
                "realtime|realtime|default.yaml|2|31000|dds.tick_hz=20,horizon=80"
                "realtime.limited_buffer|realtime|urban.yaml|2|5|comms.buffer_limit=10,dds.tick_hz=20,horizon=80"
                # Cyclone's lazy timing at 50 Hz: uplinks overwritten in their
                # writer's history, resent, refused out of sequence until the
                # hole is filled (the failure of issue 40 before the fix).
                "realtime.lazy|realtime|default.yaml|2|31000|horizon=80|lazy")
  string(REPLACE "|" ";" parts "${variant}")
  list(GET parts 0 name)
  list(GET parts 1 mode)
  list(GET parts 2 scenario)
  list(GET parts 3 episodes)
  list(GET parts 4 seed)
  list(GET parts 5 sets)
  set(recovery "")
  list(LENGTH parts fields)
  if(fields GREATER 6)
    list(GET parts 6 recovery)
  endif()
  math(EXPR wire_domain "130 + ${wire_index}")
  math(EXPR wire_index "${wire_index} + 1")
  add_test(NAME dds.wire_loss.${name}
    COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/${scenario} -DMODE=${mode}
            -DLOSS=50 -DEPISODES=${episodes} -DSEED=${seed} -DDOMAIN=${wire_domain} -DSETS=${sets} -DRECOVERY=${recovery}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/wire_loss_${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_wire_loss.cmake)
  set_tests_properties(dds.wire_loss.${name} PROPERTIES LABELS "dds;integration")
endforeach()
add_test(NAME dds.ground_station_fault
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gs_fault_test.sh ${SWARM} ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 69
          ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(dds.ground_station_fault PROPERTIES LABELS "dds;integration")
add_test(NAME dds.simulator_fault
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sim_fault_test.sh $<TARGET_FILE_DIR:swarm> ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 78
          ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(dds.simulator_fault PROPERTIES LABELS "dds;integration")
# An agent started by hand from a shell without a Cyclone configuration joins a run.
add_test(NAME dds.hand_started_agent
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hand_agent_test.sh $<TARGET_FILE_DIR:swarm> ${PROJECT_SOURCE_DIR}/scenarios/default.yaml
          85 ${CMAKE_CURRENT_BINARY_DIR}/hand_agent)
set_tests_properties(dds.hand_started_agent PROPERTIES LABELS "dds;integration" TIMEOUT 120)


# swarm view: a recording agrees with its run; the page works in a real browser.
add_test(NAME view.record
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/view_record_test.py ${SWARM}
          ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 83 ${CMAKE_CURRENT_BINARY_DIR}/view_record)
add_test(NAME view.replay_refuses_bad_file COMMAND ${SWARM} view ${PROJECT_SOURCE_DIR}/scenarios/default.yaml --port 0)
set_tests_properties(view.replay_refuses_bad_file PROPERTIES PASS_REGULAR_EXPRESSION
  "default.yaml:1: not a view frame \\(expected one JSON frame a line" TIMEOUT 10)
set(SWARM_PLAYWRIGHT_DIR ${PROJECT_BINARY_DIR}/browser/node_modules/playwright-core CACHE PATH
    "playwright-core for the browser test (scripts/setup.sh installs it)")
add_test(NAME view.browser
  COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/browser/view_test.cjs ${SWARM} ${PROJECT_SOURCE_DIR}/scenarios/default.yaml
          84 ${CMAKE_CURRENT_BINARY_DIR}/view_browser ${SWARM_PLAYWRIGHT_DIR} /usr/bin/chromium)
set_tests_properties(view.record view.browser PROPERTIES LABELS "dds;integration;view")
set_tests_properties(view.browser PROPERTIES TIMEOUT 120)

# With libtorch, the swaps include the shipped checkpoint.
if(TARGET swarm_learn)
  set(HOT_SWAP_CHECKPOINT ${PROJECT_SOURCE_DIR}/policies/trained/aoi_ds_mappo.pt)
endif()
add_test(NAME dds.hot_swap
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hot_swap_test.sh ${SWARM} ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 74
          ${CMAKE_CURRENT_BINARY_DIR} ${HOT_SWAP_CHECKPOINT})
set_tests_properties(dds.hot_swap PROPERTIES LABELS "dds;integration")

# TorchScript policies (when built with libtorch). Debian's python3-torch is
# for /usr/bin/python3, whatever python3 comes first on PATH.
if(TARGET swarm_learn)
  add_test(NAME policies.torchscript
    COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DPYTHON=/usr/bin/python3
            -DMAKER=${CMAKE_CURRENT_SOURCE_DIR}/make_torchscript.py
            -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/default.yaml -DDOMAIN=75
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/torchscript -P ${CMAKE_CURRENT_SOURCE_DIR}/torch_policy.cmake)
  set_tests_properties(policies.torchscript PROPERTIES LABELS "torch;dds;integration")
  # swarm info prints a policy file's self-description and settings.
  add_test(NAME cli.train_help_learners COMMAND ${SWARM} train --help)
  set_tests_properties(cli.train_help_learners PROPERTIES PASS_REGULAR_EXPRESSION "the learner: ppo, mappo, qmix")
  add_test(NAME cli.info COMMAND ${SWARM} info ${PROJECT_SOURCE_DIR}/policies/trained/aoi_ds_mappo.pt)
  set_tests_properties(cli.info PROPERTIES PASS_REGULAR_EXPRESSION
    "mappo policy file, format 2, encoder compact.*env_steps = 9000960.*gamma = 0.9\n.*entropy_coef = 0.03\n.*hidden = 128\n.*entropy_anneal_steps = 7000000")
  add_test(NAME cli.info_not_a_policy COMMAND ${SWARM} info ${PROJECT_SOURCE_DIR}/scenarios/default.yaml)
  set_tests_properties(cli.info_not_a_policy PROPERTIES PASS_REGULAR_EXPRESSION
    "default.yaml' is neither a swarm checkpoint nor a TorchScript module")
  # An experiment manifest end to end: trainings, comparisons, sweep, report.
  add_test(NAME experiment.tiny
    COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/experiment_tiny
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_experiment.cmake)
  # The freshness study's shape in seconds, with the analysis closing its report;
  # the analysis's statistics on hand-worked data.
  add_test(NAME experiment.freshness_tiny
    COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/freshness_tiny
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_freshness.cmake)
  add_test(NAME experiment.channel_tiny
    COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/channel_tiny
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_channel.cmake)
  add_test(NAME analysis.freshness_report COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_freshness_report.py)
  # The deployed-rules study's shape (issue 38, item 5) with its analysis and
  # the corrections for many comparisons it applies.
  add_test(NAME experiment.deployed_tiny
    COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/deployed_tiny
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_deployed.cmake)
  add_test(NAME analysis.seed_report COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_seed_report.py)
  add_test(NAME analysis.multiple_comparisons
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_multiple_comparisons.py)
  # Stopped by a signal to it alone, a run stops its training too (checkpoint
  # saved, nothing orphaned), and the same command resumes it.
  add_test(NAME experiment.interrupt
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/experiment_interrupt_test.sh ${SWARM} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
  # The tiny manifest through a single-node Slurm cluster the test starts and
  # stops (munged, slurmctld, slurmd), and through --jobs 2: the same results
  # byte for byte. Skipped, saying why, where Slurm cannot start (not root, not installed).
  add_test(NAME experiment.slurm
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh ${SWARM} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(experiment.slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS "experiment;slurm")
  # Every shipped manifest loads: its scenarios, overrides, options and policies
  # are checked before anything runs, so a broken one fails here, not hours into
  # a run (a configure-time list: a new manifest needs a cmake rerun).
  file(GLOB shipped_manifests ${PROJECT_SOURCE_DIR}/experiments/*.yaml)
  foreach(manifest IN LISTS shipped_manifests)
    get_filename_component(manifest_name ${manifest} NAME_WE)
    add_test(NAME experiment.manifest.${manifest_name}
      COMMAND ${SWARM} experiment plan experiments/${manifest_name}.yaml WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(experiment.manifest.${manifest_name} PROPERTIES PASS_REGULAR_EXPRESSION "jobs; every line resumes")
  endforeach()
  # An agent killed while the run starts is started again; the run completes.
  add_test(NAME dds.agent_killed_starting
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/startup_kill_test.sh ${SWARM} ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 88
            ${CMAKE_CURRENT_BINARY_DIR}/startup_kill torch:${PROJECT_SOURCE_DIR}/policies/trained/aoi_ds_mappo.pt)
  set_tests_properties(dds.agent_killed_starting PROPERTIES LABELS "dds;integration;torch" TIMEOUT 120)
  add_test(NAME dds.wire_loss.agent_killed_starting
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/startup_kill_test.sh ${SWARM} ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 138
            ${CMAKE_CURRENT_BINARY_DIR}/startup_kill_lossy torch:${PROJECT_SOURCE_DIR}/policies/trained/aoi_ds_mappo.pt)
  set_tests_properties(dds.wire_loss.agent_killed_starting PROPERTIES LABELS "dds;integration;torch" TIMEOUT 120
    ENVIRONMENT SWARM_DDS_WIRE_LOSS=50)
  add_test(NAME learning.train_cli
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/train_cli_test.sh ${SWARM} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR} 76)
  # A CNN encoder's training gives the same bits on AVX2 and AVX-512 CPUs.
  add_test(NAME learning.cnn_same_bits_any_cpu
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cnn_isa_test.sh ${SWARM} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(learning.cnn_same_bits_any_cpu PROPERTIES LABELS "torch;learning")
  # Random on tiny.yaml (seeds 1000..1099): return 376.1, success 0.43 (w_v =
  # 200). Measured at today's defaults (docs/learning.md): MAPPO 584.3 / 0.94
  # after 49,152 steps, QMIX 525.0 / 0.78 after 196,608 (0.52 after 98,304,
  # its budget under w_v = 250); the thresholds sit at about half to two
  # thirds of those margins.
  add_test(NAME learning.mappo_beats_random
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/learning_test.sh ${SWARM} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}
            mappo 120 0.25 --steps 49152)
  add_test(NAME learning.qmix_beats_random
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/learning_test.sh ${SWARM} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}
            qmix 100 0.20 --steps 196608 --epsilon-steps 20000)
  set_tests_properties(learning.train_cli learning.mappo_beats_random learning.qmix_beats_random experiment.tiny
    experiment.interrupt PROPERTIES LABELS "torch;learning")
  set_tests_properties(experiment.interrupt PROPERTIES TIMEOUT 180)
  # Training keeps a core busy for minutes; the DDS tests that time agents out
  # or tick in real time must not share the 2-core machine with it (an agent
  # starved of CPU was once declared lost in dds.agent_fault).
  set_tests_properties(learning.train_cli learning.mappo_beats_random learning.qmix_beats_random experiment.tiny dds.agent_fault
    dds.realtime.on_time dds.realtime.slow_agents dds.ground_station_fault dds.hot_swap
    PROPERTIES RESOURCE_LOCK cpu_timing)
endif()

# DDS Security (docs/security.md): a PKI made once by `swarm pki init`, then
# a secured run's digest, least privilege, a participant without a
# certificate, and bad identity files refused at start.
add_test(NAME dds.secure.pki COMMAND ${SWARM} pki init ${CMAKE_CURRENT_BINARY_DIR}/pki --force)
set_tests_properties(dds.secure.pki PROPERTIES FIXTURES_SETUP secure_pki LABELS "dds;security")
add_executable(swarm_security_probe_test security_probe_test.cpp)
target_link_libraries(swarm_security_probe_test PRIVATE swarm_idl swarm_warnings)
add_test(NAME dds.secure.least_privilege COMMAND swarm_security_probe_test ${CMAKE_CURRENT_BINARY_DIR}/pki 89)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/unauthenticated)
add_test(NAME dds.secure.unauthenticated
  COMMAND swarm_bad_messages_test ${SWARM} ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 90 ${CMAKE_CURRENT_BINARY_DIR}/unauthenticated
          --secure ${CMAKE_CURRENT_BINARY_DIR}/pki)
add_test(NAME dds.secure.run
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/security_test.sh ${SWARM} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/pki
          ${CMAKE_CURRENT_BINARY_DIR}/secure_run 91)
set_tests_properties(dds.secure.least_privilege dds.secure.unauthenticated dds.secure.run
  PROPERTIES FIXTURES_REQUIRED secure_pki LABELS "dds;integration;security")

# A second agent for a UAV that has one is ignored (sim/sim_main.cpp from_host).
add_test(NAME dds.duplicate_agent
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/duplicate_agent_test.sh ${SWARM} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/duplicate_agent 93)
set_tests_properties(dds.duplicate_agent PROPERTIES LABELS "dds;integration")

# The ground station killed 20 times and started again (--respawn): it
# recovers from its journal and the runs' digests are unchanged.
add_test(NAME dds.ground_station_restart
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gs_restart_test.sh ${SWARM} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/gs_restart 95)
set_tests_properties(dds.ground_station_restart PROPERTIES LABELS "dds;integration" RESOURCE_LOCK cpu_timing)
add_test(NAME dds.ground_station_restart.field
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gs_restart_test.sh ${SWARM} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/gs_restart_field 120 ${PROJECT_SOURCE_DIR}/scenarios/field.yaml)
set_tests_properties(dds.ground_station_restart.field PROPERTIES LABELS "dds;integration" RESOURCE_LOCK cpu_timing)
add_test(NAME dds.agent_respawn
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/agent_respawn_test.sh ${SWARM} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/agent_respawn 96)
set_tests_properties(dds.agent_respawn PROPERTIES LABELS "dds;integration" RESOURCE_LOCK cpu_timing)
# The kill tests again with 5% of every datagram lost on the wire (issue 40,
# item 4): an agent killed (its UAV hovers, lockstep goes on), the ground
# station killed 20 times under --respawn and an agent under --respawn, with
# the uninterrupted digests and every acknowledged record fused.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/agent_fault_lossy)
add_test(NAME dds.wire_loss.agent_fault
  COMMAND swarm_agent_fault_test ${SWARM} ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 136 ${CMAKE_CURRENT_BINARY_DIR}/agent_fault_lossy)
add_test(NAME dds.wire_loss.ground_station_restart
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gs_restart_test.sh ${SWARM} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/gs_restart_lossy 137)
add_test(NAME dds.wire_loss.agent_respawn
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/agent_respawn_test.sh ${SWARM} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/agent_respawn_lossy 139)
set_tests_properties(dds.wire_loss.agent_fault dds.wire_loss.ground_station_restart dds.wire_loss.agent_respawn
  PROPERTIES LABELS "dds;integration" RESOURCE_LOCK cpu_timing ENVIRONMENT SWARM_DDS_WIRE_LOSS=50)
add_test(NAME dds.realtime.no_spin COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/no_spin_test.sh ${SWARM} ${PROJECT_SOURCE_DIR} 98)
set_tests_properties(dds.realtime.no_spin PROPERTIES LABELS "dds;integration" RESOURCE_LOCK cpu_timing)
add_test(NAME dds.realtime.replicas COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/replica_test.sh ${SWARM} ${PROJECT_SOURCE_DIR}
         ${CMAKE_CURRENT_BINARY_DIR}/replicas 99)
set_tests_properties(dds.realtime.replicas PROPERTIES LABELS "dds;integration" RESOURCE_LOCK cpu_timing)
# MARL-DSC's replicas: the Bayesian map the agents are sent, not the DS map.
add_test(NAME dds.realtime.replicas.marl_dsc
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/replica_test.sh ${SWARM} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/replicas_marl_dsc 53 --set belief.observed=bayes --set features=no_aoi
          --policy least-visited)
set_tests_properties(dds.realtime.replicas.marl_dsc PROPERTIES LABELS "dds;integration" RESOURCE_LOCK cpu_timing)
# Replicas carried forward by the targets' motion (belief.prediction): every
# cell changes every step, so a UAV back in range is sent the whole map.
add_test(NAME dds.realtime.replicas.prediction
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/replica_test.sh ${SWARM} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/replicas_prediction 127 --set targets.motion=random_walk
          --set belief.prediction=motion)
set_tests_properties(dds.realtime.replicas.prediction PROPERTIES LABELS "dds;integration" RESOURCE_LOCK cpu_timing)

# The Python module (python/, docs/python.md): ctest -L python. Debian's
# pytest, numpy and torch are /usr/bin/python3's. No bytecode or pytest cache
# is written into the source tree.
if(TARGET swarm_python_core)
  set(PYTHON_TEST_ENV PYTHONPATH=${PROJECT_BINARY_DIR}/python SWARM_BIN=${PROJECT_BINARY_DIR}/bin/swarm
      PYTHONDONTWRITEBYTECODE=1)
  foreach(suite parallel_api digest bad_input)
    add_test(NAME python.${suite}
      COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests/test_${suite}.py)
    set_tests_properties(python.${suite} PROPERTIES LABELS "python" ENVIRONMENT "${PYTHON_TEST_ENV}")
  endforeach()
  # The installable form: pip installs the built tree into a fresh venv, offline.
  add_test(NAME python.install
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/../python/tests/install_test.sh ${PROJECT_BINARY_DIR}/python
            ${CMAKE_CURRENT_BINARY_DIR}/python_install ${PROJECT_SOURCE_DIR}/scenarios/tiny.yaml)
  set_tests_properties(python.install PROPERTIES LABELS "python" ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
  if(TARGET swarm_learn)
    add_test(NAME python.train_export_fly
      COMMAND ${PROJECT_SOURCE_DIR}/python/tests/train_export_fly.sh ${SWARM} ${PROJECT_SOURCE_DIR} 191
              ${CMAKE_CURRENT_BINARY_DIR}/python_policy)
    set_tests_properties(python.train_export_fly PROPERTIES LABELS "python;torch;dds;integration"
                         ENVIRONMENT "${PYTHON_TEST_ENV}" RESOURCE_LOCK cpu_timing)
  endif()
endif()

# Another DDS stack reads the swarm (issue 28, item 5): Debian's fastddsgen
# generates Fast DDS 2.9 types from idl/swarm.idl, and a reader built from
# them takes the running swarm's view frames. Its generated code is not ours:
# no project warnings on it.
find_program(FASTDDSGEN fastddsgen)
find_package(fastrtps QUIET)
find_package(fastcdr QUIET)
if(FASTDDSGEN AND fastrtps_FOUND AND fastcdr_FOUND)
  set(FASTDDS_GEN ${CMAKE_CURRENT_BINARY_DIR}/fastdds_gen)
  set(FASTDDS_SOURCES ${FASTDDS_GEN}/swarm.cxx ${FASTDDS_GEN}/swarmPubSubTypes.cxx)
  add_custom_command(OUTPUT ${FASTDDS_SOURCES} ${FASTDDS_GEN}/swarm.h ${FASTDDS_GEN}/swarmPubSubTypes.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${FASTDDS_GEN}
    COMMAND ${FASTDDSGEN} -d ${FASTDDS_GEN} -replace ${PROJECT_SOURCE_DIR}/idl/swarm.idl
    DEPENDS ${PROJECT_SOURCE_DIR}/idl/swarm.idl COMMENT "fastddsgen idl/swarm.idl")
  add_executable(swarm_fastdds_view_reader fastdds/view_reader.cpp ${FASTDDS_SOURCES})
  target_include_directories(swarm_fastdds_view_reader PRIVATE ${FASTDDS_GEN})
  target_link_libraries(swarm_fastdds_view_reader PRIVATE fastrtps fastcdr)
  add_test(NAME dds.fastdds_reader
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fastdds_reader_test.sh ${SWARM} $<TARGET_FILE:swarm_fastdds_view_reader>
            ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 193 ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(dds.fastdds_reader PROPERTIES LABELS "dds;integration")
  if(SWARM_SANITIZE)
    # Fast DDS 2.9 itself deletes a StatisticsReaderImpl through a base of
    # another size (new-delete-type-mismatch inside libfastrtps, at the
    # reader's teardown): not ours, so that one check is off for this test.
    set_tests_properties(dds.fastdds_reader PROPERTIES ENVIRONMENT
      "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:new_delete_type_mismatch=0")
  endif()
else()
  message(STATUS "Fast DDS reader test: off (needs fastddsgen and libfastrtps-dev; scripts/setup.sh installs them)")
endif()
# Under ROS 2's names (rt/swarm/..., swarm_msgs::msg::dds_::X_), lockstep is still
# the in-process run, and the shipped .msg files are still what the IDL gives.
add_test(NAME dds.equivalence.ros2_names
  COMMAND ${CMAKE_COMMAND} -DSWARM=${SWARM} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/default.yaml
          -DPOLICY=coverage-greedy -DSEED=23 -DEPISODES=2 -DDOMAIN=194 -DEXTRA=--ros2-names
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dds.equivalence.ros2_names -P ${CMAKE_CURRENT_SOURCE_DIR}/dds_equivalence.cmake)
set_tests_properties(dds.equivalence.ros2_names PROPERTIES LABELS "dds;integration")
if(EXISTS /usr/bin/python3)
  add_test(NAME ros2.msgs COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/ros2_msgs.py --check)
endif()
# swarm run SIGKILLed: its children end by themselves.
add_test(NAME dds.launcher_killed
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/launcher_kill_test.sh ${SWARM} ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 140
          ${CMAKE_CURRENT_BINARY_DIR}/launcher_kill)
set_tests_properties(dds.launcher_killed PROPERTIES LABELS "dds;integration" TIMEOUT 60)
