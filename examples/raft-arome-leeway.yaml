# Issue 12's life-raft search on a real forecast: the leeway of a deep-ballast raft in the
# AROME-MetCoOp 10 m wind of 14 January 2016 plus a constant current, from a datum half an hour
# before the search. The forecast is read from ../shared beside the repository (the path below is
# relative to this file); keys: docs/scenario.md, "Leeway drift through wind and current fields".
name: raft-arome-leeway
description: >-
  A 4-14 person deep-ballast life raft (LIFE-RAFT-DB-11) last seen at 61.00 N, 4.00 E at
  2016-01-14T00:00:00Z with a 1 NM probable position error, drifting on the AROME-MetCoOp 10 m wind
  of that night (8-9 m/s from the south, 171-193 deg, at the datum) plus a constant current of
  0.2 m/s towards the north-east (our choice: no current forecast comes with the data), about
  0.45 m/s towards the north-north-east in all. One radar aircraft searches from 00:30 to
  02:00 UTC, greedy.

geography:
  origin: {latitude: 61.0, longitude: 4.0}   # [deg] the local frame: x east, y north of here [m]

grid:
  center: [500, 2000]  # [m] of the datum: from 00:00 to 02:00 the raft drifts about 1 km east, 3 km north
  width: 20000         # [m]
  height: 20000        # [m]
  cell_size: 50        # [m]

prior:
  type: datum_point
  position: {latitude: 61.0, longitude: 4.0}
  error_nm: 1          # IAMSAR's probable error E: the 50 % radius
  time: 2016-01-14T00:00:00Z

sensor:
  type: radar          # the paper's radar, Eq. (19)-(21)
  altitude: 250        # [m]

target:
  motion: leeway
  object_class: LIFE-RAFT-DB-11
  jibing_per_hour: 0.04 # the default: 4 % per hour
  wind:
    # The forecast beside the repository (../shared sits next to it): relative to this file.
    file: ../../shared/data/met/arome-metcoop-20160114-subset.nc
  current:
    constant: {speed: 0.2, towards_deg: 45}   # [m/s], oceanographic: where it flows to

vehicle:
  speed: 50            # [m/s]
  max_turn_rate: 1.1607  # [rad/s]
  start: {latitude: 60.96, longitude: 3.92, heading_deg: 45}   # [deg], [deg], [deg] from east

planner:
  type: greedy

mission:
  start_time: 2016-01-14T00:30:00Z   # the mission clock's zero
  duration: 5400       # [s]
  dt: 1                # [s]
  report_times: [600, 1800, 3600, 5400]   # [s]
  snapshot_times: [1800, 5400]            # [s]
