# make deb's package, built by CPack from this build tree, installed with dpkg into a scratch root
# (its own dpkg database), and used from there: the castaway command flies the paper's scenario,
# the Python module imports from it, and the outside project (tests/install_consumer) builds
# against its /usr with the CMake package. apt-get checks, without installing, that Debian 12 can satisfy its dependencies.
# -DBUILD=<castaway build tree> -DSRC=<castaway source tree> -DWORK=<scratch folder>
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND cpack --config ${BUILD}/CPackConfig.cmake -B ${WORK}/deb
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cpack failed (${rc}): ${out} ${err}")
endif()
file(GLOB debs ${WORK}/deb/castaway_*_*.deb)
list(LENGTH debs count)
if(NOT count EQUAL 1)
  message(FATAL_ERROR "cpack made ${count} packages: ${debs}")
endif()
execute_process(COMMAND dpkg-deb --field ${debs} Package Version Depends OUTPUT_VARIABLE control
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "dpkg-deb --field ${debs} failed")
endif()
# The runtime libraries come from dpkg-shlibdeps, the development packages from the package's list.
foreach(needed "Package: castaway" "libyaml-cpp0.7 " "libnetcdf19 " "libcairo2 " "libstdc\\+\\+6 "
               "nlohmann-json3-dev" "libnetcdf-dev" "fonts-dejavu-core")
  if(NOT control MATCHES "${needed}")
    message(FATAL_ERROR "the package's control file lacks '${needed}':\n${control}")
  endif()
endforeach()

# Installed with dpkg into a root of its own.
set(root ${WORK}/root)
file(MAKE_DIRECTORY ${root}/var/lib/dpkg/info ${root}/var/lib/dpkg/updates)
file(TOUCH ${root}/var/lib/dpkg/status)
execute_process(COMMAND dpkg --root=${root} --log=${WORK}/dpkg.log --force-depends --force-not-root
                        --force-script-chrootless -i ${debs}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "dpkg --root ${root} -i failed (${rc}): ${out} ${err}")
endif()
execute_process(COMMAND dpkg --root=${root} --listfiles castaway OUTPUT_VARIABLE files RESULT_VARIABLE rc)
foreach(path /usr/bin/castaway /usr/include/castaway/core/mission.hpp /usr/lib/libcastaway_core.a
             /usr/lib/cmake/castaway/castawayConfig.cmake /usr/lib/pkgconfig/castaway.pc
             /usr/lib/python3/dist-packages/castaway/__init__.py)
  if(NOT rc EQUAL 0 OR NOT files MATCHES "${path}\n" OR NOT EXISTS ${root}${path})
    message(FATAL_ERROR "dpkg did not install ${path} into ${root}")
  endif()
endforeach()

# The command from the scratch root: the paper's scenario, with its outputs.
execute_process(COMMAND ${root}/usr/bin/castaway run --out ${WORK}/out --quiet RESULT_VARIABLE rc
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${WORK}/out/summary.json)
  message(FATAL_ERROR "${root}/usr/bin/castaway run failed (${rc}): ${err}")
endif()
file(READ ${WORK}/out/summary.json summary)
string(JSON pod GET "${summary}" result final_cumulative_pod)
if(pod LESS 0.92 OR pod GREATER 0.93)
  message(FATAL_ERROR "the installed castaway gave P_300 = ${pod}, not the paper's reproduction 0.925")
endif()

# The Python module from the scratch root, with Debian's python3.
execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${root}/usr/lib/python3/dist-packages
                        /usr/bin/python3 -c "import castaway; print(castaway.__file__); print(float(castaway.run(castaway.paper_scenario()).cumulative_pod[-1]))"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "^${root}/usr/lib/python3/dist-packages/castaway/__init__.py\n0\\.92")
  message(FATAL_ERROR "python3 -c 'import castaway' from ${root} failed (${rc}): ${out} ${err}")
endif()

# The outside project against the package's /usr.
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SRC}/tests/install_consumer -B ${WORK}/consumer -G Ninja
                        -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${root}/usr
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "from ${root}/usr/lib/cmake/castaway")
  message(FATAL_ERROR "configuring the outside project against ${root}/usr failed (${rc}): ${out} ${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK}/consumer RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the outside project against ${root}/usr failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${WORK}/consumer/consumer_core RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the outside project built against ${root}/usr failed (${rc}): ${out}")
endif()

# Debian 12 can satisfy every dependency (apt-get install ./castaway_*.deb, simulated).
find_program(APT_GET apt-get)
if(APT_GET)
  execute_process(COMMAND ${APT_GET} install --simulate --no-install-recommends ${debs}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "Inst castaway")
    message(FATAL_ERROR "apt-get install --simulate ${debs} failed (${rc}): ${out} ${err}")
  endif()
endif()
