find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(castaway_tests
  test_grid_prior.cpp
  test_sensor.cpp
  test_definite_range_sensor.cpp
  test_vehicle.cpp
  test_filter.cpp
  test_monte_carlo.cpp
  test_planner.cpp
  test_paper.cpp
  test_kernel.cpp
  test_predict.cpp
  test_evaluation.cpp
  test_patterns.cpp
  test_team.cpp
  test_team_planning.cpp
  test_compare.cpp
  test_report.cpp
  test_output.cpp
  test_extremes.cpp
  test_yaml_reader.cpp
  test_scenario.cpp
  test_figures.cpp
  test_leeway.cpp
  test_leeway_drift.cpp
  test_area.cpp
  test_scenario_fields.cpp
  test_regions.cpp
  test_routes.cpp
  test_netcdf_map.cpp
  test_geo_outputs.cpp
  test_filter_blocks.cpp
  test_window_paths.cpp
  test_convolution_paths.cpp
)
target_link_libraries(castaway_tests PRIVATE castaway::castaway castaway_warnings GTest::gtest_main PkgConfig::CAIRO
                      yaml-cpp)
# Bad field files are written by the tests as CDL text and turned into NetCDF by ncgen (Debian's
# netcdf-bin, which `make deps` installs).
find_program(CASTAWAY_NCGEN ncgen)
if(NOT CASTAWAY_NCGEN)
  message(FATAL_ERROR "ncgen not found: the tests write their NetCDF files with it (apt-get install netcdf-bin)")
endif()
target_compile_definitions(castaway_tests PRIVATE CASTAWAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           CASTAWAY_NCGEN="${CASTAWAY_NCGEN}"
                           CASTAWAY_FIELD_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/scenario_field_files")
# The scenario layer's internal YAML unit is tested on its own (test_yaml_reader.cpp).
target_include_directories(castaway_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/scenario)
gtest_discover_tests(castaway_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The core library alone: a search built in code, flown and evaluated, linking castaway::core only.
add_executable(castaway_core_tests test_core_only.cpp test_rollout_gradient.cpp test_mission_steps.cpp test_mission_inputs.cpp)
target_link_libraries(castaway_core_tests PRIVATE castaway::core castaway_warnings GTest::gtest_main)
gtest_discover_tests(castaway_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
add_test(NAME core.links_no_file_format
         COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:castaway_core_tests> -DSRC=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/core_link_line.cmake)

# The search console's search without the network: operator inputs, their log and its replay.
add_executable(castaway_console_tests test_live_search.cpp)
target_link_libraries(castaway_console_tests PRIVATE castaway::console castaway_warnings GTest::gtest_main)
target_compile_definitions(castaway_console_tests PRIVATE CASTAWAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(castaway_console_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The geography layer: local frame, UTC times, NetCDF wind and current fields (the AROME forecast of
# ../shared/data/met and small CF files the tests write with the netCDF C library), GeoJSON polygons.
add_executable(castaway_geo_tests test_geo_frame.cpp test_fields.cpp test_leeway_fields.cpp test_geojson.cpp)
target_link_libraries(castaway_geo_tests PRIVATE castaway::geo castaway_warnings GTest::gtest_main
                      PkgConfig::GEOGRAPHICLIB PkgConfig::NETCDF)
target_compile_definitions(castaway_geo_tests PRIVATE CASTAWAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           CASTAWAY_GEO_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/geo_test_files")
gtest_discover_tests(castaway_geo_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# cmake --install into a scratch prefix and an outside project built against it, with the CMake
# package and with pkg-config (not in the sanitizer builds: the outside project has no sanitizer).
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME package.install_and_build_an_outside_project
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSRC=${PROJECT_SOURCE_DIR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_package -P ${CMAKE_CURRENT_SOURCE_DIR}/install_package.cmake)
  # make deb's package (CPack), installed with dpkg into a scratch root and used from there.
  add_test(NAME package.deb_installs_into_a_scratch_root_and_runs
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSRC=${PROJECT_SOURCE_DIR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/deb_package -P ${CMAKE_CURRENT_SOURCE_DIR}/deb_package.cmake)
endif()

# The command line, end to end: exit status and the files it writes (or must not write).
add_test(NAME cli.bad_scenario_exits_2_and_writes_nothing
         COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:castaway_cli> -DSRC=${PROJECT_SOURCE_DIR}
                 -DNCGEN=${CASTAWAY_NCGEN} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_bad
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_scenario.cmake)
add_test(NAME cli.paper_run_writes_outputs
         COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:castaway_cli> -DSRC=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_run -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_paper_run.cmake)
# The geographic examples' files read back by independent readers (Debian's /usr/bin/python3 with
# python3-gdal, python3-netcdf4, python3-xarray and python3-shapely, which `make deps` installs).
set(CASTAWAY_PYTHON /usr/bin/python3)
execute_process(COMMAND ${CASTAWAY_PYTHON} -c "import netCDF4, xarray, shapely.vectorized, osgeo.ogr"
                RESULT_VARIABLE castaway_python_rc ERROR_QUIET OUTPUT_QUIET)
if(NOT castaway_python_rc EQUAL 0)
  message(FATAL_ERROR "${CASTAWAY_PYTHON} lacks the readers the tests check the output files with "
                      "(apt-get install python3-gdal python3-netcdf4 python3-xarray python3-shapely)")
endif()
add_test(NAME cli.geographic_examples_write_files_independent_readers_accept
         COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:castaway_cli> -DSRC=${PROJECT_SOURCE_DIR}
                 -DPYTHON=${CASTAWAY_PYTHON} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_geo
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_geo_outputs.cmake)
add_test(NAME cli.leeway_arome_examples_run_evaluate_compare
         COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:castaway_cli> -DSRC=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_leeway -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_leeway_run.cmake)

# castaway evaluate under MPI: two ranks give the single-process result exactly.
if(CASTAWAY_WITH_MPI)
  add_test(NAME cli.evaluate_mpi_two_ranks_equal_one_process
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:castaway_cli> -DSRC=${PROJECT_SOURCE_DIR}
                   -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_mpi
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_evaluate_mpi.cmake)
  # OpenMPI refuses root unless told; CI and these machines run as root.
  set_tests_properties(cli.evaluate_mpi_two_ranks_equal_one_process PROPERTIES
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1" RUN_SERIAL TRUE)
endif()

# The command line as an attacker and a careless user would use it (tests/cli_hardening.sh).
set(hardening_cases names_are_labels bad_names force_replaces_only_castaway_folders planted_links_are_not_followed
    one_writer_at_a_time failed_writes_keep_the_previous_results tables_escape_names command_line_errors_exit_2
    refused_scenarios_exit_2 allow_long_run_goes_ahead sigint_stops_within_a_second)
# Address-space limits and AddressSanitizer's shadow memory do not mix.
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize=address")
  list(APPEND hardening_cases memory_limits_of_the_process)
endif()
if(NOT CASTAWAY_WITH_MPI)
  list(APPEND hardening_cases mpirun_without_mpi)
endif()
foreach(case IN LISTS hardening_cases)
  add_test(NAME cli.hardening.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_hardening.sh $<TARGET_FILE:castaway_cli> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/hardening/${case} ${case})
endforeach()
set_tests_properties(cli.hardening.sigint_stops_within_a_second PROPERTIES RUN_SERIAL TRUE)
if(CASTAWAY_WITH_MPI)
  add_test(NAME cli.hardening.mpi_failure_on_one_rank_ends_all
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_hardening.sh $<TARGET_FILE:castaway_cli> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/hardening/mpi_failure mpi_failure_on_one_rank_ends_all ${MPIEXEC_EXECUTABLE})
  set_tests_properties(cli.hardening.mpi_failure_on_one_rank_ends_all PROPERTIES
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1" RUN_SERIAL TRUE)
endif()

# The search console (castaway serve) end to end, with Node.js: the page's own unit tests, the page
# in headless Chromium (Debian's, driven by playwright-core), and the HTTP interface under bad
# requests, a crash and a restart, and a load of 50 watching pages and 10 senders (serial: it
# measures latency). The load test is left out of instrumented builds, whose timing it is not.
if(CASTAWAY_CONSOLE_BUILT)
  add_test(NAME console.unit COMMAND ${CASTAWAY_NODE} --test ${PROJECT_SOURCE_DIR}/console/tests/unit.test.mjs)
  find_program(CASTAWAY_CHROMIUM chromium)
  if(CASTAWAY_CHROMIUM AND EXISTS ${PROJECT_SOURCE_DIR}/console/node_modules/playwright-core/package.json)
    add_test(NAME console.browser COMMAND ${CASTAWAY_NODE} ${PROJECT_SOURCE_DIR}/console/tests/browser.mjs)
    set_tests_properties(console.browser PROPERTIES
      ENVIRONMENT "CASTAWAY=$<TARGET_FILE:castaway_cli>;CHROMIUM=${CASTAWAY_CHROMIUM};SCENARIO=${PROJECT_SOURCE_DIR}/examples/raft-arome-leeway-team.yaml;ARTEFACTS=${PROJECT_BINARY_DIR}/console-artefacts"
      TIMEOUT 300 RUN_SERIAL TRUE)
  else()
    message(STATUS "castaway: console.browser needs chromium and console/node_modules/playwright-core")
  endif()
endif()
