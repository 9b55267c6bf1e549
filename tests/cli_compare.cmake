# Runs `swarm compare` as a user would and checks what it wrote: the same
# episodes as `swarm episode` on the same seeds, identical output for any
# --jobs, and a bad policy refused before anything runs.
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
set(common ${SOURCE}/scenarios/default.yaml --policy least-visited --policy random --episodes 12 --seed 3 --quiet)
execute_process(COMMAND ${SWARM} compare ${common} --jobs 1 --json ${OUT}/one.json --csv ${OUT}/one.csv
  RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "swarm compare failed (${rc}): ${err}")
endif()
foreach(word "seeds 3..14" "success rate" "targets found" "false claims" "− A, paired" "Least-Visited Greedy (the paper's)")
  string(FIND "${table}" "${word}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the table lacks '${word}':\n${table}")
  endif()
endforeach()
execute_process(COMMAND ${SWARM} compare ${common} --jobs 3 --json - RESULT_VARIABLE rc OUTPUT_VARIABLE json ERROR_VARIABLE err)
file(READ ${OUT}/one.json one)
if(NOT rc EQUAL 0 OR NOT json STREQUAL one)
  message(FATAL_ERROR "--jobs 3 --json - differs from --jobs 1 (${rc}): ${err}")
endif()
string(FIND "${err}" "success rate" at)
if(at EQUAL -1)
  message(FATAL_ERROR "with --json -, the table belongs on stderr:\n${err}")
endif()
# Least-visited's episodes are swarm episode's, seed by seed.
execute_process(COMMAND ${SWARM} episode ${SOURCE}/scenarios/default.yaml --policy least-visited --episodes 12 --seed 3
                        --quiet --json ${OUT}/episode.jsonl RESULT_VARIABLE rc OUTPUT_QUIET)
file(STRINGS ${OUT}/episode.jsonl lines)
foreach(i 0 5 11)
  list(GET lines ${i} line)
  string(JSON expected GET "${line}" digest)
  string(JSON got GET "${one}" policies 0 episodes ${i} digest)
  string(JSON seed GET "${one}" policies 0 episodes ${i} seed)
  math(EXPR want "3 + ${i}")
  if(NOT got STREQUAL expected OR NOT seed EQUAL want)
    message(FATAL_ERROR "compare's episode ${i} (seed ${seed}, digest ${got}) is not swarm episode's (${expected})")
  endif()
endforeach()
string(JSON spec GET "${one}" policies 1 spec)
string(JSON difference GET "${one}" policies 1 difference success mean)
if(NOT spec STREQUAL "random" OR difference GREATER_EQUAL 0)
  message(FATAL_ERROR "random should trail least-visited's success, got spec ${spec} difference ${difference}")
endif()
file(STRINGS ${OUT}/one.csv rows)
list(LENGTH rows count)
if(NOT count EQUAL 19)
  message(FATAL_ERROR "expected a header and 18 CSV rows (2 policies, 9 metrics), got ${count}")
endif()
# A bad policy fails at once, naming it and what is allowed.
execute_process(COMMAND ${SWARM} compare ${SOURCE}/scenarios/default.yaml --policy greedy --policy greedyy
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(FIND "${err}" "unknown policy 'greedyy'; allowed: least-visited (the paper's Least-Visited Greedy), coverage-greedy" at)
if(NOT rc EQUAL 2 OR at EQUAL -1 OR NOT out STREQUAL "")
  message(FATAL_ERROR "a bad policy should fail with 2 before any output (${rc}): ${out}${err}")
endif()
# A policy may play under its own overrides (e.g. the features it was trained
# with); the output says so, and a letter beyond the policies is refused.
execute_process(COMMAND ${SWARM} compare ${SOURCE}/scenarios/default.yaml --policy greedy --policy random
                        --policy-set B:features=vanilla --episodes 3 --csv - --quiet
  RESULT_VARIABLE rc OUTPUT_VARIABLE csv ERROR_VARIABLE table)
if(NOT rc EQUAL 0 OR NOT csv MATCHES "\nB,random,return,3,[^\n]*,features=vanilla\n" OR NOT table MATCHES "B  random  with features=vanilla")
  message(FATAL_ERROR "--policy-set B:features=vanilla should reach policy B only (${rc}):\n${csv}\n${table}")
endif()
execute_process(COMMAND ${SWARM} compare ${SOURCE}/scenarios/default.yaml --policy greedy --policy random
                        --policy-set C:features=vanilla
  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 2 OR NOT err MATCHES "LETTER one of the policies, A to B")
  message(FATAL_ERROR "--policy-set for a policy that is not there should fail (${rc}): ${err}")
endif()
