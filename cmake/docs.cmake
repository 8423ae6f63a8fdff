# The API reference, in the build tree under docs/api/ (`make docs`):
# - `docs`: Doxygen over the public headers, with docs/equations.md (the paper's equations and the
#   code that implements them) and docs/api-mainpage.md: html/index.html to read, xml/ for tools.
#   It compiles nothing.
# - `docs_python`: the Python module's reference, html/python/castaway.html and one page per
#   submodule, written by pydoc from the module as built (tools/python-reference.py says why pydoc).
#   It builds the module first.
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
  message(STATUS "Doxygen not found: no docs target (apt-get install doxygen)")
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
