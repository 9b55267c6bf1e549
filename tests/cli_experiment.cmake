# experiments/tiny.yaml end to end, as a user would run it: run with two jobs,
# run again (everything is done: nothing reruns), plan, report; the report has
# every table and figure file. Arguments: SWARM, SOURCE, OUT (a scratch folder
# for runs/ and results/, so the tree stays clean).
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
file(CREATE_LINK ${SOURCE}/scenarios ${OUT}/scenarios SYMBOLIC)
set(manifest ${SOURCE}/experiments/tiny.yaml)
execute_process(COMMAND ${SWARM} experiment run ${manifest} --jobs 2 --quiet WORKING_DIRECTORY ${OUT}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 600)
if(NOT rc EQUAL 0)
  file(GLOB logs ${OUT}/runs/experiments/tiny/logs/*.log)
  foreach(log IN LISTS logs)
    file(READ ${log} text)
    string(APPEND err "\n--- ${log}:\n${text}")
  endforeach()
  message(FATAL_ERROR "swarm experiment run failed (${rc}): ${out}${err}")
endif()
file(TIMESTAMP ${OUT}/runs/experiments/tiny/train/mappo/seed0/done.txt first_done)
execute_process(COMMAND ${SWARM} experiment run ${manifest} --jobs 2 WORKING_DIRECTORY ${OUT}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
file(TIMESTAMP ${OUT}/runs/experiments/tiny/train/mappo/seed0/done.txt second_done)
if(NOT rc EQUAL 0 OR NOT out MATCHES "every job done \\(5\\)" OR NOT err MATCHES "5/5 done, 0 running"
   OR NOT first_done STREQUAL second_done)
  message(FATAL_ERROR "a second run should find every job done and rerun none (${rc}):\n${out}\n${err}")
endif()
# The recipes recorded: the per-step evaluation says so, and names the trainings it plays.
file(READ ${OUT}/runs/experiments/tiny/eval/main.recipe.txt main_recipe)
if(NOT main_recipe MATCHES " --steps-csv \\[playing: swarm train --algo mappo [^]]*--seed 0 ")
  message(FATAL_ERROR "eval/main's recipe should name --steps-csv and the trainings it plays:\n${main_recipe}")
endif()
execute_process(COMMAND ${SWARM} experiment plan ${manifest} WORKING_DIRECTORY ${OUT}
  RESULT_VARIABLE rc OUTPUT_VARIABLE plan)
string(REGEX MATCHALL "experiment job [^\n]+" lines "${plan}")
list(LENGTH lines count)
if(NOT rc EQUAL 0 OR NOT count EQUAL 5 OR NOT plan MATCHES "job [^ ]+tiny.yaml train/mappo/seed0")
  message(FATAL_ERROR "plan should print one command per job (5):\n${plan}")
endif()
execute_process(COMMAND ${SWARM} experiment report ${manifest} WORKING_DIRECTORY ${OUT}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "swarm experiment report failed (${rc}): ${out}${err}")
endif()
foreach(file README.md curves.csv convergence.csv main.csv radius.csv main_steps.csv curves.png main.png radius.png
             main_steps.png main_greedy.png main_random.png main_mappo@0.png main_mappo@1.png pareto.csv pareto.png
             main_seeds.csv main_improvement.csv main_profile.png)
  if(NOT EXISTS ${OUT}/results/tiny/${file})
    message(FATAL_ERROR "the report lacks ${file}")
  endif()
endforeach()
file(READ ${OUT}/results/tiny/README.md readme)
foreach(word "| mappo@1 |" "| greedy |" "| mappo@0/4096 |" "### sensor.radius = 2" "IQR, final 10%" "](main_mappo@1.png)"
             "## Success against false claims" "| precision |" "](pareto.png)"
             "## Over training seeds" "| mappo | 2 |" "](main_profile.png)" "paired comparisons below")
  string(FIND "${readme}" "${word}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the report's README lacks '${word}':\n${readme}")
  endif()
endforeach()
file(STRINGS ${OUT}/results/tiny/convergence.csv table5)
list(GET table5 1 mappo)
if(NOT mappo MATCHES "^mappo,mappo,2,8192,[0-9.]+,[0-9.]+$")
  message(FATAL_ERROR "convergence.csv should give mappo's IQR and AUC over 2 seeds: ${mappo}")
endif()
# An edited manifest: the evaluation whose recipe changed runs again, alone; a
# training whose recipe changed stops the run before anything starts.
file(READ ${manifest} text)
string(REPLACE "episodes: 20\n    seed: 5000\n    policies: [greedy, random, mappo]"
               "episodes: 10\n    seed: 5000\n    policies: [greedy, random, mappo]" edited "${text}")
file(WRITE ${OUT}/edited.yaml "${edited}")
file(TIMESTAMP ${OUT}/runs/experiments/tiny/eval/radius/1.csv radius_before)
execute_process(COMMAND ${SWARM} experiment run ${OUT}/edited.yaml --jobs 1 WORKING_DIRECTORY ${OUT}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 300)
file(TIMESTAMP ${OUT}/runs/experiments/tiny/eval/radius/1.csv radius_after)
file(READ ${OUT}/runs/experiments/tiny/eval/main.csv main_csv)
if(NOT rc EQUAL 0 OR NOT err MATCHES "eval/main was made by another recipe" OR NOT err MATCHES "It runs again"
   OR NOT radius_before STREQUAL radius_after OR NOT main_csv MATCHES ",success,10,")
  message(FATAL_ERROR "an edited evaluation should run again, alone, on 10 episodes (${rc}):\n${out}\n${err}")
endif()
string(REPLACE "steps: 8192" "steps: 12288" retrained "${text}")
file(WRITE ${OUT}/retrained.yaml "${retrained}")
execute_process(COMMAND ${SWARM} experiment run ${OUT}/retrained.yaml WORKING_DIRECTORY ${OUT}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
if(rc EQUAL 0 OR NOT err MATCHES "train/mappo/seed0 was made by another recipe" OR NOT err MATCHES "Move or delete")
  message(FATAL_ERROR "an edited training should stop the run (${rc}):\n${out}\n${err}")
endif()
message(STATUS "tiny experiment: run, rerun (nothing to do), plan, report, edits\n${readme}")
