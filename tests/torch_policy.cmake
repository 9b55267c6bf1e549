# TorchScript policies exported from Python: a module that keeps the contract
# runs in `swarm episode` and, through the agents, in `swarm run` with the same
# JSON lines; a wrongly shaped module and a missing file are refused clearly.
# Arguments: SWARM, PYTHON, MAKER, SCENARIO, DOMAIN, OUT.
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND ${PYTHON} ${MAKER} ${OUT}/good.pt ${OUT}/bad.pt RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cannot script the test modules with ${PYTHON}: ${err}")
endif()
set(common ${SCENARIO} --policy torch:${OUT}/good.pt --episodes 2 --seed 4 --quiet)
execute_process(COMMAND ${SWARM} episode ${common} --json ${OUT}/episode.jsonl RESULT_VARIABLE rc ERROR_VARIABLE err
                OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "swarm episode with a TorchScript policy failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${SWARM} run ${common} --domain ${DOMAIN} --json ${OUT}/run.jsonl RESULT_VARIABLE rc
                ERROR_VARIABLE err OUTPUT_QUIET TIMEOUT 120)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "swarm run with a TorchScript policy failed (${rc}): ${err}")
endif()
file(READ ${OUT}/episode.jsonl expected)
file(READ ${OUT}/run.jsonl actual)
# swarm run's lines end with its own fields, from "mode" on (timing, faults).
string(REGEX REPLACE ",\"mode\":[^\n]*}\n" "}\n" actual "${actual}")
if(NOT expected STREQUAL actual OR expected STREQUAL "")
  message(FATAL_ERROR "a TorchScript policy in the agents differs from in process:\n${expected}\n${actual}")
endif()
execute_process(COMMAND ${SWARM} episode ${SCENARIO} --policy torch:${OUT}/bad.pt RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "returned a Float tensor of shape \\[2, 3\\]; the contract is \\[B, C, L, L\\] -> \\[B, 5\\] logits")
  message(FATAL_ERROR "a wrongly shaped module was not refused clearly (${rc}): ${err}")
endif()
execute_process(COMMAND ${SWARM} episode ${SCENARIO} --policy torch:${OUT}/missing.pt RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "no policy file '.*missing.pt'")
  message(FATAL_ERROR "a missing module was not refused clearly (${rc}): ${err}")
endif()
message(STATUS "TorchScript policy: identical in process and over DDS; bad modules refused")
