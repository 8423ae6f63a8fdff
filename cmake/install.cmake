# cmake --install: the libraries, their headers, the castaway command, a CMake package
# (find_package(castaway CONFIG): castaway::castaway, castaway::core, castaway::geo,
# castaway::scenario, castaway::report; a version file) and a pkg-config file (castaway.pc).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(castaway_layers castaway_core castaway_geo castaway_scenario castaway_report castaway_console)
foreach(layer IN LISTS castaway_layers)
  string(REPLACE "castaway_" "" name ${layer})
  set_target_properties(${layer} PROPERTIES EXPORT_NAME ${name})
endforeach()
install(TARGETS ${castaway_layers} castaway EXPORT castawayTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/castaway DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS castaway_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(castaway_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/castaway)
install(EXPORT castawayTargets NAMESPACE castaway:: DESTINATION ${castaway_cmake_dir})
if(BUILD_SHARED_LIBS)
  set(CASTAWAY_SHARED_LIBS ON)
else()
  set(CASTAWAY_SHARED_LIBS OFF)
endif()
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/castawayConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/castawayConfig.cmake
                              INSTALL_DESTINATION ${castaway_cmake_dir})
# 0.x: a minor version may change the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/castawayConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/castawayConfig.cmake ${PROJECT_BINARY_DIR}/castawayConfigVersion.cmake
        DESTINATION ${castaway_cmake_dir})
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  message(FATAL_ERROR "castaway.pc: CMAKE_INSTALL_LIBDIR and CMAKE_INSTALL_INCLUDEDIR must be relative to the prefix")
endif()
file(RELATIVE_PATH CASTAWAY_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
string(REGEX REPLACE "/$" "" CASTAWAY_PC_TO_PREFIX "${CASTAWAY_PC_TO_PREFIX}")
# Static libraries (the default) need their dependencies on every link line, shared ones only
# with --static.
set(castaway_pc_dependencies "yaml-cpp nlopt fftw3 geographiclib netcdf cairo")
if(CASTAWAY_SHARED_LIBS)
  set(CASTAWAY_PC_REQUIRES "nlohmann_json")
  set(CASTAWAY_PC_REQUIRES_PRIVATE "${castaway_pc_dependencies}")
  set(CASTAWAY_PC_LIBS_PRIVATE "-pthread")
else()
  set(CASTAWAY_PC_REQUIRES "nlohmann_json ${castaway_pc_dependencies}")
  set(CASTAWAY_PC_LIBS "-pthread")
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/castaway.pc.in ${PROJECT_BINARY_DIR}/castaway.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/castaway.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
