# Issue 13's acceptance: every geographic example, flown in full by `castaway run`, writes the files
# a search team loads (search.geojson, search.kml with its overlays, probability.nc, each aircraft's
# .plan and .waypoints), and independent readers accept them (check_geo_outputs.py: GDAL/OGR for
# GeoJSON and KML, GEOS validity and RFC 7946 ring orientation, netCDF4 and xarray for the map, the
# probability inside each region against the map within 0.5 % of its level, and check_routes.py's
# strict reading of the route files against the planned track, with the route's P loss at most 0.005).
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(arome ${SRC}/../shared/data/met/arome-metcoop-20160114-subset.nc)
file(COPY ${SRC}/examples/coast-61n-5e.geojson DESTINATION ${WORK})
set(files search.geojson search.kml probability.nc summary.json trajectory.csv)
foreach(example raft-geo-point raft-geo-line raft-coast-nofly raft-arome-leeway raft-arome-leeway-team
                raft-arome-coast-team)
  file(READ ${SRC}/examples/${example}.yaml text)
  # The copy lives elsewhere: its forecast by its absolute path.
  string(REGEX REPLACE "file: [^\n]*arome-metcoop-20160114-subset.nc" "file: ${arome}" text "${text}")
  file(WRITE ${WORK}/${example}.yaml "${text}")
  execute_process(COMMAND ${CLI} run ${WORK}/${example}.yaml --out ${WORK}/${example} --quiet
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "castaway run ${example} failed (${rc}): ${err}")
  endif()
  foreach(f IN LISTS files)
    if(NOT EXISTS ${WORK}/${example}/${f})
      message(FATAL_ERROR "castaway run ${example} wrote no ${f}")
    endif()
  endforeach()
  file(GLOB plans ${WORK}/${example}/route_*.plan)
  file(GLOB lists ${WORK}/${example}/route_*.waypoints)
  file(GLOB overlays ${WORK}/${example}/overlay_t*s.png)
  if(NOT plans OR NOT lists OR NOT overlays)
    message(FATAL_ERROR "castaway run ${example} wrote no route files or no overlays")
  endif()
  execute_process(COMMAND ${PYTHON} ${SRC}/tests/check_geo_outputs.py ${WORK}/${example}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the files of ${example} fail their independent readers: ${out}${err}")
  endif()
  message(STATUS "${out}")
endforeach()
