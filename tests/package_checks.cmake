# Helpers of the package tests (install_package.cmake, deb_package.cmake).

# run_checked(<what> <output-variable> <command> [<argument>...]): runs the command; unless it
# exits 0 the test fails, naming <what> with the command's output. The variable gets its standard
# output. An argument holding a semicolon is split there (a CMake list).
function(run_checked what output)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}): ${out} ${err}")
  endif()
  set(${output} "${out}" PARENT_SCOPE)
endfunction()

# build_consumer(<prefix> <folder> <forbidden paths>): configures tests/install_consumer in
# <folder> against the castaway installed under <prefix> (its CMake package), checks it found that
# one, builds it, checks that its build names none of the forbidden paths (castaway's own trees),
# and runs its programs.
function(build_consumer prefix folder forbidden)
  run_checked("configuring the outside project against ${prefix}" out ${CMAKE_COMMAND}
              -S ${SRC}/tests/install_consumer -B ${folder} -G Ninja -DCMAKE_BUILD_TYPE=Release
              -DCMAKE_PREFIX_PATH=${prefix})
  if(NOT out MATCHES "castaway 0\\.1\\.[0-9]+ from ${prefix}/lib/cmake/castaway")
    message(FATAL_ERROR "the outside project found another castaway than ${prefix}'s: ${out}")
  endif()
  run_checked("building the outside project against ${prefix}" out ${CMAKE_COMMAND} --build ${folder})
  file(READ ${folder}/build.ninja ninja)
  foreach(tree IN LISTS forbidden)
    string(FIND "${ninja}" "${tree}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "the outside project's build names ${tree}")
    endif()
  endforeach()
  foreach(program consumer_scenario consumer_core)
    run_checked("${program} (built against ${prefix})" out ${folder}/${program})
    message(STATUS "${program}: ${out}")
  endforeach()
endfunction()
