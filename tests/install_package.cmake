# cmake --install into a scratch prefix, then an outside project (tests/install_consumer) built
# against it twice: with find_package(castaway CONFIG), and with pkg-config alone. Neither the
# installed files nor the consumer's build may name castaway's source or build tree.
# -DBUILD=<castaway build tree> -DSRC=<castaway source tree> -DWORK=<scratch folder>
file(REMOVE_RECURSE ${WORK})
set(prefix ${WORK}/prefix)
# Where castaway's own files lie (WORK may lie inside the build tree).
set(trees ${BUILD}/src ${BUILD}/generated ${BUILD}/CMakeFiles ${SRC}/include ${SRC}/src ${SRC}/cmake ${SRC}/apps)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix}
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc}): ${err}")
endif()

# What the install put in place.
foreach(path bin/castaway include/castaway/core/mission.hpp include/castaway/scenario/scenario.hpp
             include/castaway/report/report.hpp include/castaway/geo/local_frame.hpp
             lib/libcastaway_core.a lib/libcastaway_geo.a lib/libcastaway_scenario.a lib/libcastaway_report.a
             lib/cmake/castaway/castawayConfig.cmake lib/cmake/castaway/castawayConfigVersion.cmake
             lib/cmake/castaway/castawayTargets.cmake lib/pkgconfig/castaway.pc)
  if(NOT EXISTS ${prefix}/${path})
    message(FATAL_ERROR "cmake --install did not install ${path}")
  endif()
endforeach()
execute_process(COMMAND ${prefix}/bin/castaway --version RESULT_VARIABLE rc OUTPUT_VARIABLE version)
if(NOT rc EQUAL 0 OR NOT version MATCHES "castaway [0-9]+\\.[0-9]+\\.[0-9]+")
  message(FATAL_ERROR "the installed castaway --version: ${rc} '${version}'")
endif()

# No path of the source or build tree in a text file of the installed tree.
file(GLOB_RECURSE installed LIST_DIRECTORIES false ${prefix}/lib/cmake/* ${prefix}/lib/pkgconfig/*
     ${prefix}/include/*)
foreach(file IN LISTS installed)
  file(READ ${file} text)
  foreach(tree IN LISTS trees)
    string(FIND "${text}" "${tree}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${file} names ${tree}")
    endif()
  endforeach()
endforeach()

# The outside project through the CMake package.
set(consumer ${WORK}/consumer)
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SRC}/tests/install_consumer -B ${consumer} -G Ninja
                        -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the outside project failed (${rc}): ${out} ${err}")
endif()
if(NOT out MATCHES "castaway 0\\.1\\.[0-9]+ from ${prefix}/lib/cmake/castaway")
  message(FATAL_ERROR "the outside project found another castaway: ${out}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${consumer} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the outside project failed (${rc}): ${out} ${err}")
endif()
file(READ ${consumer}/build.ninja ninja)
foreach(tree IN LISTS trees)
  string(FIND "${ninja}" "${tree}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "the outside project's build names ${tree}")
  endif()
endforeach()
foreach(program consumer_scenario consumer_core)
  execute_process(COMMAND ${consumer}/${program} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${program} failed (${rc}): ${out} ${err}")
  endif()
  message(STATUS "${program}: ${out}")
endforeach()

# The same program through pkg-config alone.
find_program(PKG_CONFIG pkg-config REQUIRED)
find_program(CXX NAMES c++ g++ REQUIRED)
set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
execute_process(COMMAND ${PKG_CONFIG} --modversion castaway RESULT_VARIABLE rc OUTPUT_VARIABLE pc_version
                OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0 OR NOT pc_version MATCHES "^0\\.1\\.[0-9]+$")
  message(FATAL_ERROR "pkg-config --modversion castaway: ${rc} '${pc_version}'")
endif()
execute_process(COMMAND ${PKG_CONFIG} --cflags --libs castaway RESULT_VARIABLE rc OUTPUT_VARIABLE flags
                ERROR_VARIABLE err OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pkg-config --cflags --libs castaway failed: ${err}")
endif()
if(NOT flags MATCHES "-I${prefix}/lib/pkgconfig/\\.\\./\\.\\./include")
  message(FATAL_ERROR "pkg-config gives another include folder: ${flags}")
endif()
separate_arguments(flags UNIX_COMMAND "${flags}")
execute_process(COMMAND ${CXX} -std=c++20 -O1 ${SRC}/tests/install_consumer/core.cpp -o ${WORK}/pc_core ${flags}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building with pkg-config's flags failed (${rc}): ${flags}: ${err}")
endif()
execute_process(COMMAND ${WORK}/pc_core RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the program built with pkg-config failed (${rc}): ${out} ${err}")
endif()
