# The Python module: the castaway package (python/castaway/) and its C++ part _castaway (pybind11
# from Debian), built for Debian's /usr/bin/python3, which has NumPy.
pybind11_add_module(_castaway MODULE src/module.cpp src/core.cpp src/fields.cpp src/planners.cpp src/missions.cpp)
target_link_libraries(_castaway PRIVATE castaway::castaway $<BUILD_INTERFACE:castaway_warnings>)
# The package is put together in the build tree (PYTHONPATH=build/python), the module beside its
# __init__.py.
set(castaway_python_dir ${PROJECT_BINARY_DIR}/python/castaway)
set_target_properties(_castaway PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${castaway_python_dir})
set(castaway_python_files __init__.py datasets.py plot.py _castaway.pyi py.typed)
foreach(file IN LISTS castaway_python_files)
  configure_file(castaway/${file} ${castaway_python_dir}/${file} COPYONLY)
endforeach()

# Installed where Debian's python3 finds it (CPack's /usr: /usr/lib/python3/dist-packages).
set(CASTAWAY_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where `cmake --install` puts the castaway Python package, relative to the prefix")
install(TARGETS _castaway LIBRARY DESTINATION ${CASTAWAY_PYTHON_INSTALL_DIR}/castaway)
list(TRANSFORM castaway_python_files PREPEND castaway/)
install(FILES ${castaway_python_files} DESTINATION ${CASTAWAY_PYTHON_INSTALL_DIR}/castaway)

if(CASTAWAY_BUILD_TESTS)
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;CASTAWAY_CLI=$<TARGET_FILE:castaway_cli>;CASTAWAY_SOURCE_DIR=${PROJECT_SOURCE_DIR};$<$<BOOL:${CASTAWAY_BUILD_EXAMPLES}>:CASTAWAY_CPP_EXAMPLES=${PROJECT_BINARY_DIR}/examples/api>")
endif()

# The tutorial notebook (docs/tutorial/tutorial.ipynb), executed as a test by Debian's
# jupyter-nbconvert with Debian's ipykernel (whose kernel is /usr/bin/python3): a copy in the build
# tree, so that what it writes stays there. Its cells assert the numbers they rely on.
if(CASTAWAY_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import nbconvert, nbformat, ipykernel"
                  RESULT_VARIABLE castaway_no_nbconvert OUTPUT_QUIET ERROR_QUIET)
  if(castaway_no_nbconvert)
    message(STATUS "The tutorial notebook's test needs python3-nbconvert and python3-ipykernel (make deps)")
  else()
    set(castaway_tutorial_dir ${PROJECT_BINARY_DIR}/docs/tutorial)
    configure_file(${PROJECT_SOURCE_DIR}/docs/tutorial/tutorial.ipynb ${castaway_tutorial_dir}/tutorial.ipynb COPYONLY)
    add_test(NAME python.tutorial_notebook
             COMMAND ${Python3_EXECUTABLE} -m nbconvert --to notebook --execute --output executed.ipynb
                     --ExecutePreprocessor.timeout=300 tutorial.ipynb
             WORKING_DIRECTORY ${castaway_tutorial_dir})
    set_tests_properties(python.tutorial_notebook PROPERTIES
                         ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYDEVD_DISABLE_FILE_VALIDATION=1")
  endif()
endif()
