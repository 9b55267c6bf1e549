# experiments/freshness_tiny.yaml end to end: run, report, and the analysis
# (scripts/freshness_report.py) that closes the README: its CSV has a row per
# split, rule, speed, policy and metric, and both figures are drawn. The
# statistics themselves are tests/test_freshness_report.py's. Arguments:
# SWARM, SOURCE, OUT.
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
file(CREATE_LINK ${SOURCE}/scenarios ${OUT}/scenarios SYMBOLIC)
file(CREATE_LINK ${SOURCE}/scripts ${OUT}/scripts SYMBOLIC)
set(manifest ${SOURCE}/experiments/freshness_tiny.yaml)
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
set(results ${OUT}/results/freshness_tiny)
foreach(file README.md freshness.csv best_eta.png success_vs_eta.png)
  if(NOT EXISTS ${results}/${file})
    message(FATAL_ERROR "the report lacks ${file}")
  endif()
endforeach()
file(READ ${results}/README.md readme)
if(NOT readme MATCHES "## The freshness study" OR NOT readme MATCHES "\\*\\*1\\. Where a freshness rule"
   OR NOT readme MATCHES "\\| tiny \\| coverage-greedy \\| 0\\.30 \\|")
  message(FATAL_ERROR "the README lacks the analysis:\n${readme}")
endif()
file(STRINGS ${results}/freshness.csv rows)
list(LENGTH rows count)
# 2 splits × 6 rules × 2 speeds × 2 policies × 6 metrics, and the header.
if(NOT count EQUAL 289)
  message(FATAL_ERROR "freshness.csv has ${count} lines, not 289")
endif()
# `none` is the baseline of every difference, so its rows have none.
foreach(row IN LISTS rows)
  if(row MATCHES "^test,tiny,0\\.3,none,coverage-greedy,success,10,")
    set(none_row ${row})
  endif()
endforeach()
if(NOT DEFINED none_row OR NOT none_row MATCHES ",nan,nan,nan$")
  message(FATAL_ERROR "the none row should have no difference: '${none_row}'")
endif()
