find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(castaway_tests
  test_grid_prior.cpp
  test_sensor.cpp
  test_vehicle.cpp
  test_filter.cpp
  test_monte_carlo.cpp
  test_planner.cpp
  test_paper.cpp
  test_kernel.cpp
  test_predict.cpp
  test_evaluation.cpp
  test_patterns.cpp
  test_compare.cpp
  test_report.cpp
  test_scenario.cpp
  test_figures.cpp
)
target_link_libraries(castaway_tests PRIVATE castaway::castaway castaway_warnings GTest::gtest_main PkgConfig::CAIRO)
target_compile_definitions(castaway_tests PRIVATE CASTAWAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(castaway_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The command line, end to end: exit status and the files it writes (or must not write).
add_test(NAME cli.bad_scenario_exits_2_and_writes_nothing
         COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:castaway_cli> -DSRC=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_bad -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_scenario.cmake)
add_test(NAME cli.paper_run_writes_outputs
         COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:castaway_cli> -DSRC=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_run -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_paper_run.cmake)
add_test(NAME cli.sigint_stops_within_a_second_with_a_partial_result
         COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:castaway_cli> -DSRC=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_interrupt -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_interrupt.cmake)
set_tests_properties(cli.sigint_stops_within_a_second_with_a_partial_result PROPERTIES RUN_SERIAL TRUE)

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
