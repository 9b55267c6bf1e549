# experiments/freshness_tiny.yaml end to end: run, report, and the analysis
# (scripts/freshness_report.py) that closes the README: its CSV has a row per
# split, rule, speed, policy and metric, and both figures are drawn. The
# statistics themselves are tests/test_freshness_report.py's. Arguments:
# SWARM, SOURCE, OUT.
include(${CMAKE_CURRENT_LIST_DIR}/run_tiny_study.cmake)
run_tiny_study(freshness_tiny)
foreach(file README.md freshness.csv best_eta.png success_vs_eta.png)
  if(NOT EXISTS ${results}/${file})
    message(FATAL_ERROR "the report lacks ${file}")
  endif()
endforeach()
file(READ ${results}/README.md readme)
if(NOT readme MATCHES "## The freshness study" OR NOT readme MATCHES "\\*\\*1\\. Where a freshness rule"
   OR NOT readme MATCHES "\\| tiny \\| coverage-greedy \\| 0\\.30 \\|"
   OR NOT readme MATCHES "[0-9]+ paired comparisons, one family: \\*\\*[0-9]+ survive Holm")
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
