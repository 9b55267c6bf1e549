# Lockstep equivalence: `swarm run` over DDS and `swarm episode` in process must
# write identical JSON lines (every metric and the digest) for the same
# scenario, seeds and policy. Arguments: SWARM, SCENARIO, POLICY, SEED,
# EPISODES, DOMAIN, OUT, and optionally SETS (a ;- or ,-list of key=value; | for a comma inside a value) and EXTRA.
set(common ${SCENARIO} --policy ${POLICY} --seed ${SEED} --episodes ${EPISODES} --quiet)
string(REPLACE "," ";" SETS "${SETS}")  # a ,-list may stand for a ;-list (add_test splits on ;)
foreach(s IN LISTS SETS)
  string(REPLACE "|" "," s "${s}")  # a value's own commas (sensor.faults) are written |
  list(APPEND common --set ${s})
endforeach()
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND ${SWARM} episode ${common} --json ${OUT}/episode.jsonl
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "swarm episode failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${SWARM} run ${common} --domain ${DOMAIN} ${EXTRA} --json ${OUT}/run.jsonl
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out TIMEOUT 240)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "swarm run failed (${rc}): ${err}\n${out}")
endif()
file(READ ${OUT}/episode.jsonl expected)
file(READ ${OUT}/run.jsonl actual)
# swarm run's lines end with its own fields, from "mode" on (timing, faults).
string(REGEX REPLACE ",\"mode\":[^\n]*}\n" "}\n" actual "${actual}")
string(REGEX MATCHALL "\n" lines "${expected}")
list(LENGTH lines count)
if(NOT count EQUAL EPISODES)
  message(FATAL_ERROR "expected ${EPISODES} episodes in process, got ${count}")
endif()
if(NOT expected STREQUAL actual)
  message(FATAL_ERROR "swarm run differs from swarm episode:\nepisode:\n${expected}\nrun:\n${actual}")
endif()
message(STATUS "identical over ${EPISODES} episodes:\n${actual}")
