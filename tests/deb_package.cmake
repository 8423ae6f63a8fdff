# make deb's package, built by CPack from this build tree, installed with dpkg into a scratch root
# (its own dpkg database), and used from there: the castaway command flies the paper's scenario,
# the Python module imports from it, and the outside project (tests/install_consumer) builds
# against its /usr with the CMake package. apt-get checks, without installing, that Debian 12 can
# satisfy its dependencies.
# -DBUILD=<castaway build tree> -DSRC=<castaway source tree> -DWORK=<scratch folder>
include(${CMAKE_CURRENT_LIST_DIR}/package_checks.cmake)
file(REMOVE_RECURSE ${WORK})
run_checked("cpack" out cpack --config ${BUILD}/CPackConfig.cmake -B ${WORK}/deb)
file(GLOB debs ${WORK}/deb/castaway_*_*.deb)
list(LENGTH debs count)
if(NOT count EQUAL 1)
  message(FATAL_ERROR "cpack made ${count} packages: ${debs}")
endif()
run_checked("dpkg-deb --field ${debs}" control dpkg-deb --field ${debs} Package Version Depends)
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
run_checked("dpkg --root ${root} -i" out dpkg --root=${root} --log=${WORK}/dpkg.log --force-depends
            --force-not-root --force-script-chrootless -i ${debs})
run_checked("dpkg --root ${root} --listfiles castaway" files dpkg --root=${root} --listfiles castaway)
foreach(path /usr/bin/castaway /usr/include/castaway/core/mission.hpp /usr/lib/libcastaway_core.a
             /usr/lib/cmake/castaway/castawayConfig.cmake /usr/lib/pkgconfig/castaway.pc
             /usr/lib/python3/dist-packages/castaway/__init__.py)
  if(NOT files MATCHES "${path}\n" OR NOT EXISTS ${root}${path})
    message(FATAL_ERROR "dpkg did not install ${path} into ${root}")
  endif()
endforeach()

# The command from the scratch root: the paper's scenario, with its outputs.
run_checked("${root}/usr/bin/castaway run" out ${root}/usr/bin/castaway run --out ${WORK}/out --quiet)
file(READ ${WORK}/out/summary.json summary)
string(JSON pod GET "${summary}" result final_cumulative_pod)
if(pod LESS 0.92 OR pod GREATER 0.93)
  message(FATAL_ERROR "the installed castaway gave P_300 = ${pod}, not the paper's reproduction 0.925")
endif()

# The Python module from the scratch root, with Debian's python3 (lines, not semicolons: a CMake
# list would split them).
run_checked("python3 -c 'import castaway' from ${root}" out ${CMAKE_COMMAND} -E env
            PYTHONPATH=${root}/usr/lib/python3/dist-packages /usr/bin/python3 -c
            "import castaway\nprint(castaway.__file__)\nprint(float(castaway.run(castaway.paper_scenario()).cumulative_pod[-1]))")
if(NOT out MATCHES "^${root}/usr/lib/python3/dist-packages/castaway/__init__.py\n0\\.92")
  message(FATAL_ERROR "python3 -c 'import castaway' from ${root} gave: ${out}")
endif()

# The outside project against the package's /usr.
build_consumer(${root}/usr ${WORK}/consumer "${BUILD}/src;${SRC}/include")

# Debian 12 can satisfy every dependency (apt-get install ./castaway_*.deb, simulated).
find_program(APT_GET apt-get)
if(APT_GET)
  run_checked("apt-get install --simulate ${debs}" out ${APT_GET} install --simulate --no-install-recommends
              ${debs})
  if(NOT out MATCHES "Inst castaway")
    message(FATAL_ERROR "apt-get install --simulate ${debs} would not install castaway: ${out}")
  endif()
endif()
