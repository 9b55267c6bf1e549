# `--json -` as a pipeline would use it: stdout holds JSON lines only (the
# summary goes to stderr), each line names the scenario, its overrides and the
# policy, and swarm run's lines carry its timing and fault figures. Counts in
# the summaries agree with their nouns. Arguments: SWARM, SOURCE, DOMAIN.
set(scenario_file ${SOURCE}/scenarios/default.yaml)
function(check_json_lines command_name stdout expected_count)
  string(REGEX MATCHALL "[^\n]+" lines "${stdout}")
  list(LENGTH lines count)
  if(NOT count EQUAL expected_count)
    message(FATAL_ERROR "swarm ${command_name} --json -: expected ${expected_count} lines on stdout, got ${count}:\n${stdout}")
  endif()
  foreach(line IN LISTS lines)
    string(JSON scenario ERROR_VARIABLE error GET "${line}" scenario)
    if(error)
      message(FATAL_ERROR "swarm ${command_name} --json -: a line on stdout is not such JSON (${error}):\n${line}")
    endif()
    string(JSON override GET "${line}" overrides 0)
    string(JSON policy GET "${line}" policy)
    if(NOT scenario STREQUAL scenario_file OR NOT override STREQUAL "sensor.p_hit=0.85" OR NOT policy STREQUAL "coverage-greedy")
      message(FATAL_ERROR "swarm ${command_name}: the line lacks its context: ${line}")
    endif()
  endforeach()
  list(GET lines -1 last)
  set(last_line "${last}" PARENT_SCOPE)
endfunction()

execute_process(COMMAND ${SWARM} episode ${scenario_file} --episodes 2 --seed 4 --set sensor.p_hit=0.85 --json - --quiet
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "swarm episode failed (${rc}): ${err}")
endif()
check_json_lines(episode "${out}" 2)
if(NOT err MATCHES "  2 episodes  seeds 4..5" OR NOT err MATCHES "success rate" OR NOT err MATCHES "digest ")
  message(FATAL_ERROR "swarm episode --json -: the summary belongs on stderr:\n${err}")
endif()

execute_process(COMMAND ${SWARM} run ${scenario_file} --episodes 1 --seed 4 --set sensor.p_hit=0.85 --json - --quiet
                        --domain ${DOMAIN}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "swarm run failed (${rc}): ${err}")
endif()
check_json_lines(run "${out}" 1)
foreach(key mode seconds latency_p50_ms latency_p99_ms deadline_misses late_uplinks rejected duplicates fused events)
  string(JSON value ERROR_VARIABLE error GET "${last_line}" ${key})
  if(error)
    message(FATAL_ERROR "swarm run's JSON line lacks '${key}': ${last_line}")
  endif()
endforeach()
# One episode and three agent processes: the nouns follow the counts.
if(NOT err MATCHES "  1 episode  seeds 4..4" OR NOT err MATCHES "3 agent processes\\)" OR NOT err MATCHES "digest ")
  message(FATAL_ERROR "swarm run --json -: the summary belongs on stderr, its counts agreeing with their nouns:\n${err}")
endif()
message(STATUS "stdout held JSON lines only; the summaries went to stderr")
