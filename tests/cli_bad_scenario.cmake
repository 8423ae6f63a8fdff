# A bad scenario: exit status 2, a message naming file, line and key, and no output directory.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

# Writes `text` to ${WORK}/<name> and runs it: exit status 2, "<where>: <key>:" in the message, and
# no output directory, else the test fails naming `what`.
function(expect_refused name text where key what)
  file(WRITE ${WORK}/${name} "${text}")
  execute_process(COMMAND ${CLI} run ${WORK}/${name} --out ${WORK}/out RESULT_VARIABLE rc ERROR_VARIABLE err)
  string(FIND "${err}" "${where}: ${key}:" at)
  if(NOT rc EQUAL 2 OR at EQUAL -1 OR EXISTS ${WORK}/out)
    message(FATAL_ERROR "${what} (${key}): rc ${rc}, ${err}")
  endif()
  set(err "${err}" PARENT_SCOPE)
endfunction()

file(WRITE ${WORK}/bad.yaml "name: bad\ngrid:\n  cell_size: -25\n")
execute_process(COMMAND ${CLI} run ${WORK}/bad.yaml --out ${WORK}/out
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "expected exit status 2, got ${rc}: ${err}")
endif()
foreach(part "bad.yaml:3" "grid.cell_size")
  string(FIND "${err}" "${part}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "message lacks '${part}': ${err}")
  endif()
endforeach()
if(EXISTS ${WORK}/out)
  message(FATAL_ERROR "output directory created for a bad scenario")
endif()
file(WRITE ${WORK}/unknown.yaml "sensor:\n  type: radar\n  altitud: 250\n")
execute_process(COMMAND ${CLI} run ${WORK}/unknown.yaml --out ${WORK}/out
                RESULT_VARIABLE rc ERROR_VARIABLE err)
string(FIND "${err}" "sensor.altitud" at)
if(NOT rc EQUAL 2 OR at EQUAL -1 OR EXISTS ${WORK}/out)
  message(FATAL_ERROR "unknown key: rc ${rc}, ${err}")
endif()
execute_process(COMMAND ${CLI} run ${WORK}/missing.yaml --out ${WORK}/out RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR EXISTS ${WORK}/out)
  message(FATAL_ERROR "missing file: rc ${rc}, ${err}")
endif()
# Bad teams: each refused with exit status 2 at its file, line and key, with no output directory.
set(team "vehicles:\n  - name: a\n    start: {x: -900, y: -900}\n  - name: b\n    start: {x: 900, y: 900}\n")
set(cases
    "vehicles: []\n|team.yaml:1|vehicles"
    "${team}  - name: a\n|team.yaml:6|vehicles[2].name"
    "${team}vehicle: {speed: 40}\n|team.yaml:6|vehicle"
    "${team}mission: {duration: 100}\nteam: {separation: 0}\n|team.yaml:8|team"
    "${team}team: {separation: 3000}\n|team.yaml:6|team.separation"
    "${team}comms: {loss: 0.5}\n|team.yaml:6|comms")
# The launch after the end: the case that needs its own key.
string(REPLACE "    start: {x: 900, y: 900}\n" "    start: {x: 900, y: 900}\n    launch_time: 500\n" late "${team}")
list(APPEND cases "${late}|team.yaml:6|vehicles[1].launch_time")
foreach(c IN LISTS cases)
  string(REPLACE "|" ";" parts "${c}")
  list(GET parts 0 text)
  list(GET parts 1 where)
  list(GET parts 2 key)
  if(where STREQUAL "team.yaml:8")  # a valid team, to check that the cases above fail for their own reason
    file(WRITE ${WORK}/team.yaml "${text}")
    execute_process(COMMAND ${CLI} run ${WORK}/team.yaml --out ${WORK}/team-out --quiet RESULT_VARIABLE rc
                    ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "a valid team failed: rc ${rc}, ${err}")
    endif()
    continue()
  endif()
  expect_refused(team.yaml "${text}" ${where} ${key} "bad team")
endforeach()
# Positions on the Earth and the clock: each refused with exit status 2 at its file, line and key,
# with no output directory; the valid geographic scenario first, to check that the cases fail for
# their own reason.
set(origin "geography:\n  origin: {latitude: 61, longitude: 4}\n")
set(geo_ok "${origin}prior:\n  type: datum_point\n  position: {latitude: 61, longitude: 4}\n  error_nm: 1\n  time: 2016-01-14T00:00:00Z\nvehicle:\n  start: {latitude: 60.99, longitude: 3.99}\nmission:\n  start_time: 2016-01-14T00:10:00Z\n  duration: 20\n")
file(WRITE ${WORK}/geo.yaml "${geo_ok}")
execute_process(COMMAND ${CLI} run ${WORK}/geo.yaml --out ${WORK}/geo-out --quiet RESULT_VARIABLE rc
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "a valid geographic scenario failed: rc ${rc}, ${err}")
endif()
file(READ ${WORK}/geo-out/summary.json summary)
foreach(part "\"geography\"" "\"start_time\": \"2016-01-14T00:10:00Z\"" "\"prior_age_s\": 600.0")
  string(FIND "${summary}" "${part}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "summary.json lacks ${part}")
  endif()
endforeach()
set(cases
    "${origin}prior:\n  mean: {latitude: 91, longitude: 4}\n|geo.yaml:4|prior.mean.latitude"
    "${origin}vehicle:\n  start: {latitude: 91, longitude: 4}\n|geo.yaml:4|vehicle.start.latitude"
    "mission:\n  start_time: 2016-01-14T00:30:00\n|geo.yaml:2|mission.start_time"
    "prior:\n  time: 2016-01-14T01:00:00Z\nmission:\n  start_time: 2016-01-14T00:30:00Z\n|geo.yaml:2|prior.time"
    "prior:\n  time: 2016-01-14T00:00:00Z\n  distress_until: 2016-01-14T00:30:01Z\nmission:\n  start_time: 2016-01-14T00:30:00Z\n|geo.yaml:3|prior.distress_until"
    "vehicles:\n  - name: a\n    launch_time: 2016-01-14T00:40:00Z\n|geo.yaml:3|vehicles[0].launch_time"
    "vehicle:\n  start: {latitude: 61, longitude: 4}\n|geo.yaml:2|vehicle.start.latitude"
    "${origin}prior:\n  type: datum_line\n  waypoints: [{latitude: 61, longitude: 4}]\n  error_nm: 1\n|geo.yaml:5|prior.waypoints"
    "${origin}prior:\n  type: datum_line\n  waypoints:\n    - {latitude: 61, longitude: 4}\n    - {latitude: 61, longitude: 4}\n  error_nm: 1\n|geo.yaml:7|prior.waypoints[1]"
    "${origin}prior:\n  type: datum_line\n  waypoints: [{latitude: 61, longitude: 4}, {latitude: 61.1, longitude: 4}]\n|geo.yaml:3|prior")
foreach(c IN LISTS cases)
  string(REPLACE "|" ";" parts "${c}")
  list(GET parts 0 text)
  list(GET parts 1 where)
  list(GET parts 2 key)
  expect_refused(geo.yaml "${text}" ${where} ${key} "bad geography")
endforeach()
# The coast and no-fly zones: a valid scenario first (its summary reports the prior's mass removed
# from land and the zones), then each bad input refused with exit status 2 at its file, line and key,
# with no output directory: a ring that does not close, a GeoJSON file that is missing or not JSON,
# a start inside a no-fly zone, a pattern whose legs cross one.
set(ring "[[4.01, 60.9], [4.2, 60.9], [4.2, 61.1], [4.01, 61.1], [4.01, 60.9]]")
file(WRITE ${WORK}/land.geojson
     "{\"type\": \"FeatureCollection\", \"features\": [{\"type\": \"Feature\", \"properties\": {},\n  \"geometry\": {\"type\": \"Polygon\", \"coordinates\": [${ring}]}}]}\n")
string(REPLACE ", [4.01, 60.9]]" "]" open_ring "${ring}")
file(WRITE ${WORK}/open.geojson
     "{\"type\": \"FeatureCollection\", \"features\": [{\"type\": \"Feature\", \"properties\": {},\n  \"geometry\": {\"type\": \"Polygon\", \"coordinates\": [${open_ring}]}}]}\n")
file(WRITE ${WORK}/broken.geojson "{\"type\": \"Polygon\", \"coordinates\": [[[4.01, 60.9], [4.2, 60.9]]\n")
set(coast_ok "${geo_ok}coast:\n  file: land.geojson\nno_fly_zones:\n  - name: range\n    vertices: [[-1500, 500], [-500, 500], [-500, 1500], [-1500, 1500]]\n    ceiling: 2000\n")
file(WRITE ${WORK}/coast.yaml "${coast_ok}")
execute_process(COMMAND ${CLI} run ${WORK}/coast.yaml --out ${WORK}/coast-out --quiet RESULT_VARIABLE rc
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "a valid scenario with a coast and a no-fly zone failed: rc ${rc}, ${err}")
endif()
file(READ ${WORK}/coast-out/summary.json summary)
foreach(part "\"prior_on_land\"" "\"file\": \"land.geojson\"" "\"no_fly_zones\"" "\"name\": \"range\""
             "\"commands_corrected\"")
  string(FIND "${summary}" "${part}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "summary.json lacks ${part}")
  endif()
endforeach()
string(REPLACE "file: land.geojson" "file: open.geojson" open_case "${coast_ok}")
string(REPLACE "file: land.geojson" "file: missing.geojson" missing_case "${coast_ok}")
string(REPLACE "file: land.geojson" "file: broken.geojson" broken_case "${coast_ok}")
string(REPLACE "vertices: [[-1500, 500], [-500, 500], [-500, 1500], [-1500, 1500]]"
               "vertices: [[-800, -1300], [-300, -1300], [-300, -900], [-800, -900]]" start_case "${coast_ok}")
set(pattern_case "${coast_ok}planner: {type: pattern, pattern: lawnmower, datum: [-1000, 1000], track_spacing: 200}\n")
set(cases
    "${open_case}|coast.yaml:14|coast.file|open.geojson: feature 0, ring 0: does not close"
    "${missing_case}|coast.yaml:14|coast.file|missing.geojson: cannot read file"
    "${broken_case}|coast.yaml:14|coast.file|broken.geojson: not JSON"
    "${start_case}|coast.yaml:9|vehicle.start|lies inside no-fly zone 'range'"
    "${pattern_case}|coast.yaml:19|planner|crosses no-fly zone 'range'")
foreach(c IN LISTS cases)
  string(REPLACE "|" ";" parts "${c}")
  list(GET parts 0 text)
  list(GET parts 1 where)
  list(GET parts 2 key)
  list(GET parts 3 says)
  expect_refused(coast.yaml "${text}" ${where} ${key} "bad coast or no-fly zone")
  string(FIND "${err}" "${says}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the message for ${key} lacks '${says}': ${err}")
  endif()
endforeach()
# Leeway targets and their field files (CF NetCDF written here by ncgen from CDL text): each refused
# with exit status 2 at its file, line and key, the message naming the file and the variable, with
# no output directory; the valid one first, to check that the cases fail for their own reason.
function(write_current name south units standard_name hours)
  set(values "0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1")
  math(EXPR north "${south} + 2")
  file(WRITE ${WORK}/${name}.cdl "netcdf current {
dimensions:
  time = 2 ; lat = 2 ; lon = 2 ;
variables:
  double time(time) ; time:standard_name = \"time\" ; time:units = \"hours since 2016-01-14 00:00:00\" ;
  double lat(lat) ; lat:standard_name = \"latitude\" ; lat:units = \"degrees_north\" ;
  double lon(lon) ; lon:standard_name = \"longitude\" ; lon:units = \"degrees_east\" ;
  float u(time, lat, lon) ; u:standard_name = \"eastward_${standard_name}\" ; u:units = \"${units}\" ;
  float v(time, lat, lon) ; v:standard_name = \"northward_${standard_name}\" ; v:units = \"${units}\" ;
data:
  time = ${hours} ; lat = ${south}, ${north} ; lon = 3, 5 ;
  u = ${values} ; v = ${values} ;
}
")
  execute_process(COMMAND ${NCGEN} -o ${WORK}/${name} ${WORK}/${name}.cdl RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ncgen ${name}: ${err}")
  endif()
endfunction()
write_current(current.nc 60 "m s-1" sea_water_velocity "0, 3")
write_current(sst.nc 60 "m s-1" sea_water_temperature "0, 3")
write_current(knots.nc 60 knots sea_water_velocity "0, 3")
write_current(south.nc 50 "m s-1" sea_water_velocity "0, 3")
write_current(late.nc 60 "m s-1" sea_water_velocity "0.5, 3")
set(leeway_base "${origin}grid: {center: [0, 0], width: 4000, height: 4000, cell_size: 100}\nprior:\n  type: datum_point\n  position: {latitude: 61, longitude: 4}\n  error_nm: 0.3\n  time: 2016-01-14T00:00:00Z\nvehicle:\n  start: {x: -1500, y: -1500}\nmission:\n  start_time: 2016-01-14T00:10:00Z\n  duration: 60\n  report_times: [60]\n  snapshot_times: [60]\ntarget:\n  motion: leeway\n")
set(leeway_wind "  wind:\n    constant: {speed: 10, from_deg: 200}\n")
file(WRITE ${WORK}/leeway.yaml "${leeway_base}  object_class: LIFE-RAFT-DB-11\n${leeway_wind}  current:\n    file: current.nc\n")
execute_process(COMMAND ${CLI} run ${WORK}/leeway.yaml --out ${WORK}/leeway-out --quiet RESULT_VARIABLE rc
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "a valid leeway scenario failed: rc ${rc}, ${err}")
endif()
file(READ ${WORK}/leeway-out/summary.json summary)
foreach(part "\"motion\": \"leeway\"" "\"object_class\": \"LIFE-RAFT-DB-11\"" "current.nc: u, v"
        "\"wind\": \"constant 10 m/s from 200°\"")
  string(FIND "${summary}" "${part}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "summary.json lacks ${part}")
  endif()
endforeach()
# name|object class|current file|line|key|what the message must also say
set(cases
    "class|LIFE-RAFT-DB11|current.nc|18|target.object_class|nearest: LIFE-RAFT-DB-11"
    "variables|LIFE-RAFT-DB-11|sst.nc|22|target.current.file|sst.nc: no current variables"
    "units|LIFE-RAFT-DB-11|knots.nc|22|target.current.file|knots.nc: variable 'u': units 'knots' are not m/s"
    "datum|LIFE-RAFT-DB-11|south.nc|22|target.current.file|south.nc: u, v: the datum"
    "times|LIFE-RAFT-DB-11|late.nc|22|target.current.file|late.nc: u, v: its times"
    "missing|LIFE-RAFT-DB-11|absent.nc|22|target.current.file|absent.nc: no such file")
foreach(c IN LISTS cases)
  string(REPLACE "|" ";" parts "${c}")
  list(GET parts 0 name)
  list(GET parts 1 object_class)
  list(GET parts 2 current)
  list(GET parts 3 line)
  list(GET parts 4 key)
  list(GET parts 5 says)
  file(WRITE ${WORK}/leeway.yaml "${leeway_base}  object_class: ${object_class}\n${leeway_wind}  current:\n    file: ${current}\n")
  execute_process(COMMAND ${CLI} run ${WORK}/leeway.yaml --out ${WORK}/out RESULT_VARIABLE rc ERROR_VARIABLE err)
  string(FIND "${err}" "leeway.yaml:${line}: ${key}: " at)
  string(FIND "${err}" "${says}" said)
  if(NOT rc EQUAL 2 OR at EQUAL -1 OR said EQUAL -1 OR EXISTS ${WORK}/out)
    message(FATAL_ERROR "bad leeway target (${name}: ${key} saying '${says}'): rc ${rc}, ${err}")
  endif()
endforeach()
expect_refused(geo.yaml "geography:\n  origin: {latitude: 91, longitude: 4}\n" geo.yaml:2 geography.origin.latitude
               "latitude beyond 90")
# A geographic file asked for a scenario with no positions on the Earth: refused at its key, nothing
# written (never a file with coordinates that mean nothing).
expect_refused(local-geojson.yaml "name: local\noutputs:\n  geojson: true\n" local-geojson.yaml:3 outputs.geojson
               "GeoJSON asked for a scenario without geography")
string(FIND "${err}" "needs positions on the Earth" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the refusal of outputs.geojson does not say why: ${err}")
endif()
expect_refused(local-routes.yaml "name: local\noutputs:\n  kml: false\n  routes: true\n" local-routes.yaml:4
               outputs.routes "routes asked for a scenario without geography")
expect_refused(tolerance.yaml "geography:\n  origin: {latitude: 61, longitude: 4}\noutputs:\n  route_tolerance: 0\n"
               tolerance.yaml:4 outputs.route_tolerance "a route tolerance of 0")
expect_refused(frames.yaml "geography:\n  origin: {latitude: 61, longitude: 4}\nmission:\n  duration: 3600\noutputs:\n  map_interval: 1\n"
               frames.yaml:6 outputs.map_interval "3600 NetCDF frames")
