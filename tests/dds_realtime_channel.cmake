# The channel in real time (docs/dds.md, "The channel over DDS"): the
# simulator holds each delayed uplink for its latency in ticks, reports the
# wall time it held them and the outages it applied, and the bookkeeping holds:
# synchronised <= buffered + delayed, dropped <= buffered.
# Arguments: SWARM, SCENARIO, DOMAIN, OUT.
set(sets --set dds.tick_hz=50 --set horizon=60 --set link.latency.steps=3 --set link.burst.enter=0.1
         --set link.burst.leave=0.3)
execute_process(COMMAND ${SWARM} run ${SCENARIO} --mode realtime --domain ${DOMAIN} --episodes 2 --quiet
                        --json ${OUT}.jsonl ${sets}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "swarm run --mode realtime failed (${rc}): ${err}\n${out}")
endif()
if(NOT out MATCHES "channel: ([0-9]+) UAV-steps? on accessible cells without a link; ([0-9]+) uplinks? \\(([0-9]+) records?\\) held back ([0-9.]+) steps on average, ([0-9.]+) ms")
  message(FATAL_ERROR "no channel report in:\n${out}")
endif()
set(outages ${CMAKE_MATCH_1})
set(steps ${CMAKE_MATCH_4})
set(ms ${CMAKE_MATCH_5})
if(outages EQUAL 0)
  message(FATAL_ERROR "burst loss at enter 0.1 applied no outage:\n${out}")
endif()
# Three ticks of 20 ms: the relay waits ~60 ms (a tick more when an uplink
# comes late and is held behind its link's earlier one).
if(NOT steps MATCHES "^3\\." OR ms LESS 40 OR ms GREATER 100)
  message(FATAL_ERROR "held ${steps} steps, ${ms} ms on average; expected 3 steps, about 60 ms:\n${out}")
endif()
file(STRINGS ${OUT}.jsonl lines)
foreach(line IN LISTS lines)
  string(JSON buffered GET "${line}" records_buffered)
  string(JSON synced GET "${line}" records_synced)
  string(JSON delayed GET "${line}" records_delayed)
  string(JSON dropped GET "${line}" records_dropped)
  math(EXPR bound "${buffered} + ${delayed}")
  if(synced GREATER bound OR dropped GREATER buffered)
    message(FATAL_ERROR "an episode synchronised ${synced} records of ${buffered} buffered and ${delayed} delayed:\n${line}")
  endif()
endforeach()
message(STATUS "${outages} outage UAV-steps, uplinks held ${steps} steps, ${ms} ms on average; bookkeeping holds")
