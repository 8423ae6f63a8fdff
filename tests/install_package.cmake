# cmake --install into a scratch prefix, then an outside project (tests/install_consumer) built
# against it twice: with find_package(castaway CONFIG), and with pkg-config alone. Neither the
# installed files nor the consumer's build may name castaway's source or build tree.
# -DBUILD=<castaway build tree> -DSRC=<castaway source tree> -DWORK=<scratch folder>
include(${CMAKE_CURRENT_LIST_DIR}/package_checks.cmake)
file(REMOVE_RECURSE ${WORK})
set(prefix ${WORK}/prefix)
# Where castaway's own files lie (WORK may lie inside the build tree).
set(trees ${BUILD}/src ${BUILD}/generated ${BUILD}/CMakeFiles ${SRC}/include ${SRC}/src ${SRC}/cmake ${SRC}/apps)
run_checked("cmake --install" out ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix})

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
run_checked("the installed castaway --version" version ${prefix}/bin/castaway --version)
if(NOT version MATCHES "castaway [0-9]+\\.[0-9]+\\.[0-9]+")
  message(FATAL_ERROR "the installed castaway --version says '${version}'")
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
build_consumer(${prefix} ${WORK}/consumer "${trees}")

# The same program through pkg-config alone.
find_program(PKG_CONFIG pkg-config REQUIRED)
find_program(CXX NAMES c++ g++ REQUIRED)
set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
run_checked("pkg-config --modversion castaway" pc_version ${PKG_CONFIG} --modversion castaway)
if(NOT pc_version MATCHES "^0\\.1\\.[0-9]+\n$")
  message(FATAL_ERROR "pkg-config --modversion castaway says '${pc_version}'")
endif()
run_checked("pkg-config --cflags --libs castaway" flags ${PKG_CONFIG} --cflags --libs castaway)
string(STRIP "${flags}" flags)
if(NOT flags MATCHES "-I${prefix}/lib/pkgconfig/\\.\\./\\.\\./include")
  message(FATAL_ERROR "pkg-config gives another include folder: ${flags}")
endif()
separate_arguments(flags UNIX_COMMAND "${flags}")
run_checked("building with pkg-config's flags (${flags})" out ${CXX} -std=c++20 -O1
            ${SRC}/tests/install_consumer/core.cpp -o ${WORK}/pc_core ${flags})
run_checked("the program built with pkg-config" out ${WORK}/pc_core)
