# docs/equations.md against the API reference: Doxygen (the docs target's configuration, XML only)
# into a scratch folder, then tools/check-equation-map.py over its XML, the paper notes, the test
# sources and what Doxygen printed on standard error (any warning about the input fails).
if(NOT EXISTS ${NOTES})
  message(FATAL_ERROR "${NOTES} does not exist: the paper notes whose equations docs/equations.md maps "
                      "(configure with -DCASTAWAY_PAPER_NOTES=<path to NOTES.md>)")
endif()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
file(WRITE ${WORK}/Doxyfile
     "@INCLUDE = \"${DOXYFILE}\"\nOUTPUT_DIRECTORY = \"${WORK}\"\nGENERATE_HTML = NO\n")
execute_process(COMMAND ${DOXYGEN} ${WORK}/Doxyfile WORKING_DIRECTORY ${WORK}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(WRITE ${WORK}/doxygen-warnings.txt "${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "doxygen exited with ${rc}:\n${out}${err}")
endif()
execute_process(COMMAND ${PYTHON} ${SRC}/tools/check-equation-map.py --xml ${WORK}/xml
                        --page ${SRC}/docs/equations.md --notes ${NOTES}
                        --warnings ${WORK}/doxygen-warnings.txt
                        --tests ${SRC}/tests --tests ${SRC}/python/tests
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "docs/equations.md does not match the API reference (above)")
endif()
