# experiments/deployed_tiny.yaml end to end: run, report, the analysis
# (scripts/deployed_report.py) closing the README, and the Pareto figure. The
# corrections' arithmetic is tests/test_multiple_comparisons.py's. Arguments:
# SWARM, SOURCE, OUT.
include(${CMAKE_CURRENT_LIST_DIR}/run_tiny_study.cmake)
run_tiny_study(deployed_tiny)
foreach(file README.md deployed.csv pareto.csv pareto.png)
  if(NOT EXISTS ${results}/${file})
    message(FATAL_ERROR "the report lacks ${file}")
  endif()
endforeach()
file(READ ${results}/README.md readme)
foreach(word "## What freshness buys under the deployed rules" "### The freshness rules against none: precision"
             "### The modelling choices, rule none: success rate" "comparisons, one family"
             "| field | motion | latency2 | 0.3 | coverage-greedy |" "## Success against false claims")
  string(FIND "${readme}" "${word}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the README lacks '${word}':\n${readme}")
  endif()
endforeach()
# Every comparison row names its family's size and both adjustments.
file(STRINGS ${results}/deployed.csv rows)
list(GET rows 1 first)
if(NOT first MATCHES "^success,rule,none,[a-z0-9.]+,test,(paper|field),(none|motion),(blockage|latency2),0(\\.3)?,[a-z-]+,.*,[0-9]+$")
  message(FATAL_ERROR "deployed.csv's first comparison: '${first}'")
endif()
