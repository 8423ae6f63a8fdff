# The API reference, in the build tree under docs/api/ (`make docs`):
# - `docs`: Doxygen over the public headers, with docs/equations.md (the paper's equations and the
#   code that implements them) and docs/api-mainpage.md: html/index.html to read, xml/ for tools.
#   It compiles nothing.
# - `docs_python`: the Python module's reference, html/python/castaway.html and one page per
#   submodule, written by pydoc from the module as built (tools/python-reference.py says why pydoc).
#   It builds the module first.
# - the test docs.equation_map: Doxygen into a scratch folder, then tools/check-equation-map.py.
set(CASTAWAY_DOCS_OUTPUT ${PROJECT_BINARY_DIR}/docs/api)

if(CASTAWAY_BUILD_PYTHON)
  add_custom_target(docs_python
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
            ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/python-reference.py
            ${CASTAWAY_DOCS_OUTPUT}/html/python
    COMMENT "Python module reference: ${CASTAWAY_DOCS_OUTPUT}/html/python/castaway.html"
    VERBATIM)
  add_dependencies(docs_python _castaway)
endif()

find_package(Doxygen)
if(NOT DOXYGEN_FOUND)
  message(STATUS "Doxygen not found: no docs target, no docs.equation_map test (apt-get install doxygen)")
  return()
endif()

set(CASTAWAY_SOURCE_DIR ${PROJECT_SOURCE_DIR})
configure_file(${PROJECT_SOURCE_DIR}/docs/Doxyfile.in ${PROJECT_BINARY_DIR}/docs/Doxyfile @ONLY)
add_custom_target(docs
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CASTAWAY_DOCS_OUTPUT}
  COMMAND ${DOXYGEN_EXECUTABLE} ${PROJECT_BINARY_DIR}/docs/Doxyfile
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR}/docs
  COMMENT "API reference: ${CASTAWAY_DOCS_OUTPUT}/html/index.html"
  VERBATIM)

# Not in the sanitizer builds: Doxygen and the checker read the same sources there, and `make test`
# would run them twice.
if(CASTAWAY_BUILD_TESTS AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  set(CASTAWAY_PAPER_NOTES ${PROJECT_SOURCE_DIR}/../shared/paper/NOTES.md CACHE FILEPATH
      "The paper notes whose equations docs/equations.md must map (test docs.equation_map)")
  add_test(NAME docs.equation_map
           COMMAND ${CMAKE_COMMAND} -DDOXYGEN=${DOXYGEN_EXECUTABLE}
                   -DDOXYFILE=${PROJECT_BINARY_DIR}/docs/Doxyfile -DPYTHON=/usr/bin/python3
                   -DSRC=${PROJECT_SOURCE_DIR} -DNOTES=${CASTAWAY_PAPER_NOTES}
                   -DWORK=${PROJECT_BINARY_DIR}/docs/check
                   -P ${PROJECT_SOURCE_DIR}/tests/docs_equation_map.cmake)
  set_tests_properties(docs.equation_map PROPERTIES TIMEOUT 120)
endif()
