# SIGINT during a run: castaway stops within a second (else `timeout` kills it: status 137),
# exits 130 and leaves a readable partial result marked as such.
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND timeout --preserve-status -s INT -k 1 1 ${CLI} run ${SRC}/examples/raft-6h-soak.yaml
                        --out ${WORK}/out --quiet
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 130)
  message(FATAL_ERROR "expected exit status 130 after SIGINT, got ${rc}: ${err}")
endif()
file(READ ${WORK}/out/summary.json summary)
string(JSON interrupted GET "${summary}" interrupted)
string(JSON steps GET "${summary}" completed_steps)
if(NOT interrupted STREQUAL "ON" AND NOT interrupted STREQUAL "true")
  message(FATAL_ERROR "summary.json is not marked interrupted: ${interrupted}")
endif()
if(steps LESS 1 OR steps GREATER_EQUAL 21600)
  message(FATAL_ERROR "completed_steps ${steps} is not a partial search")
endif()
foreach(f trajectory.csv detection.png)
  if(NOT EXISTS ${WORK}/out/${f})
    message(FATAL_ERROR "partial result lacks ${f}")
  endif()
endforeach()
