# raft-arome-leeway.yaml flown by two radar aircraft, one from each side of the datum.
# Keys: docs/scenario.md, "Leeway drift through wind and current fields".
name: raft-arome-leeway-team
description: >-
  A 4-14 person deep-ballast life raft (LIFE-RAFT-DB-11) last seen at 61.00 N, 4.00 E at
  2016-01-14T00:00:00Z with a 1 NM probable position error, drifting on the AROME-MetCoOp 10 m wind
  of that night (8-9 m/s from the south, 171-193 deg, at the datum) plus a constant current of
  0.2 m/s towards the north-east (our choice: no current forecast comes with the data), about
  0.45 m/s towards the north-north-east in all. Two radar aircraft search from 00:30 to 02:00
  UTC, one from the south-west and one from the south-east of the datum, team greedy with 150 m
  separation. The one-aircraft search: raft-arome-leeway.yaml.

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

vehicles:              # two of the paper's aircraft; each flies the scenario's radar
  - name: radar-1
    speed: 50            # [m/s]
    max_turn_rate: 1.1607  # [rad/s]
    start: {latitude: 60.96, longitude: 3.92, heading_deg: 45}   # [deg], [deg], [deg] from east
  - name: radar-2
    speed: 50            # [m/s]
    max_turn_rate: 1.1607  # [rad/s]
    start: {latitude: 60.96, longitude: 4.08, heading_deg: 135}  # [deg], [deg], [deg] from east

team:
  separation: 150      # least distance between two aircraft at every scan [m]
  planning: centralised  # one shared belief; greedy makes the joint choice of both turn rates

planner:
  type: greedy

mission:
  start_time: 2016-01-14T00:30:00Z   # the mission clock's zero
  duration: 5400       # [s]
  dt: 1                # [s]
  report_times: [600, 1800, 3600, 5400]   # [s]
  snapshot_times: [1800, 5400]            # [s]
