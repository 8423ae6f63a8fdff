# make deb: one Debian package, castaway_<version>_<arch>.deb, of what cmake --install puts in
# place under /usr (the command, the libraries, their headers, the CMake package, castaway.pc, the
# Python module).
# Its dependencies: the shared libraries the castaway command loads (dpkg-shlibdeps), the font
# its figures are drawn with, and the development packages a program linking the static
# libraries needs.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME castaway)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Bayesian search planning for a lost target")
# The long description (after the summary), one line of the control file a line here.
string(JOIN "\n" CPACK_DEBIAN_PACKAGE_DESCRIPTION
       "castaway decides where an aircraft with a radar should fly so that a lost"
       "target (a life raft, static or drifting) is found with the highest"
       "probability in the time available, or soonest: the method of Bourgault,"
       "Furukawa and Durrant-Whyte (2003), and beyond it."
       "."
       "The package holds the castaway command, the C++20 libraries (static) with"
       "their headers, a CMake package (find_package(castaway)), castaway.pc and"
       "the Python module (import castaway).")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# A placeholder: no mailing list exists yet (.invalid is reserved for addresses that are not).
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "castaway developers <castaway@example.invalid>")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "nlohmann-json3-dev, libyaml-cpp-dev, libnlopt-dev, libnlopt-cxx-dev, libfftw3-dev, libcairo2-dev, "
    "libgeographiclib-dev, libnetcdf-dev, pkg-config, fonts-dejavu-core, python3-numpy")
string(REPLACE ";" "" CPACK_DEBIAN_PACKAGE_DEPENDS "${CPACK_DEBIAN_PACKAGE_DEPENDS}")
# The Python module is built for one minor version of CPython (its ABI): the python3 of that
# version, as dh_python3 would say it.
if(Python3_VERSION_MAJOR AND Python3_VERSION_MINOR)
  math(EXPR castaway_next_python_minor "${Python3_VERSION_MINOR} + 1")
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS
         ", python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}~),"
         " python3 (<< ${Python3_VERSION_MAJOR}.${castaway_next_python_minor})")
else()
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", python3")
endif()
# castaway.plot imports matplotlib when it draws; castaway.to_dataset imports xarray when called.
# xarray is only suggested: its own recommendations (dask, numba, GDAL, ...) add about 220 packages
# and 1 GB to a default install (docs/packaging.md), for one conversion.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-matplotlib")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "python3-xarray")
include(CPack)
