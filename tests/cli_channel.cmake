# experiments/channel_tiny.yaml end to end: run, report, and the analysis
# (scripts/channel_report.py) that closes the README: its two CSVs have a row
# per point, policy and metric, both figures are drawn, and the answers are
# written. Arguments: SWARM, SOURCE, OUT.
include(${CMAKE_CURRENT_LIST_DIR}/run_tiny_study.cmake)
run_tiny_study(channel_tiny)
foreach(file README.md channel.csv channel.png faults.csv faults.png)
  if(NOT EXISTS ${results}/${file})
    message(FATAL_ERROR "the report lacks ${file}")
  endif()
endforeach()
file(READ ${results}/README.md readme)
if(NOT readme MATCHES "### The answer: does delay from the channel make freshness weighting pay"
   OR NOT readme MATCHES "### The answers: what a fault costs"
   OR NOT readme MATCHES "\\| stuck, 1 UAV \\| least-visited \\|"
   OR NOT readme MATCHES "The tables below: [0-9]+ paired comparisons, one family: \\*\\*[0-9]+ survive Holm")
  message(FATAL_ERROR "the README lacks the analysis:\n${readme}")
endif()
# channel: 2 rules × 2 latencies × 2 policies × 4 metrics; faults: (2 policies ×
# 2 DS fusions + least-visited under Bayes) × 2 faults × 4 metrics; and headers.
foreach(pair "channel.csv|33" "faults.csv|41")
  string(REPLACE "|" ";" pair "${pair}")
  list(GET pair 0 file)
  list(GET pair 1 expected)
  file(STRINGS ${results}/${file} rows)
  list(LENGTH rows count)
  if(NOT count EQUAL expected)
    message(FATAL_ERROR "${file} has ${count} lines, not ${expected}")
  endif()
endforeach()
# A stuck sensor fills the map with false targets under plain DS, and
# discounting takes some of them back: the paired difference is below 0.
file(STRINGS ${results}/faults.csv rows REGEX "^stuck,1,discount,least-visited,false_claims,10,")
list(GET rows 0 row)
string(REPLACE "," ";" fields "${row}")
list(GET fields 13 recovered_high)
if(NOT recovered_high LESS 0)
  message(FATAL_ERROR "discounting did not reduce a stuck sensor's false claims: ${row}")
endif()
message(STATUS "channel_tiny: both studies' reports written")
