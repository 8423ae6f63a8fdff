# castaway::core: grids, beliefs, priors, sensors, vehicles, target motion and prediction, the
# filter, the planners, missions and their Monte Carlo evaluation. No file formats.
add_library(castaway_core
  core/grid.cpp
  core/belief.cpp
  core/prior.cpp
  core/sensor.cpp
  core/window_kernels.cpp
  core/vehicle.cpp
  core/filter.cpp
  core/objective.cpp
  core/rollout_gradient.cpp
  core/planner.cpp
  core/greedy_planner.cpp
  core/piecewise_constant_planner.cpp
  core/patterns.cpp
  core/convolution.cpp
  core/definite_range_sensor.cpp
  core/kernel.cpp
  core/motion.cpp
  core/searcher.cpp
  core/termination.cpp
  core/predict.cpp
  core/mission.cpp
  core/team_beliefs.cpp
  core/evaluation.cpp
  core/leeway.cpp
  core/leeway_drift.cpp
  core/field.cpp
  core/area.cpp
  core/regions.cpp
)
add_library(castaway::core ALIAS castaway_core)
# The window loops' AVX2 and AVX-512 functions (GCC target attributes): no multiply and add may fuse
# into an FMA there, so that every path rounds each cell's arithmetic as the generic one does; a
# file of its own, outside the unity batches, so that the option reaches it alone.
# The same for the convolution's rows (convolution.cpp).
set_source_files_properties(core/window_kernels.cpp core/convolution.cpp PROPERTIES COMPILE_OPTIONS
                            "-ffp-contract=off" SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(castaway_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(castaway_core PRIVATE $<BUILD_INTERFACE:castaway_warnings> NLopt::nlopt PkgConfig::FFTW Threads::Threads)
# The leeway table (data/leeway-classes.csv), embedded in the library and parsed on first use
# (leeway_classes()). The raw string's delimiter must not occur in the file.
file(READ ${PROJECT_SOURCE_DIR}/data/leeway-classes.csv CASTAWAY_LEEWAY_CLASSES)
string(FIND "${CASTAWAY_LEEWAY_CLASSES}" ")castaway_csv" castaway_leeway_delimiter)
if(NOT castaway_leeway_delimiter EQUAL -1)
  message(FATAL_ERROR "data/leeway-classes.csv contains the raw string delimiter )castaway_csv")
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/leeway_classes.hpp.in
               ${PROJECT_BINARY_DIR}/generated/castaway/leeway_classes.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/leeway-classes.csv)
target_include_directories(castaway_core PRIVATE ${PROJECT_BINARY_DIR}/generated)

# castaway::geo: positions on the Earth in a local metric frame (GeographicLib), UTC times, wind
# and current fields read from CF NetCDF files (the netCDF C library), and polygons read from
# GeoJSON (nlohmann-json).
add_library(castaway_geo
  geo/local_frame.cpp
  geo/utc_time.cpp
  geo/netcdf_field.cpp
  geo/geojson.cpp
)
add_library(castaway::geo ALIAS castaway_geo)
target_link_libraries(castaway_geo PUBLIC castaway_core
                      PRIVATE $<BUILD_INTERFACE:castaway_warnings> PkgConfig::GEOGRAPHICLIB PkgConfig::NETCDF
                              nlohmann_json::nlohmann_json)

# castaway::scenario: the scenario format (docs/scenario.md), its table of keys, the estimates of
# a search's memory and time, and the comparison of planners over scenarios.
add_library(castaway_scenario
  scenario/scenario.cpp
  scenario/scenario_file.cpp
  scenario/yaml_reader.cpp
  scenario/sections_models.cpp
  scenario/sections_sensors.cpp
  scenario/sections_planning.cpp
  scenario/sections_areas.cpp
  scenario/scenario_keys.cpp
  scenario/resources.cpp
  scenario/compare.cpp
  scenario/operator_input.cpp
)
add_library(castaway::scenario ALIAS castaway_scenario)
target_link_libraries(castaway_scenario PUBLIC castaway_core castaway_geo PRIVATE $<BUILD_INTERFACE:castaway_warnings> yaml-cpp
                      nlohmann_json::nlohmann_json)
# The paper's scenario, embedded in the library (paper_scenario_text()).
file(READ ${PROJECT_SOURCE_DIR}/examples/paper-static-greedy.yaml CASTAWAY_PAPER_SCENARIO)
configure_file(${PROJECT_SOURCE_DIR}/cmake/paper_scenario.hpp.in
               ${PROJECT_BINARY_DIR}/generated/castaway/paper_scenario.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/paper-static-greedy.yaml)
target_include_directories(castaway_scenario PRIVATE ${PROJECT_BINARY_DIR}/generated)

# castaway::report: summaries (JSON), trajectories (CSV), figures (PNG) with their graticule,
# comparison tables, the probability map over time as CF NetCDF (the netCDF C library) and as a KML
# overlay's image, and the output folders they are written to.
add_library(castaway_report
  report/report.cpp
  report/output.cpp
  report/figures.cpp
  report/geo_outputs.cpp
  report/routes.cpp
  report/graticule.cpp
  report/overlay.cpp
  report/netcdf_map.cpp
)
add_library(castaway::report ALIAS castaway_report)
target_compile_definitions(castaway_report PRIVATE CASTAWAY_VERSION="${PROJECT_VERSION}")
target_link_libraries(castaway_report PUBLIC castaway_scenario nlohmann_json::nlohmann_json
                      PRIVATE $<BUILD_INTERFACE:castaway_warnings> PkgConfig::CAIRO PkgConfig::NETCDF)

# The search run live with its coordinator in the loop (castaway serve's search, without the network):
# the mission stepped with the operator's inputs, their log, and the console's views.
add_library(castaway_console
  console/live_search.cpp
)
add_library(castaway::console ALIAS castaway_console)
target_link_libraries(castaway_console PUBLIC castaway_report PRIVATE $<BUILD_INTERFACE:castaway_warnings>)

add_library(castaway INTERFACE)
add_library(castaway::castaway ALIAS castaway)
target_link_libraries(castaway INTERFACE castaway_core castaway_geo castaway_scenario castaway_report castaway_console)
