# A tiny study manifest end to end, for cli_freshness.cmake and cli_channel.cmake:
# in a fresh ${OUT} (the scenarios and scripts linked in), `swarm experiment
# run` at --jobs 2 then `swarm experiment report`; any failure is fatal. Sets
# `results` to the report's folder. Needs SWARM, SOURCE and OUT.
function(run_tiny_study name)
  file(REMOVE_RECURSE ${OUT})
  file(MAKE_DIRECTORY ${OUT})
  file(CREATE_LINK ${SOURCE}/scenarios ${OUT}/scenarios SYMBOLIC)
  file(CREATE_LINK ${SOURCE}/scripts ${OUT}/scripts SYMBOLIC)
  set(manifest ${SOURCE}/experiments/${name}.yaml)
  execute_process(COMMAND ${SWARM} experiment run ${manifest} --jobs 2 --quiet WORKING_DIRECTORY ${OUT}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 300)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "swarm experiment run failed (${rc}): ${out}${err}")
  endif()
  execute_process(COMMAND ${SWARM} experiment report ${manifest} WORKING_DIRECTORY ${OUT}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "swarm experiment report failed (${rc}): ${out}${err}")
  endif()
  set(results ${OUT}/results/${name} PARENT_SCOPE)
endfunction()
